// parse_range: the CLI's a..b[:step] and list forms, and its errors.
#include "siloscope/compare/range.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace sc = siloscope::compare;

TEST(Range, DefaultStepIncludesTheEnd) {
  const std::vector<double> v = sc::parse_range("0.2..1.0", 0.2, "--mu");
  ASSERT_EQ(v.size(), 5u);
  EXPECT_DOUBLE_EQ(v.front(), 0.2);
  EXPECT_NEAR(v[2], 0.6, 1e-12);
  EXPECT_EQ(v.back(), 1.0);  // exactly, not 1.0000000000000002
}

TEST(Range, ExplicitStepAndEndOffTheGrid) {
  EXPECT_EQ(sc::parse_range("0.2..1.0:0.1", 0.2, "--mu").size(), 9u);
  const std::vector<double> v = sc::parse_range("1..2:0.3", 1.0, "--d");
  ASSERT_EQ(v.size(), 4u);  // 1, 1.3, 1.6, 1.9
  EXPECT_NEAR(v.back(), 1.9, 1e-12);
}

TEST(Range, ListsAndSingleValues) {
  EXPECT_EQ(sc::parse_range("0.2,0.5", 0.2, "--mu"), (std::vector<double>{0.2, 0.5}));
  EXPECT_EQ(sc::parse_range("2, 4,5,6", 1.0, "--d"), (std::vector<double>{2, 4, 5, 6}));
  EXPECT_EQ(sc::parse_range("0.4", 0.2, "--mu"), (std::vector<double>{0.4}));
  EXPECT_EQ(sc::parse_range("0.5..0.5", 0.2, "--mu"), (std::vector<double>{0.5}));
}

TEST(Range, BadInputNamesTheOption) {
  for (const char* bad : {"1.0..0.2", "", "0.2..", "..1", "a..b", "0.2..1.0:0", "0.2..1.0:-1",
                          "0.2,,0.5", "0.2,x", "nan", "0.2..1.0:abc"}) {
    try {
      sc::parse_range(bad, 0.2, "--mu");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--mu"), std::string::npos) << e.what();
    }
  }
  try {
    sc::parse_range("1.0..0.2", 0.2, "--mu");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no points"), std::string::npos) << e.what();
  }
}

TEST(Range, ValueListedTwiceIsRefused) {
  try {
    sc::parse_range("0.5,0.2,0.5", 0.2, "--mu");
    FAIL() << "a value listed twice gave a list";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "--mu '0.5,0.2,0.5': 0.5 is listed twice; give each value once");
  }
  EXPECT_THROW(sc::parse_range("1,1.0", 1.0, "--d"), std::invalid_argument);
  EXPECT_EQ(sc::parse_range("0.5,0.2", 0.2, "--mu").size(), 2u);
}

// Found by the range fuzz target: a span of more steps than a long holds (1e300 of them, or an
// infinite number) was cast to long before the 100000-point limit was checked; the cast is
// undefined, and on x86 it gave a negative count, no values and a read before the vector.
TEST(Range, SpanBeyondALongIsRefusedByTheLimit) {
  for (const char* huge : {"0..144444444444444444444444444", "00..5004555555555555555525",
                           "0..1e300:1e-300", "-1e308..1e308:1", "0..1:5e-324"}) {
    try {
      sc::parse_range(huge, 0.2, "--mu");
      ADD_FAILURE() << "accepted '" << huge << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("more than 100000 points"), std::string::npos) << e.what();
    }
  }
}

// The default sweep's agreement with the reduced-scale reference study: the CSV reader, the
// agreement rule and the header lines, on constructed tables; and the embedded table itself.
#include "siloscope/compare/reference_study.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace siloscope::compare {
namespace {

const char* kTable =
    "# a comment line\n"
    "mu_w,d,seeds,verdict,deviation_rms,deviation_rms_low,deviation_rms_high,leaning,reason\n"
    "0.2,2,5,breaks down,0.241,0.204,0.269,,\"wall friction 73% mobilised, r1 0.87\"\n"
    "0.4,2,5,undecided,0.05,0.01,0.09,breaks down,\"a \"\"quoted\"\" reason\"\n";

PointResult point(double mu_w, const std::string& verdict, const std::string& leaning = "") {
  PointResult p;
  p.mu_w = mu_w;
  p.analysis.assessment.verdict = verdict;
  p.analysis.assessment.leaning = leaning;
  return p;
}

TEST(ReferenceStudy, ParsesCompareTablesWithQuotedCommas) {
  const std::vector<ReferenceVerdict> t = parse_reference_table(kTable);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t[0].mu_w, 0.2);
  EXPECT_EQ(t[0].seeds, 5);
  EXPECT_EQ(t[0].verdict, "breaks down");
  EXPECT_EQ(t[0].leaning, "");
  EXPECT_DOUBLE_EQ(t[0].deviation_rms.low, 0.204);
  EXPECT_EQ(t[1].verdict, "undecided");
  EXPECT_EQ(t[1].leaning, "breaks down");
  EXPECT_DOUBLE_EQ(t[1].deviation_rms.high, 0.09);
}

TEST(ReferenceStudy, NamesAMissingColumnAndABadNumber) {
  try {
    parse_reference_table("mu_w,seeds,verdict\n0.2,5,holds\n");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leaning"), std::string::npos) << e.what();
  }
  try {
    parse_reference_table(
        "mu_w,seeds,verdict,deviation_rms,deviation_rms_low,deviation_rms_high,leaning\n"
        "0.2,five,holds,0,0,0,\n");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'seeds' is 'five'"), std::string::npos) << e.what();
  }
}

TEST(ReferenceStudy, AgreementRule) {
  const std::vector<ReferenceVerdict> t = parse_reference_table(kTable);
  EXPECT_EQ(agreement(point(0.2, "breaks down").analysis.assessment, t[0]), "agrees");
  EXPECT_EQ(agreement(point(0.2, "undecided", "breaks down").analysis.assessment, t[0]),
            "leans the same way");
  EXPECT_EQ(agreement(point(0.2, "undecided", "Janssen holds").analysis.assessment, t[0]),
            "differs");
  EXPECT_EQ(agreement(point(0.2, "Janssen holds").analysis.assessment, t[0]), "differs");
  EXPECT_EQ(agreement(point(0.4, "breaks down").analysis.assessment, t[1]), "leans the same way");
}

TEST(ReferenceStudy, HeaderNamesEachMuAndTheSetUpOnlyWhereTheyDiffer) {
  const std::vector<ReferenceVerdict> t = parse_reference_table(kTable);
  const std::vector<std::string> why{"R/d 3 against 2.5"};
  const auto differ =
      reference_lines({point(0.2, "Janssen holds"), point(0.6, "breaks down")}, t, why);
  ASSERT_EQ(differ.size(), 2u);
  EXPECT_NE(differ[0].find("mu_w 0.2 differs (here Janssen holds; there breaks down, RMS 24.1% "
                           "[20.4, 26.9], 5 seeds)"),
            std::string::npos)
      << differ[0];
  EXPECT_EQ(differ[0].find("mu_w 0.6"), std::string::npos) << "0.6 is not in the reference";
  EXPECT_NE(differ[1].find("R/d 3 against 2.5"), std::string::npos);

  const auto agree = reference_lines({point(0.2, "breaks down")}, t, why);
  ASSERT_EQ(agree.size(), 1u);
  EXPECT_NE(agree[0].find("mu_w 0.2 agrees"), std::string::npos) << agree[0];
  EXPECT_TRUE(reference_lines({point(0.7, "breaks down")}, t, why).empty());
}

// The embedded table is the committed one, read independently here.
TEST(ReferenceStudy, EmbeddedTableIsTheCommittedFig5Table) {
  std::ifstream in(std::string(SILOSCOPE_SOURCE_DIR) + "/data/paper/reduced/fig5/table.csv");
  ASSERT_TRUE(in) << "data/paper/reduced/fig5/table.csv missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::vector<ReferenceVerdict> committed = parse_reference_table(text.str());
  const std::vector<ReferenceVerdict>& embedded = reduced_scale_verdicts();
  ASSERT_EQ(embedded.size(), committed.size());
  ASSERT_EQ(embedded.size(), 5u) << "mu_w 0.2 .. 1.0";
  for (std::size_t i = 0; i < embedded.size(); ++i) {
    EXPECT_DOUBLE_EQ(embedded[i].mu_w, 0.2 * (i + 1));
    EXPECT_EQ(embedded[i].verdict, committed[i].verdict);
    EXPECT_GE(embedded[i].seeds, 1);
  }
}

TEST(ReferenceStudy, DefaultAgainstReducedScaleNamesTheSetUps) {
  const std::vector<std::string> d = embedded_default_against_reduced_scale();
  auto has = [&](const std::string& s) {
    for (const std::string& x : d)
      if (x.find(s) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has("R/d 3 against 2.5"));
  EXPECT_TRUE(has("contact preset landry against paper"));
  EXPECT_TRUE(has("wall at 0.01 d/tau for 0.1 d against 0.001 d/tau for 0.05 d"));
}

}  // namespace
}  // namespace siloscope::compare

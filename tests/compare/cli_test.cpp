// The compare CLI's option checks: every bad value ends in one line "compare: error: ..." naming
// the option, exit 1, before any dem call (the dem given is a fake that records every call).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "siloscope/compare/job_runner.hpp"
#include "test_support.hpp"

namespace sc = siloscope::compare;
namespace fs = std::filesystem;

namespace {

class CompareCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sc::testing::scratch_dir("cli");
    log_ = dir_ / "dem-calls.log";
    dem_ = sc::testing::write_recording_dem(dir_, log_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  sc::CommandOutput compare(const std::vector<std::string>& args) const {
    std::vector<std::string> argv{
        sc::testing::compare_executable(), "--dem",     dem_.string(), "--results",
        (dir_ / "results").string(),       "--no-plots"};
    argv.insert(argv.end(), args.begin(), args.end());
    return sc::capture(argv);
  }
  // Checks exit 1, one stderr line starting "compare: error: " and holding `fragment`, no dem call.
  void expect_refused(const std::vector<std::string>& args, const std::string& fragment) const {
    const sc::CommandOutput out = compare(args);
    std::string all;
    for (const std::string& a : args) all += a + " ";
    EXPECT_EQ(out.exit_code, 1) << all << "\n" << out.err;
    EXPECT_EQ(out.err.rfind("compare: error: ", 0), 0u) << all << "\n" << out.err;
    EXPECT_EQ(out.err.find('\n'), out.err.size() - 1) << all << ": not one line:\n" << out.err;
    EXPECT_NE(out.err.find(fragment), std::string::npos) << all << "\n" << out.err;
    EXPECT_EQ(sc::testing::count_lines(log_), 0u) << all << ": dem was called";
  }

  fs::path dir_, log_, dem_;
};

}  // namespace

TEST_F(CompareCli, AnalysisSettingOutsideItsDomainIsRefusedBeforeAnyDemRun) {
  struct Bad {
    std::string option, value, message;
  };
  const std::vector<Bad> bad{
      {"--surface-fraction", "nan",
       "--surface-fraction: must be a finite number in (0, 1), not nan"},
      {"--surface-fraction", "1.5",
       "--surface-fraction: must be a finite number in (0, 1), not 1.5"},
      {"--surface-fraction", "0", "in (0, 1)"},
      {"--average", "-1", "--average: must be a finite number in [0, inf), not -1"},
      {"--average", "inf", "--average: must be a finite number in [0, inf)"},
      {"--chi2-max", "0", "--chi2-max: must be a finite number in (0, inf)"},
      {"--chi2-max", "nan", "--chi2-max: must be"},
      {"--profile-mu-w", "-0.1", "--profile-mu-w: must be a finite number in (0, inf)"},
      {"--delta-aic", "nan", "--delta-aic: must be a finite number in [0, inf)"},
      {"--zone-min", "-1", "--zone-min: must be a finite number in [0, inf)"},
      {"--window-top", "nan", "--window-top: must be a finite number in [0, inf)"},
      {"--window-bottom", "-2", "--window-bottom: must be a finite number in [0, inf)"},
      {"--window-bottom", "1e999", "--window-bottom: must be"},
      {"--radius", "nan", "--radius: must be a finite number in (0, inf)"},
      {"--count", "-5", "--count: must be"},
      {"--wall-velocity", "inf", "--wall-velocity: must be"},
      {"--packing-mu", "nan", "--packing-mu: must be"},
      {"--jobs", "0", "--jobs: '0' is not a whole number >= 1"},
      {"--seeds", "0", "--seeds: '0' is not a whole number >= 1"},
  };
  for (const Bad& b : bad) expect_refused({"--mu", "0.5", b.option, b.value}, b.message);
}

TEST_F(CompareCli, ParseErrorIsOneLineAndExitOne) {
  expect_refused({"--no-such-option"}, "--no-such-option");
  expect_refused({"--seeds", "two"}, "--seeds");
  expect_refused({"--mu"}, "--mu");
}

TEST_F(CompareCli, HelpExitsZero) {
  const sc::CommandOutput out = compare({"--help"});
  EXPECT_EQ(out.exit_code, 0) << out.err;
  EXPECT_NE(out.out.find("--surface-fraction"), std::string::npos);
}

TEST_F(CompareCli, NegativeFirstSeedIsRefused) {
  expect_refused({"--mu", "0.5", "--first-seed", "-1"},
                 "--first-seed: '-1' is not a whole number >= 0");
}

TEST_F(CompareCli, ValueListedTwiceIsRefused) {
  expect_refused({"--mu", "0.5,0.5"}, "--mu '0.5,0.5': 0.5 is listed twice");
  expect_refused({"--mu", "0.5", "--d", "1,2,1"}, "--d '1,2,1': 1 is listed twice");
}

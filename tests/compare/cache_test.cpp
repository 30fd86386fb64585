// The case cache: an identical sweep starts no DEM run, a changed parameter starts exactly the
// cases it changes, a removed run file is re-run, a failing run is reported. dem `run` is a fake
// that records its calls (resolution goes through the real `dem show`).
#include "siloscope/compare/case_cache.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "siloscope/compare/default_scenario.hpp"
#include "siloscope/compare/pipeline.hpp"
#include "siloscope/compare/sweep.hpp"
#include "test_support.hpp"

namespace sc = siloscope::compare;
namespace fs = std::filesystem;

namespace {

class Cache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sc::testing::scratch_dir("cache");
    log_ = dir_ / "runs.log";
    dem_ = sc::testing::write_fake_dem(dir_, log_);
    base_ = dir_ / "base.toml";
    std::ofstream(base_) << sc::default_base_scenario();
    options_.mu_w = {0.2, 0.4};
    options_.seeds = 2;
    options_.packing = sc::PackingMode::own;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::size_t sweep() {
    const sc::CaseCache cache(dir_ / "results", dem_.string(), base_);
    return sc::run_sweep(cache, options_, {2, false, "runs"}).started;
  }
  std::size_t runs() const { return sc::testing::count_lines(log_); }

  fs::path dir_, log_, dem_, base_;
  sc::SweepOptions options_;
};

}  // namespace

TEST(CaseKey, FnvOfKnownStrings) {
  EXPECT_EQ(sc::fnv1a_64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(sc::hex_key(sc::fnv1a_64("a")), "af63dc4c8601ec8c");
}

TEST_F(Cache, SecondIdenticalSweepStartsNoRun) {
  EXPECT_EQ(sweep(), 4u);
  EXPECT_EQ(runs(), 4u);
  EXPECT_EQ(sweep(), 0u);
  EXPECT_EQ(runs(), 4u);
}

TEST_F(Cache, ChangedParameterStartsExactlyTheChangedCases) {
  ASSERT_EQ(sweep(), 4u);
  options_.mu_w = {0.2, 0.6};  // 0.6 is new: its two seeds
  EXPECT_EQ(sweep(), 2u);
  options_.seeds = 3;  // seed 3 of both mu_w
  EXPECT_EQ(sweep(), 2u);
  options_.wall_velocity = 0.02;  // every case changes
  EXPECT_EQ(sweep(), 6u);
  options_.dem_sets = {"threads=2"};  // a run's thread count is not part of the key
  EXPECT_EQ(sweep(), 0u);
  EXPECT_EQ(runs(), 14u);
}

TEST_F(Cache, AnotherResultsRevisionOfDemStartsEveryCaseAgain) {
  ASSERT_EQ(sweep(), 4u);
  // The same dem, except that `dem show` reports another results revision: an engine whose
  // results differ must not be served the cases of this one.
  const fs::path revised = dir_ / "revised-dem";
  std::ofstream(revised) << "#!/bin/sh\nif [ \"$1\" = show ]; then '" << dem_.string()
                         << "' \"$@\" | sed 's/results revision [0-9]*/results revision 999/'; else exec '"
                         << dem_.string() << "' \"$@\"; fi\n";
  fs::permissions(revised, fs::perms::owner_all);
  const sc::CaseCache cache(dir_ / "results", revised.string(), base_);
  EXPECT_EQ(sc::run_sweep(cache, options_, {2, false, "runs"}).started, 4u);
  EXPECT_EQ(runs(), 8u);
}

TEST_F(Cache, InterruptedSweepResumes) {
  ASSERT_EQ(sweep(), 4u);
  std::size_t removed = 0;
  for (const auto& entry : fs::directory_iterator(dir_ / "results"))
    if (removed == 0 && fs::remove(entry.path() / "run.h5")) ++removed;
  ASSERT_EQ(removed, 1u);
  EXPECT_EQ(sweep(), 1u);
}

TEST_F(Cache, InterruptedCaseIsResumedNotStartedAgain) {
  ASSERT_EQ(sweep(), 4u);
  // One case as a Ctrl-C leaves it: no run file, dem's checkpoint beside where it would be.
  fs::path dir;
  for (const auto& entry : fs::directory_iterator(dir_ / "results"))
    if (dir.empty() && fs::exists(entry.path() / "run.h5")) dir = entry.path();
  ASSERT_FALSE(dir.empty());
  fs::remove(dir / "run.h5");
  std::ofstream(dir / "run.h5.checkpoint") << "checkpoint";
  EXPECT_EQ(sweep(), 1u);
  std::ifstream log(log_);
  std::string line, last;
  while (std::getline(log, line)) last = line;
  EXPECT_EQ(last.rfind("resume " + (dir / "run.h5").string(), 0), 0u) << last;
  EXPECT_TRUE(fs::exists(dir / "run.h5"));
}

TEST_F(Cache, FailedRunNamesTheCaseAndItsLog) {
  options_.dem_sets = {"settle.max_time=13"};
  try {
    sweep();
    FAIL() << "a failing dem run was not reported";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("4 of 4 DEM runs failed"), std::string::npos) << what;
    EXPECT_NE(what.find("mu_w=0.2"), std::string::npos) << what;
    EXPECT_NE(what.find("dem.log: dem: error: refused by the fake"), std::string::npos) << what;
  }
}

TEST_F(Cache, SharedPackingIsRunOncePerSeed) {
  {
    // The key is dem's (scenario.cpp): a lookup that failed would make every sweep pour its own.
    const sc::CaseCache cache(dir_ / "results", dem_.string(), base_);
    ASSERT_TRUE(cache.dem_has_key("initial.packing"));
    EXPECT_FALSE(cache.dem_has_key("initial.no_such_key"));
  }
  options_.packing = sc::PackingMode::shared;
  EXPECT_EQ(sweep(), 2u + 4u);  // two packings, then 2 mu_w x 2 seeds
  options_.mu_w = {0.2, 0.4, 0.6};
  EXPECT_EQ(sweep(), 2u);  // the packings are cached
}

TEST_F(Cache, BadSweepInputIsRefused) {
  const sc::CaseCache cache(dir_ / "results", dem_.string(), base_);
  options_.diameters = {5.0};  // R/d = 3/5
  EXPECT_THROW(sc::plan_sweep(cache, options_), std::invalid_argument);
  options_.diameters = {1.0};
  options_.seeds = 0;
  EXPECT_THROW(sc::plan_sweep(cache, options_), std::invalid_argument);
  options_.seeds = 1;
  options_.dem_sets = {"no.such_key=1"};
  EXPECT_THROW(sc::plan_sweep(cache, options_), std::runtime_error);
  const sc::CaseCache missing(dir_ / "results", (dir_ / "no-dem").string(), base_);
  options_.dem_sets.clear();
  EXPECT_THROW(sc::plan_sweep(missing, options_), std::runtime_error);
}

namespace {
bool has(const sc::CaseSpec& spec, const std::string& set) {
  for (const std::string& s : spec.sets)
    if (s == set) return true;
  return false;
}
// The value a spec sets for key, or NaN.
double value(const sc::CaseSpec& spec, const std::string& key) {
  double v = std::nan("");
  for (const std::string& s : spec.sets)
    if (s.rfind(key + "=", 0) == 0) v = std::stod(s.substr(key.size() + 1));
  return v;
}
}  // namespace

TEST_F(Cache, BeadSizesScaleRadiusCountAndStiffness) {
  const sc::CaseCache cache(dir_ / "results", dem_.string(), base_);
  options_.mu_w = {0.5};
  options_.diameters = {1.0, 2.0};
  options_.radius_fixed = 6.0;
  options_.count_fixed = 800;
  options_.seeds = 1;
  sc::SweepPlan plan = sc::plan_sweep(cache, options_);
  ASSERT_EQ(plan.points.size(), 2u);
  const sc::CaseSpec& big = plan.points[1].seeds[0];
  EXPECT_EQ(plan.points[1].diameter, 2.0);
  EXPECT_TRUE(has(big, "silo.radius=3")) << "R/d in the bead's own units";
  EXPECT_TRUE(has(big, "particles.count=100")) << "N/d^3: the same fill";
  EXPECT_TRUE(std::isnan(value(big, "contact.k_n"))) << "similarity: the preset's k_n";
  options_.scaling = sc::Scaling::fixed_material;
  plan = sc::plan_sweep(cache, options_);
  const sc::CaseSpec& same_material = plan.points[1].seeds[0];
  EXPECT_DOUBLE_EQ(value(same_material, "contact.k_n"), 1e5) << "landry k_n = 2e5, times 1/d";
  EXPECT_NEAR(value(same_material, "contact.gamma_n"), 50.0 / std::sqrt(2.0), 1e-9);
  EXPECT_TRUE(std::isnan(value(plan.points[0].seeds[0], "contact.k_n"))) << "d = 1 is left alone";
}

TEST_F(Cache, BeforeMotionCaseAtThePackingFrictionIsThePacking) {
  const sc::CaseCache cache(dir_ / "results", dem_.string(), base_);
  ASSERT_TRUE(cache.dem_has_key("initial.packing"));
  options_.mu_w = {0.5};  // the base scenario's mu_cylinder, at which packings are poured
  options_.packing = sc::PackingMode::shared;
  ASSERT_EQ(sweep(), 2u + 2u);
  options_.before_motion = true;
  options_.packing = sc::PackingMode::automatic;  // own pours, no motion stage
  EXPECT_EQ(sweep(), 0u);
}

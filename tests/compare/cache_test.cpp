// The case cache: an identical sweep starts no DEM run, a changed parameter starts exactly the
// cases it changes, a removed run file is re-run, a failing run is reported. dem `run` is a fake
// that records its calls (resolution goes through dem's scenario library, in-process).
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

TEST(CaseKey, IsXxh3With128Bits) {
  // The values `xxhsum -H2` prints for "" and "a".
  EXPECT_EQ(sc::content_hash(""), "99aa06d3014798d86001c324468d497f");
  EXPECT_EQ(sc::content_hash("a"), "a96faf705af16834e6c632b61e964e1f");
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

TEST_F(Cache, DemOfAnotherResultsRevisionIsRefusedBeforeAnyRun) {
  ASSERT_EQ(sweep(), 4u);
  // The same dem, except that it reports another results revision: a stale binary would run the
  // cases under another engine than their keys (resolved with the linked library) name.
  const fs::path revised = dir_ / "revised-dem";
  std::ofstream(revised)
      << "#!/bin/sh\nif [ \"$1\" = --version ]; then '" << dem_.string()
      << "' \"$@\" | sed 's/results revision [0-9]*/results revision 999/'; else exec '"
      << dem_.string() << "' \"$@\"; fi\n";
  fs::permissions(revised, fs::perms::owner_all);
  const sc::CaseCache cache(dir_ / "results", revised.string(), base_);
  try {
    sc::run_sweep(cache, options_, {2, false, "runs"});
    FAIL() << "a dem of another results revision was used";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--version' reports 'dem 0.1.0, results revision 999', but compare "
                        "resolves the cases with 'dem 0.1.0, results revision"),
              std::string::npos)
        << what;
  }
  EXPECT_EQ(runs(), 4u);
  // The matching dem serves the cached cases.
  EXPECT_EQ(sweep(), 0u);
}

TEST_F(Cache, KeysAreTheResolvedScenarioTextOfDemShow) {
  // The in-process resolution is what `dem show` prints: the keys of cases cached by a compare
  // that asked `dem show` stay valid.
  const sc::CaseCache cache(dir_ / "results", dem_.string(), base_);
  const sc::SweepPlan plan = sc::plan_sweep(cache, options_);
  const sc::CaseSpec& spec = plan.points[1].seeds[1];
  std::vector<std::string> argv{sc::testing::real_dem(), "show", base_.string()};
  for (const std::string& set : spec.sets) argv.insert(argv.end(), {"--set", set});
  const sc::CommandOutput shown = sc::capture(argv);
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_EQ(cache.resolve(spec).toml, shown.out);
  EXPECT_EQ(sc::scenario_number(shown.out, siloscope::dem::scenario_keys::mu_cylinder),
            plan.points[1].mu_w);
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

TEST_F(Cache, RunFileOfAnotherCaseIsRefused) {
  ASSERT_EQ(sweep(), 4u);
  // The run file of mu_w = 0.2 copied into a mu_w = 0.4 case.
  const sc::CaseCache cache(dir_ / "results", dem_.string(), base_);
  const sc::SweepPlan plan = sc::plan_sweep(cache, options_);
  const sc::Case low = cache.resolve(plan.points[0].seeds[0]);
  const sc::Case high = cache.resolve(plan.points[1].seeds[0]);
  ASSERT_EQ(plan.points[1].mu_w, 0.4);
  fs::copy_file(low.run_path(), high.run_path(), fs::copy_options::overwrite_existing);
  try {
    sweep();
    FAIL() << "the run file of mu_w = 0.2 was taken for the mu_w = 0.4 case";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(high.run_path().string() + " is not the run of its case " + high.label +
                        ": its scenario has walls.mu_cylinder = 0.20000000000000001 where the "
                        "case has walls.mu_cylinder = 0.40000000000000002"),
              std::string::npos)
        << what;
  }
  EXPECT_EQ(runs(), 4u) << "a wrong run file stops the sweep before any run";
  EXPECT_TRUE(fs::exists(high.run_path())) << "and is left for the user to remove";
  fs::remove(high.run_path());
  EXPECT_EQ(sweep(), 1u);
}

TEST_F(Cache, UnreadableRunFileIsRefused) {
  ASSERT_EQ(sweep(), 4u);
  const sc::CaseCache cache(dir_ / "results", dem_.string(), base_);
  const sc::Case c = cache.resolve(sc::plan_sweep(cache, options_).points[0].seeds[1]);
  std::ofstream(c.run_path()) << "not a run file";
  try {
    sweep();
    FAIL() << "a text file was taken for a run file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(c.run_path().string() + " (case " + c.label +
                                         ") is not a readable run file"),
              std::string::npos)
        << e.what();
  }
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
  EXPECT_THROW(sc::run_sweep(missing, options_, {1, false, "runs"}), std::runtime_error);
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
  options_.mu_w = {0.5};  // the base scenario's mu_cylinder, at which packings are poured
  options_.packing = sc::PackingMode::shared;
  ASSERT_EQ(sweep(), 2u + 2u);
  options_.before_motion = true;
  options_.packing = sc::PackingMode::automatic;  // own pours, no motion stage
  EXPECT_EQ(sweep(), 0u);
}

TEST(CacheWithRealDem, DeletedRunFileRerunsOverItsStaleSidecars) {
  const fs::path dir = sc::testing::scratch_dir("sidecars");
  const fs::path base = dir / "base.toml";
  std::ofstream(base) << sc::default_base_scenario();
  const sc::CaseCache cache(dir / "cases", sc::testing::real_dem(), base);
  sc::SweepOptions options;
  options.mu_w = {0.5};
  options.seeds = 1;
  options.radius_fixed = 2.0;
  options.count_fixed = 100;
  options.packing = sc::PackingMode::own;
  // A frame every tau gives the run its sidecars (run.xdmf, run.dump).
  options.dem_sets = {"motion.wall=none", "settle.max_time=2", "time.dt=4e-4",
                      "output.frame_interval=1"};
  ASSERT_EQ(sc::run_sweep(cache, options, {1, false, "runs"}).started, 1u);
  const sc::Case c = cache.resolve(sc::plan_sweep(cache, options).points[0].seeds[0]);
  const fs::path xdmf = dir / "cases" / c.key / "run.xdmf";
  ASSERT_TRUE(fs::exists(xdmf));
  ASSERT_TRUE(fs::exists(dir / "cases" / c.key / "run.dump"));
  fs::remove(c.run_path());
  std::ofstream(xdmf, std::ios::app) << "<!-- stale -->\n";
  EXPECT_EQ(sc::run_sweep(cache, options, {1, false, "runs"}).started, 1u);
  EXPECT_TRUE(fs::exists(c.run_path()));
  std::ifstream in(xdmf);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("stale"), std::string::npos) << "the sidecar is the new run's";
  fs::remove_all(dir);
}

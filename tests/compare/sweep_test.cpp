// End to end on two real, tiny DEM cases (100 beads, R = 2 d, no wall motion): ensemble, fits,
// verdict, table formats, summary and plot files; and the errors for missing, corrupt and NaN
// run files and for a window too small for the models.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "siloscope/compare/default_scenario.hpp"
#include "siloscope/compare/pipeline.hpp"
#include "test_support.hpp"

namespace sc = siloscope::compare;
namespace fs = std::filesystem;

namespace {

class TinySweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    dir_ = new fs::path(sc::testing::scratch_dir("sweep"));
    const fs::path base = *dir_ / "base.toml";
    std::ofstream(base) << sc::default_base_scenario();
    const sc::CaseCache cache(*dir_, sc::testing::real_dem(), base);
    sc::SweepOptions options;
    options.mu_w = {0.5};
    options.seeds = 2;
    options.radius_fixed = 2.0;
    options.count_fixed = 100;
    // Plumbing, not physics: 12 steps per contact (dem allows down to 10) halves the cost.
    options.dem_sets = {"motion.wall=none", "settle.max_time=5", "time.dt=4e-4"};
    run_ = new sc::SweepRun(sc::run_sweep(cache, options, {2, false, "runs"}));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete run_;
  }
  static fs::path* dir_;
  static sc::SweepRun* run_;
};
fs::path* TinySweep::dir_ = nullptr;
sc::SweepRun* TinySweep::run_ = nullptr;

sc::AnalysisOptions small_window() {
  sc::AnalysisOptions options;
  options.window = {1.0, 0.5};
  return options;
}

}  // namespace

TEST_F(TinySweep, EnsembleFitsAndOutputs) {
  ASSERT_EQ(run_->plan.stage, siloscope::dem::Stage::settle);
  ASSERT_EQ(run_->cases.size(), 1u);
  ASSERT_EQ(run_->cases[0].size(), 2u);
  const std::vector<sc::PointResult> rows = sc::analyze_sweep(*run_, {}, small_window());
  ASSERT_EQ(rows.size(), 1u);
  const sc::CaseAnalysis& c = rows[0].analysis;
  EXPECT_EQ(c.ensemble.seeds, 2u);
  EXPECT_GT(c.ensemble.phi_bulk, 0.4);
  EXPECT_LT(c.ensemble.phi_bulk, 0.75);
  // 100 beads of volume pi/6 in a cylinder of radius 2 at phi ~ 0.6: about 7 d tall.
  EXPECT_NEAR(c.ensemble.z_surface, 100 * M_PI / 6 / (c.ensemble.phi_bulk * M_PI * 4), 1.5);
  EXPECT_EQ(c.janssen.weights, sc::Weights::stderr_given);
  EXPECT_TRUE(std::isfinite(c.l));
  // The verdict follows the rule from the interval it reports (docs/physics.md, Verdict).
  const sc::Assessment& s = c.assessment;
  ASSERT_TRUE(s.deviation_rms.has_interval());
  EXPECT_LE(s.deviation_rms.low, s.deviation_rms.high);
  EXPECT_EQ(s.resamples + s.failed_resamples, sc::VerdictRule{}.resamples);
  const double tolerance = sc::VerdictRule{}.tolerance;
  if (c.verdict == "Janssen holds") {
    EXPECT_LE(s.deviation_rms.high, tolerance);
  } else if (c.verdict == "breaks down") {
    EXPECT_GT(s.deviation_rms.low, tolerance);
  } else if (c.verdict == "undecided") {
    EXPECT_LE(s.deviation_rms.low, tolerance);
    EXPECT_GT(s.deviation_rms.high, tolerance);
  } else {
    ASSERT_EQ(c.verdict, "hydrostatic zone");
    EXPECT_LE(s.vc_deviation_rms.high, tolerance);
  }
  EXPECT_GT(s.confidence, 0.0);
  EXPECT_LE(s.confidence, 1.0);
  EXPECT_FALSE(s.reason.empty());
  EXPECT_EQ(c.predictions.size(), 3u);
  EXPECT_TRUE(c.predictions[2].defined);  // Walker needs mu_w <= mu: 0.5 <= 0.5
  sc::ReportContext context;
  context.stage = siloscope::dem::to_string(run_->plan.stage);
  for (sc::Format f : {sc::Format::markdown, sc::Format::csv, sc::Format::json}) {
    const std::string table = sc::format_table(rows, context, f);
    EXPECT_NE(table.find(c.verdict), std::string::npos) << table;
    EXPECT_NE(table.find(s.reason), std::string::npos) << table;
  }
  const std::string csv = sc::format_table(rows, context, sc::Format::csv);
  EXPECT_NE(csv.find(",verdict,verdict_confidence,deviation_rms,deviation_rms_low,"
                     "deviation_rms_high,"),
            std::string::npos)
      << csv;
  // A Vanel-Clement a whose fit error exceeds it is shown as not determined, not as a +- bar.
  std::vector<sc::PointResult> flat = rows;
  flat[0].analysis.a = 3.0;
  flat[0].analysis.a_error = 30.0;
  const std::string undetermined = sc::format_table(flat, context, sc::Format::markdown);
  EXPECT_NE(undetermined.find("| 3.0 (not determined) |"), std::string::npos) << undetermined;
  flat[0].analysis.a_error = 0.4;
  const std::string determined = sc::format_table(flat, context, sc::Format::markdown);
  EXPECT_NE(determined.find("| 3.0 ± 0.4 |"), std::string::npos) << determined;
  EXPECT_EQ(determined.find("3.0 (not determined)"), std::string::npos);
  const sc::OutputFiles files = sc::write_outputs(*dir_ / "out", rows, context, true, "gnuplot");
  EXPECT_TRUE(fs::exists(*dir_ / "out" / "summary.h5"));
  EXPECT_TRUE(fs::exists(*dir_ / "out" / "table.json"));
  EXPECT_TRUE(fs::exists(*dir_ / "out" / "plots" / "case_00.gp"));
}

TEST_F(TinySweep, MeasuredDensityProfile) {
  sc::AnalysisOptions options = small_window();
  options.density_profile = true;
  const auto rows = sc::analyze_sweep(*run_, {}, options);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(std::isfinite(rows[0].analysis.l));
  options.free_rho = true;
  EXPECT_THROW(sc::analyze_sweep(*run_, {}, options), std::invalid_argument);
}

TEST_F(TinySweep, FromFilesGroupsSeedsIntoOnePoint) {
  std::string stage;
  const auto rows = sc::analyze_files({run_->cases[0][0].run_path().string(),
                                       run_->cases[0][1].run_path().string()},
                                      {}, false, small_window(), &stage);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].analysis.ensemble.seeds, 2u);
  EXPECT_EQ(stage, "settle");
  // Coulomb shares: the mean of the seeds and, for two seeds, the standard error |a - b| / 2.
  std::vector<sc::Ensemble> alone;
  for (std::size_t s = 0; s < 2; ++s)
    alone.push_back(sc::analyze_files({run_->cases[0][s].run_path().string()}, {}, false,
                                      small_window(), &stage)[0].analysis.ensemble);
  const sc::Ensemble& both = rows[0].analysis.ensemble;
  EXPECT_DOUBLE_EQ(both.wall_coulomb_share, 0.5 * (alone[0].wall_coulomb_share + alone[1].wall_coulomb_share));
  EXPECT_DOUBLE_EQ(both.pair_coulomb_share, 0.5 * (alone[0].pair_coulomb_share + alone[1].pair_coulomb_share));
  EXPECT_NEAR(both.wall_coulomb_share_se,
              0.5 * std::abs(alone[0].wall_coulomb_share - alone[1].wall_coulomb_share), 1e-12);
  EXPECT_NEAR(both.pair_coulomb_share_se,
              0.5 * std::abs(alone[0].pair_coulomb_share - alone[1].pair_coulomb_share), 1e-12);
  EXPECT_GT(both.pair_coulomb_share, 0.0);  // a settled packing has some sliding contacts
  EXPECT_EQ(alone[0].pair_coulomb_share_se, 0.0);  // one seed: no error
}

TEST_F(TinySweep, MissingAndCorruptRunFiles) {
  const fs::path missing = *dir_ / "nothing.h5";
  try {
    sc::read_run(missing.string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  const fs::path garbage = *dir_ / "garbage.h5";
  std::ofstream(garbage) << "not an HDF5 file";
  EXPECT_THROW(sc::read_run(garbage.string()), std::invalid_argument);
  // A truncated copy of a real run file.
  const fs::path truncated = *dir_ / "truncated.h5";
  fs::copy_file(run_->cases[0][0].run_path(), truncated);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  try {
    sc::read_run(truncated.string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(truncated.string()), std::string::npos) << e.what();
  }
}

TEST_F(TinySweep, NaNInAProfileIsRefused) {
  const fs::path copy = *dir_ / "nan.h5";
  fs::copy_file(run_->cases[0][0].run_path(), copy, fs::copy_options::overwrite_existing);
  {
    const hid_t f = H5Fopen(copy.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t d = H5Dopen2(f, "/observables/sigma_zz/value", H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    hsize_t dims[2];
    H5Sget_simple_extent_dims(space, dims, nullptr);
    std::vector<double> v(dims[0] * dims[1], std::numeric_limits<double>::quiet_NaN());
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(space);
    H5Dclose(d);
    H5Fclose(f);
  }
  try {
    sc::analyze_files({copy.string()}, {}, false, small_window(), nullptr);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sigma_zz"), std::string::npos) << what;
    EXPECT_NE(what.find("nan.h5"), std::string::npos) << what;
  }
}

TEST_F(TinySweep, WindowTooSmallForTheModels) {
  sc::AnalysisOptions options;
  options.window = {5.0, 3.0};
  try {
    sc::analyze_sweep(*run_, {}, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--window-top"), std::string::npos) << e.what();
  }
}

TEST_F(TinySweep, MissingStageIsNamed) {
  sc::EnsembleOptions ensemble;
  ensemble.stage = "relax";
  try {
    sc::analyze_sweep(*run_, ensemble, small_window());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no stage 'relax'"), std::string::npos) << e.what();
  }
}

TEST(BatchFilling, ApparentMassCurveIsFittedFromTheBatches) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const fs::path dir = sc::testing::scratch_dir("batches");
  const fs::path base = dir / "base.toml";
  std::ofstream(base) << sc::default_base_scenario();
  const sc::CaseCache cache(dir, sc::testing::real_dem(), base);
  sc::SweepOptions options;
  options.mu_w = {0.5};
  options.seeds = 1;
  options.radius_fixed = 2.0;
  options.count_fixed = 100;
  options.packing = sc::PackingMode::own;
  options.dem_sets = {"motion.wall=none", "settle.max_time=5", "time.dt=4e-4",
                      "pour.settle_batches=true", "pour.batch_size=25"};
  const sc::SweepRun run = sc::run_sweep(cache, options, {1, false, "runs"});
  const auto rows = sc::analyze_sweep(run, {}, small_window());
  ASSERT_EQ(rows.size(), 1u);
  const sc::CaseAnalysis& c = rows[0].analysis;
  EXPECT_EQ(c.ensemble.batch_m_fill.size(), 4u);
  EXPECT_EQ(c.apparent_mass_source, "batch filling");
  ASSERT_TRUE(c.apparent_mass.has_value());
  EXPECT_EQ(c.apparent_mass->goodness.points, 4u);
  // The run file records the step of each batch's sample, so that its kinetic energy is known.
  std::size_t run_files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename() != "run.h5") continue;
    ++run_files;
    const siloscope::dem::RunData r = sc::read_run(entry.path().string());
    ASSERT_EQ(r.batch_step.size(), 4u);
    for (std::size_t b = 0; b < r.batch_step.size(); ++b) {
      if (b > 0) EXPECT_GT(r.batch_step[b], r.batch_step[b - 1]);
      const auto at = std::find(r.sample_step.begin(), r.sample_step.end(), r.batch_step[b]);
      ASSERT_NE(at, r.sample_step.end()) << "batch " << b << " has no sample";
      EXPECT_EQ(r.apparent_mass[at - r.sample_step.begin()], r.batch_apparent_mass[b]);
    }
  }
  EXPECT_EQ(run_files, 1u);
  fs::remove_all(dir);
}

// Seeds of a shared-packing sweep start from their own seed's packing: --from must still group
// them into one point, and must not group runs that differ in anything else.
TEST(SeedGroupKey, IgnoresSeedThreadsAndThePackingOnly) {
  const std::string a = "preset = \"paper\"\nseed = 3\nthreads = 0\n\n[walls]\nmu_cylinder = 0.2\n"
                        "\n[initial]\npacking = \"/cache/aaa/run.h5\"\n\n[motion]\nvelocity = 0.001\n";
  std::string b = a;
  b.replace(b.find("seed = 3"), 8, "seed = 4");
  b.replace(b.find("threads = 0"), 11, "threads = 2");
  b.replace(b.find("aaa"), 3, "bbb");
  EXPECT_EQ(sc::seed_group_key(a), sc::seed_group_key(b));
  std::string c = a;
  c.replace(c.find("mu_cylinder = 0.2"), 17, "mu_cylinder = 0.4");
  EXPECT_NE(sc::seed_group_key(a), sc::seed_group_key(c));
  std::string d = a;  // a key named like a skipped one, in another section, still counts
  d.replace(d.find("velocity = 0.001"), 16, "seed = 0.001");
  EXPECT_NE(sc::seed_group_key(a), sc::seed_group_key(d));
}

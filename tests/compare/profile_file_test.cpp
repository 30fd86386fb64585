// External profiles: the LAMMPS fixtures are fix ave/chunk output of a real LAMMPS run
// (tests/data/lammps/make_profiles.sh), the CSV the Python example's.
#include <gtest/gtest.h>

#include "error_text.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>

#include "siloscope/compare/profile_file.hpp"

using namespace siloscope::compare;
using siloscope::testing::error_text;

namespace {

const std::string kLammps = SILOSCOPE_TEST_DATA_DIR "/lammps/";

std::string write_temp(const std::string& text) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("siloscope_profile_" + std::to_string(::getpid()) + ".csv")).string();
  std::ofstream(path) << text;
  return path;
}

ProfileFileOptions lammps_options(ChunkValue value = ChunkValue::sum) {
  ProfileFileOptions o;
  o.radius = 10.0;
  o.stress_column = "v_szz";
  o.chunk_value = value;
  return o;
}

}  // namespace

TEST(ProfileFile, LammpsChunksGiveStressAndDensityPerSlab) {
  const ExternalProfile p = read_profile_file(kLammps + "silo_seed1.profile", lammps_options());
  EXPECT_EQ(p.format, "lammps-ave-chunk");
  EXPECT_FALSE(p.by_depth);
  ASSERT_GT(p.position.size(), 50u);
  EXPECT_EQ(p.timestep, 2000);
  for (std::size_t k = 0; k < p.position.size(); ++k) EXPECT_DOUBLE_EQ(p.position[k], 0.5 + double(k));
  // Every bead is counted once: the density integrates back to the 20000 beads of the run.
  const double slab_volume = std::numbers::pi * 100.0;
  double beads = 0.0;
  for (double phi : p.phi) beads += phi * slab_volume / (std::numbers::pi / 6.0);
  EXPECT_NEAR(beads, 20000.0, 1e-6);
  // A settled column: bulk phi near 0.6, stress falling from ~55 m g/d^2 at the floor to ~0.
  std::vector<double> phi = p.phi;
  std::sort(phi.begin(), phi.end());
  EXPECT_NEAR(phi[phi.size() / 2], 0.6, 0.05);
  EXPECT_GT(p.sigma_zz.front(), 40.0);
  EXPECT_LT(p.sigma_zz.back(), 0.05 * p.sigma_zz.front());
}

TEST(ProfileFile, MeanPerBeadIsScaledByTheChunkCount) {
  const ExternalProfile sum = read_profile_file(kLammps + "silo_seed1.profile", lammps_options());
  const ExternalProfile mean = read_profile_file(kLammps + "silo_seed1.profile", lammps_options(ChunkValue::mean));
  const double slab_volume = std::numbers::pi * 100.0;
  for (std::size_t k = 0; k < sum.position.size(); ++k) {
    const double count = sum.phi[k] * slab_volume / (std::numbers::pi / 6.0);
    EXPECT_NEAR(mean.sigma_zz[k], sum.sigma_zz[k] * count, 1e-9 * std::abs(mean.sigma_zz[k]) + 1e-12);
  }
}

TEST(ProfileFile, LammpsFileNeedsRadiusAndAColumnThatExists) {
  ProfileFileOptions o = lammps_options();
  o.radius.reset();
  EXPECT_NE(error_text([&] { read_profile_file(kLammps + "silo_seed1.profile", o); }).find("--radius"), std::string::npos);
  o = lammps_options();
  o.stress_column = "v_sxx";
  EXPECT_NE(error_text([&] { read_profile_file(kLammps + "silo_seed1.profile", o); })
                .find("no column 'v_sxx' (its columns: Chunk, Coord1, Ncount, v_szz)"),
            std::string::npos);
}

TEST(ProfileFile, CsvWithDepthsAndHeaderValues) {
  const ExternalProfile p = read_profile_file(SILOSCOPE_SOURCE_DIR "/examples/janssen_profile.csv", {});
  EXPECT_EQ(p.format, "csv");
  EXPECT_TRUE(p.by_depth);
  EXPECT_DOUBLE_EQ(p.radius, 10.0);
  EXPECT_DOUBLE_EQ(p.rho, 1.15);
  ASSERT_EQ(p.position.size(), 40u);
  EXPECT_EQ(p.sigma_zz_se.size(), 40u);
  EXPECT_TRUE(p.phi.empty());
  ProfileFileOptions o;
  o.radius = 7.0;  // the command line wins over the header
  EXPECT_DOUBLE_EQ(read_profile_file(SILOSCOPE_SOURCE_DIR "/examples/janssen_profile.csv", o).radius, 7.0);
}

TEST(ProfileFile, CsvErrorsNameTheLineAndTheFix) {
  std::string path = write_temp("# radius = 3\nh,z,sigma_zz\n1,2,3\n");
  EXPECT_NE(error_text([&] { read_profile_file(path, {}); }).find(path + ":2: the header must name exactly one of 'h'"),
            std::string::npos);
  path = write_temp("# radius = 3\nz,sigma_zz\n0.5,3\n1.5,x\n2.5,1\n");
  EXPECT_NE(error_text([&] { read_profile_file(path, {}); }).find(path + ":4: 'x' is not a number"), std::string::npos);
  path = write_temp("# radius = 3\nz,sigma_zz\n0.5,3\n1.5,nan\n2.5,1\n");
  EXPECT_NE(error_text([&] { read_profile_file(path, {}); }).find("'nan' is not finite"), std::string::npos);
  path = write_temp("z,sigma_zz\n0.5,3\n1.5,2\n2.5,1\n");
  EXPECT_NE(error_text([&] { read_profile_file(path, {}); }).find("no silo radius"), std::string::npos);
  path = write_temp("# radius = 3\nz,sigma_zz\n0.5,3\n2.5,2\n1.5,1\n");
  EXPECT_NE(error_text([&] { read_profile_file(path, {}); }).find("z must increase"), std::string::npos);
  std::filesystem::remove(path);
}

// ---- the ensemble of external profiles, and its verdict -------------------------------------

#include <random>

#include "siloscope/compare/analysis.hpp"
#include "siloscope/compare/ensemble.hpp"

TEST(ProfileEnsemble, LammpsSeedsGiveTheRunsColumn) {
  ProfileFileOptions o = lammps_options();
  o.mu_w = 0.5;
  std::vector<ExternalProfile> seeds;
  for (const char* name : {"silo_seed1.profile", "silo_seed2.profile"}) seeds.push_back(read_profile_file(kLammps + name, o));
  const Ensemble e = make_profile_ensemble(seeds, EnsembleOptions{});
  EXPECT_EQ(e.seeds, 2u);
  // The packings' highest bead tops are at 56.45 and 56.35 d (data/packings/README.md). Counted
  // by centre, phi falls to half its bulk value about where the top layer's centres are, half a
  // bead or more below that.
  EXPECT_LT(e.z_surface, 56.45);
  EXPECT_GT(e.z_surface, 54.0);
  EXPECT_NEAR(e.phi_bulk, 0.606, 0.03);
  // The density below the surface holds the 20000 beads of the run, less the loose top.
  EXPECT_NEAR(e.m_fill, 20000.0, 0.02 * 20000.0);
  // The floor carries a share of the column (a wall with mu_w = 0.5 holds the rest).
  EXPECT_GT(e.m_app / e.m_fill, 0.5);
  EXPECT_LT(e.m_app / e.m_fill, 1.0);
  EXPECT_GT(e.sigma_zz_se.at(10), 0.0);  // two seeds: error bars
  o.mu_w.reset();
  seeds = {read_profile_file(kLammps + "silo_seed1.profile", o)};
  EXPECT_NE(error_text([&] { make_profile_ensemble(seeds, EnsembleOptions{}); }).find("--profile-mu-w"), std::string::npos);
}

TEST(ProfileEnsemble, DepthFilesOfAJanssenColumnAreJudgedJanssen) {
  // Three seeds of a Janssen column (R = 5 d, rho = 1.15, l = 6 d) with a whole-profile offset
  // of 1% per seed and 1% slab noise, written as CSV files with depths h.
  std::mt19937_64 random(20261217);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<ExternalProfile> seeds;
  ProfileFileOptions o;
  for (int s = 0; s < 3; ++s) {
    std::ostringstream csv;
    csv << "# radius = 5\n# rho = 1.15\n# mu_w = 0.5\nh,sigma_zz\n";
    const double offset = 1.0 + 0.01 * unit(random);
    for (int k = 0; k < 30; ++k) {
      const double h = 0.5 + k;
      csv << h << "," << 1.15 * 6.0 * (1.0 - std::exp(-h / 6.0)) * offset * (1.0 + 0.01 * unit(random)) << "\n";
    }
    const std::string path = write_temp(csv.str());
    seeds.push_back(read_profile_file(path, o));
    std::filesystem::remove(path);
  }
  const Ensemble e = make_profile_ensemble(seeds, EnsembleOptions{});
  EXPECT_DOUBLE_EQ(e.z_surface, 30.0);  // the deepest row's slab lies on the floor
  AnalysisOptions a;
  a.verdict.resamples = 200;
  const CaseAnalysis c = analyze(e, a);
  EXPECT_EQ(c.assessment.verdict, "Janssen holds") << c.assessment.reason;
  EXPECT_NEAR(c.l, 6.0, 0.2);
  EXPECT_TRUE(std::isnan(c.k_measured));  // no wall stresses in the files
}

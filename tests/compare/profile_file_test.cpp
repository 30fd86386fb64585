// External profiles: the LAMMPS fixtures are fix ave/chunk output of a real LAMMPS run
// (tests/data/lammps/make_profiles.sh), the CSV the Python example's.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>

#include "siloscope/compare/profile_file.hpp"

using namespace siloscope::compare;

namespace {

const std::string kLammps = SILOSCOPE_TEST_DATA_DIR "/lammps/";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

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
  EXPECT_NE(error_of([&] { read_profile_file(kLammps + "silo_seed1.profile", o); }).find("--radius"), std::string::npos);
  o = lammps_options();
  o.stress_column = "v_sxx";
  EXPECT_NE(error_of([&] { read_profile_file(kLammps + "silo_seed1.profile", o); })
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
  EXPECT_NE(error_of([&] { read_profile_file(path, {}); }).find(path + ":2: the header must name exactly one of 'h'"),
            std::string::npos);
  path = write_temp("# radius = 3\nz,sigma_zz\n0.5,3\n1.5,x\n2.5,1\n");
  EXPECT_NE(error_of([&] { read_profile_file(path, {}); }).find(path + ":4: 'x' is not a number"), std::string::npos);
  path = write_temp("# radius = 3\nz,sigma_zz\n0.5,3\n1.5,nan\n2.5,1\n");
  EXPECT_NE(error_of([&] { read_profile_file(path, {}); }).find("'nan' is not finite"), std::string::npos);
  path = write_temp("z,sigma_zz\n0.5,3\n1.5,2\n2.5,1\n");
  EXPECT_NE(error_of([&] { read_profile_file(path, {}); }).find("no silo radius"), std::string::npos);
  path = write_temp("# radius = 3\nz,sigma_zz\n0.5,3\n2.5,2\n1.5,1\n");
  EXPECT_NE(error_of([&] { read_profile_file(path, {}); }).find("z must increase"), std::string::npos);
  std::filesystem::remove(path);
}

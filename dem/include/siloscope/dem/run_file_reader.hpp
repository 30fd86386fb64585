// The reader of finished run files: what the comparison layer and `dem analyze` take from a run
// (the resolved scenario, slab edges and every sample), without the engine. It sees neither the
// simulation nor the protocol; the writer, the checkpoint and the sidecars are in run_file.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace siloscope::dem {

// The run file's layout revision, /h5md/creator@run_file_format (absent in files of format 1).
//   1: trajectory rows of beads not yet poured hold NaN; box@dimension an array of one
//   2: a time-dependent /particles/grains/id marks them by its fill value kAbsentId (H5MD's
//      convention for a varying number of particles); box@dimension a scalar; units on the
//      particle data. Readers of this code read both.
inline constexpr int kRunFileFormat = 2;
inline constexpr std::int64_t kAbsentId = -1;

// What a reader needs of a finished run: the resolved scenario, slab edges, and every sample.
struct RunData {
  std::string scenario_toml;
  std::vector<double> slab_edges;
  std::vector<std::string> stage_names;
  std::vector<std::int64_t> stage_end_steps;
  std::vector<std::int64_t> sample_step;
  std::vector<double> sample_time;
  std::vector<std::int64_t> sample_stage;
  std::vector<double> apparent_mass, filling_mass, kinetic_energy_per_bead;
  std::vector<double> pair_coulomb_share, wall_coulomb_share;
  std::vector<double> particle_count, cylinder_force_z, coordination, wall_velocity;
  std::vector<std::string> stage_ended_by;
  // [sample][slab]
  std::vector<std::vector<double>> sigma_zz, sigma_zz_kinetic, volume_fraction, sigma_rr_wall,
      tau_rz_wall, wall_mobilisation, sigma_zz_cg, volume_fraction_cg, pair_histogram,
      wall_histogram;
  std::vector<double> floor_coulomb_share, momentum_residual, floor_stress_force,
      floor_stress_profile;
  std::vector<double> batch_filling_mass, batch_apparent_mass;  // batch filling, if any
  std::vector<std::int64_t> batch_step;  // the step each batch was sampled at (its sample's)
  double silo_radius = 0.0;
  double mu_cylinder = 0.0;
  double diameter = 1.0;
  double gravity = 1.0;
  double bead_mass = 1.0;
  // Index of the last sample taken in the named stage; throws if the run has no such stage.
  std::size_t last_sample_of(const std::string& stage) const;
};

// Throws h5::Error, naming the file and what is wrong, for anything that is not a readable run
// file (a checkpoint is one: it holds the samples so far).
RunData read_run_file(const std::string& path);
// True for the run file of a finished run, false for a checkpoint; throws, naming the file and
// what is wrong, for anything that is not a readable run file.
bool run_is_complete(const std::string& path);
// The silo radius a run file (/parameters@silo.radius) or a bare packing
// (/parameters@silo_radius) records; none if it records none.
std::optional<double> recorded_silo_radius(const std::string& path);

}  // namespace siloscope::dem

// The run file: an HDF5 file laid out after H5MD 1.1, written whole to a temporary name and
// renamed, so a reader never sees half a file; and the reader the comparison layer uses.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "siloscope/dem/protocol.hpp"
#include "siloscope/dem/simulation.hpp"

namespace siloscope::dem {

namespace h5 {
class File;
}

// Sidecars next to the run file RUN.h5: RUN.xdmf (ParaView: the beads of every frame with
// radius and velocity, reading the HDF5 datasets) and RUN.dump (a LAMMPS-style text dump that
// OVITO reads). Same overwrite rule and temporary-name-then-rename as the run file.
void write_sidecars(const std::string& run_path, const Protocol& protocol, bool overwrite);
std::string sidecar_path(const std::string& run_path, const std::string& extension);

// Throws unless `path` can be written: not empty, not a directory, in a writable directory that
// exists, and not an existing file unless `overwrite`. Called before any work is done.
void check_output_path(const std::string& path, bool overwrite);

void write_run_file(const std::string& path, const Protocol& protocol, bool overwrite);
// The run file and its sidecars, each written whole under a temporary name; renamed into place
// only once all are written, so that a failure (a full disk) leaves the earlier files as they
// were and no part file behind.
void write_outputs(const std::string& run_path, const Protocol& protocol, bool overwrite);
// The run file and its sidecars' paths.
std::vector<std::string> output_paths(const std::string& run_path);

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
      tau_rz_wall, wall_mobilisation, sigma_zz_cg, volume_fraction_cg, pair_histogram, wall_histogram;
  std::vector<double> floor_coulomb_share, momentum_residual, floor_stress_force, floor_stress_profile;
  std::vector<double> batch_filling_mass, batch_apparent_mass;  // batch filling, if any
  double silo_radius = 0.0;
  double mu_cylinder = 0.0;
  double diameter = 1.0;
  double gravity = 1.0;
  double bead_mass = 1.0;
  // Index of the last sample taken in the named stage; throws if the run has no such stage.
  std::size_t last_sample_of(const std::string& stage) const;
};

RunData read_run_file(const std::string& path);
// True for the run file of a finished run, false for a checkpoint; throws, naming the file and
// what is wrong, for anything that is not a readable run file.
bool run_is_complete(const std::string& path);

// The simulation state saved in a run file's /checkpoint group (its final state, or where an
// interrupted run stopped).
SimulationState read_final_state(const std::string& path);
// The silo radius a run file (/parameters@silo.radius) or a bare packing
// (/parameters@silo_radius) records; none if it records none.
std::optional<double> recorded_silo_radius(const std::string& path);

// Rebuilds a protocol from a checkpoint (scenario, state, protocol position, samples so far, and
// the trajectory frames unless they were spooled: see spooled_frames).
Protocol resume_protocol(const std::string& checkpoint_path);
// How many frames the spool held when the checkpoint was written, and the spool's token; none if
// the checkpoint holds its frames itself.
struct SpooledFrames {
  std::size_t count;
  std::uint64_t token;
};
std::optional<SpooledFrames> spooled_frames(const std::string& checkpoint_path);

// Arrays of 3-vectors as run files and frame spools store them, [N, 3] doubles: written in place
// (compressed unless told not), and read back (throws, naming `what`, unless a multiple of 3).
void write_vectors(h5::File& f, const std::string& name, const std::vector<Vec3>& v, bool compress = true);
std::vector<Vec3> unflatten(const std::vector<double>& v, const std::string& what);

// Where a run writing `out` keeps its checkpoint, and its spooled frames, while it is not
// finished.
inline std::string checkpoint_path_for(const std::string& out) { return out + ".checkpoint"; }
inline std::string frame_spool_path_for(const std::string& out) { return out + ".frames"; }

}  // namespace siloscope::dem

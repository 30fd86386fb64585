// Stress profiles measured elsewhere (another DEM code, an experiment): a CSV table or LAMMPS
// `fix ave/chunk` output of a `compute chunk/atom bin/1d z` chunking, one file per seed.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace siloscope::compare {

// What a LAMMPS chunk column holds: the per-bead sigma_zz times its volume (compute stress/atom,
// sign turned so that compression is positive) summed over the chunk (`norm none`), or its mean
// per bead (the default normalisation), which is multiplied by the chunk's Ncount.
enum class ChunkValue { sum, mean };
ChunkValue parse_chunk_value(const std::string& text);  // "sum" or "mean"

struct ProfileFileOptions {
  std::string stress_column;  // LAMMPS: the chunk column with the stress (e.g. v_szz)
  ChunkValue chunk_value = ChunkValue::sum;
  // Given on the command line; otherwise read from the file's "# radius = R" header lines.
  std::optional<double> radius, rho, mu_w, mu;
};

// One seed's profile in the units of the bead (d, m, g): either heights z above the floor
// (ascending) or depths h below the free surface, with sigma_zz (m g/d^2) and, where the file has
// them, its standard error and the volume fraction phi.
struct ExternalProfile {
  std::string path;
  std::string format;  // "csv" or "lammps-ave-chunk"
  bool by_depth = false;                                     // h given instead of z
  std::vector<double> position;                              // z, or h when by_depth
  std::vector<double> sigma_zz, sigma_zz_se, phi;            // se and phi may be empty
  double radius = std::numeric_limits<double>::quiet_NaN();  // d
  double rho = std::numeric_limits<double>::quiet_NaN();     // m/d^3 (NaN: from phi)
  double mu_w = std::numeric_limits<double>::quiet_NaN();
  double mu = std::numeric_limits<double>::quiet_NaN();
  std::int64_t timestep = -1;  // LAMMPS: the last block's step
};

struct Ensemble;
struct EnsembleOptions;

// One point from profiles measured elsewhere, one per seed, on one grid and for one silo: the
// seeds' sigma_zz on the files' slabs, the free surface at h = 0 for depth files (the deepest row
// is the slab on the floor), or from phi for height files; rho from the files, else from phi.
// Without wall stresses, f and k_meas stay unknown (NaN). Throws naming the file and the fix.
Ensemble make_profile_ensemble(const std::vector<ExternalProfile>& seeds, const EnsembleOptions& options);

// Reads a CSV (header row naming `h` or `z`, `sigma_zz`, optional `sigma_zz_se` and `phi`;
// `# key = value` comment lines for radius, rho, mu_w, mu) or a LAMMPS ave/chunk file (its last
// block; the bin width from the Coord1 spacing; phi from Ncount, beads of d = 1). Errors name the
// file, the line and the fix.
ExternalProfile read_profile_file(const std::string& path, const ProfileFileOptions& options);

}  // namespace siloscope::compare

// Packings from other DEM codes: a LAMMPS data file (atom_style sphere) or the last snapshot of a
// LAMMPS or LIGGGHTS text dump, checked against the silo and written as a packing file that
// `initial.packing` reads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "siloscope/dem/contact_law.hpp"

namespace siloscope::dem {

enum class PackingFormat { LammpsData, LammpsDump, LiggghtsDump };
// "lammps-data", "lammps-dump", "liggghts-dump"; throws naming the accepted names otherwise.
PackingFormat parse_packing_format(const std::string& name);
const char* to_string(PackingFormat format);

// The beads of the file in the file's own units, ordered by id.
struct ForeignPacking {
  std::vector<std::int64_t> id;
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<double> radius;
  std::vector<double> density;  // per bead where the file has it (data files), else empty
  bool has_velocity = false;
  bool has_angular_velocity = false;
  std::int64_t timestep = 0;  // the dump's snapshot; 0 for a data file
};

// Parses `path`; errors name the file, the line and what is wrong.
ForeignPacking read_foreign_packing(const std::string& path, PackingFormat format);

// How the file's units map onto dem's (d = 1 of the reference bead, m = 1, g = 1): lengths are
// divided by `length`, velocities by sqrt(gravity * length), angular velocities multiplied by
// sqrt(length / gravity). The LAMMPS `units lj` packings of the benchmark need neither.
struct UnitConversion {
  double length = 1.0;
  double gravity = 1.0;
};

struct ImportReport {
  std::size_t beads = 0;
  bool has_velocity = false, has_angular_velocity = false;
  double top = 0.0;              // highest bead top, in d
  double diameter_min = 0.0, diameter_max = 0.0;
};

// Converts units, checks that every bead lies inside the cylinder r < R about the z axis and above
// the floor z = 0 (an overlap with a wall of up to `kWallOverlapTolerance` of the bead's radius is
// a settled contact and accepted; more names the bead's id), and writes the packing file to a
// temporary name renamed into place (refused if `out` exists unless `overwrite`).
inline constexpr double kWallOverlapTolerance = 0.1;
ImportReport import_packing(const ForeignPacking& packing, const UnitConversion& units,
                            double silo_radius, const std::string& source, const std::string& out,
                            bool overwrite);

}  // namespace siloscope::dem

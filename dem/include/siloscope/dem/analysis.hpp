// Post-run analysis of a run file: the apparent-mass curve read off one column's stress profile,
// and a text summary of what the run measured.
#pragma once

#include <string>
#include <vector>

#include "siloscope/dem/run_file.hpp"

namespace siloscope::dem {

// M_app(M_fill) from a single profile (docs/physics.md): at each slab boundary below the surface,
// the mass above it against pi R^2 sigma_zz / g there (sigma_zz interpolated between slab
// centres). Ordered from the surface down.
struct ProfileMassCurve {
  std::vector<double> depth;         // d, from the free surface
  std::vector<double> filling_mass;  // m, the mass above
  std::vector<double> apparent_mass; // m
};
ProfileMassCurve profile_mass_curve(const RunData& run, std::size_t sample);

// The surface: the top edge of the highest slab whose volume fraction is at least half the
// column's median (the rule compare also states).
double free_surface_height(const std::vector<double>& volume_fraction, const std::vector<double>& edges);

std::string summarize(const RunData& run);

}  // namespace siloscope::dem

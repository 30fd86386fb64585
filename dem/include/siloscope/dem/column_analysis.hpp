// Column analysis: what a granular column's slab profiles say, on plain numbers only (no engine,
// no run file): the free surface, the bulk density, M_app(M_fill) read off a profile, the momentum
// balance, and the statistics over seeds. One definition of each, used by the engine's run-time
// diagnostics, `dem analyze` and compare (docs/physics.md, Measurements).
//
// Profiles are per slab: z holds the slab centres above the floor (ascending, evenly spaced),
// and phi, sigma_zz, tau_rz one value per slab. Units are the run's (d, m, m g/d^2).
#pragma once

#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

namespace siloscope::dem {

// Volume of a bead of diameter d over d^3: pi/6.
inline constexpr double kBeadVolumePerDiameterCubed = std::numbers::pi / 6.0;

// pi d^3 / 6.
double bead_volume(double diameter);
// The material density of the grains, rho_grain = m / (pi d^3 / 6); 6/pi for m = d = 1.
double grain_density(double bead_mass, double diameter);

// Median of the values (the mean of the middle two for an even count); NaN for none.
double median(std::vector<double> values);

// Mean over seeds and its standard error s / sqrt(n) (s with n - 1); standard error 0 for one
// value, both NaN for none.
struct MeanAndError {
  double mean = 0.0;
  double standard_error = 0.0;
};
MeanAndError mean_and_standard_error(std::span<const double> per_seed);

// The free surface z_s and the bulk volume fraction of one phi profile.
//
// The rule: phi_bulk is the median phi of the filled slabs (at least half as full as the fullest),
// without the first 2 d above the floor (layering against the flat floor) when at least two
// filled slabs remain without them. z_s is where phi, linear between slab centres, falls to
// `fraction` phi_bulk above the highest slab at or above that level; the top slab's upper edge if
// that slab is the top one. Why this rule: it does not depend on the slab thickness beyond the
// interpolation (a rule on slab edges moves z_s in steps of dz), a sparse top layer or one bead
// resting on the surface moves it by less than a slab, and the median of the bulk is not pulled
// by the floor's layering or the loose top slabs.
struct FreeSurface {
  double z = 0.0;
  double phi_bulk = 0.0;
};
inline constexpr double kSurfaceFraction = 0.5;  // the default `fraction`
// Throws std::invalid_argument for no slabs, z and phi of unequal length, or an empty column.
FreeSurface free_surface(std::span<const double> z, std::span<const double> phi, double fraction,
                         double diameter);

// M_fill(h): the mass above depth h below z_s, pi R^2 integral of phi rho_grain from the surface
// down to h, each slab's phi constant over its thickness.
double filling_mass_above(std::span<const double> z, std::span<const double> phi, double z_surface,
                          double depth, double radius, double grain_density);

// M_app(M_fill) read off a column's own profile (docs/physics.md, Apparent mass): at each slab
// centre below the surface, depth h = z_s - z, M_fill(h) as above and M_app(h) = pi R^2
// sigma_zz(h) / g. Ordered from the floor up (slab order).
struct ProfileMassCurve {
  std::vector<double> depth;          // h, d
  std::vector<double> filling_mass;   // m
  std::vector<double> apparent_mass;  // m
  std::vector<std::size_t> slab;      // the slab of each point
};
ProfileMassCurve profile_mass_curve(std::span<const double> z, std::span<const double> phi,
                                    std::span<const double> sigma_zz, double z_surface,
                                    double radius, double gravity, double grain_density);

// The momentum balance of a column at rest, d sigma_zz/dh = rho(h) g - (2/R) tau_rz (h depth,
// tau_rz the wall's upward friction per area), checked two ways on the slabs below z_s:
// - locally: the residual -d sigma_zz/dz - rho g + (2/R) tau_rz per slab by centred
//   differences (slabs whose two neighbours are below the surface), RMS over the mean rho g;
// - integrated: rho g - (2/R) tau_rz integrated down from the top slab (trapezoids between slab
//   centres) against the measured sigma_zz, RMS over the mean sigma_zz.
// And the floor stress: the floor force over pi R^2 against the profile extrapolated linearly
// from its two lowest slabs to z = 0 (the lowest centre at dz/2). And the column's forces: at
// rest the floor force and the wall's friction 2 pi R integral tau_rz dz carry the weight
// g pi R^2 integral phi rho_grain dz.
struct MomentumBalance {
  std::vector<double> residual;     // local, per slab, m g/d^2 (NaN where not evaluated)
  double rms_relative = 0.0;        // local RMS residual over rho_bulk g (0 if none evaluated)
  double integrated_rms = 0.0;      // integrated RMS difference over mean sigma_zz
  double floor_stress_force = 0.0;  // floor force / (pi R^2)
  double floor_stress_profile = 0.0;
  double weight = 0.0;               // g times the mass the phi profile holds
  double wall_friction_force = 0.0;  // upward
  double force_residual = 0.0;       // (floor force + wall friction - weight) / weight
};
struct ColumnProfile {
  std::span<const double> z, phi, sigma_zz, tau_rz;
  double radius = 0.0, gravity = 1.0, grain_density = 0.0;
};
MomentumBalance momentum_balance(const ColumnProfile& column, double z_surface, double floor_force);

}  // namespace siloscope::dem

// What the paper measures, computed from a simulation without changing it: apparent mass, slab
// stress profiles, wall stresses and the share of contacts at the Coulomb limit.
#pragma once

#include <vector>

#include "siloscope/dem/column_analysis.hpp"
#include "siloscope/dem/simulation.hpp"

namespace siloscope::dem {

// Horizontal slabs [z0 + k dz, z0 + (k+1) dz), k < count.
struct SlabGrid {
  double z0 = 0.0;
  double dz = 1.0;
  int count = 0;
  std::vector<double> edges() const;
};

// Per-slab averages over the cross-section pi R^2 (stresses compressive positive, m g/d^2).
struct SlabProfiles {
  std::vector<double> sigma_zz;          // contact + kinetic, wall contacts included
  std::vector<double> sigma_zz_kinetic;  // the kinetic part alone
  std::vector<double> volume_fraction;   // phi(z)
  std::vector<double> sigma_rr_wall;     // normal stress on the cylinder
  std::vector<double> tau_rz_wall;       // upward friction of the cylinder on the grains, per area
  std::vector<double> wall_mobilisation; // mean |F_t|/(mu_w |F_n|) of the cylinder contacts
  std::vector<double> wall_contacts;     // number of cylinder contacts
};

// Fraction of a sphere of radius a, centred at zc, that lies below height z.
double sphere_fraction_below(double z, double zc, double a);

// Each bead's stress (branch vectors to the contact points times contact forces, plus m v v) is
// shared among the slabs in proportion to the part of its volume inside each (docs/physics.md).
SlabProfiles measure_slabs(const Simulation& sim, const SlabGrid& grid);

struct ContactStatistics {
  double epsilon = 1e-3;  // at the limit: |F_t| >= (1 - epsilon) mu |F_n|
  long pair_contacts = 0, pair_at_limit = 0;
  long wall_contacts = 0, wall_at_limit = 0;    // the cylinder
  long floor_contacts = 0, floor_at_limit = 0;
  double coordination = 0.0;  // mean pair contacts per bead, 2 C / N
  std::vector<double> pair_histogram, wall_histogram;  // of |F_t|/(mu |F_n|), bins over [0, 1]

  double pair_share() const { return pair_contacts ? double(pair_at_limit) / pair_contacts : 0.0; }
  double wall_share() const { return wall_contacts ? double(wall_at_limit) / wall_contacts : 0.0; }
};

ContactStatistics contact_statistics(const Simulation& sim, double epsilon = 1e-3, int bins = 20);

// Vertical force on the floor over g, in bead masses.
double apparent_mass(const Simulation& sim);

// Normalised 1D Gaussian kernel exp(-x^2 / 2w^2) / (sqrt(2 pi) w) and its mean along a segment
// from x to x + length, the line integral used for contact stresses (Goldhirsch 2010).
double gaussian_kernel(double x, double width);
double gaussian_segment_mean(double x, double length, double width);

// Coarse-grained fields over the cross-section at heights z (Weinhart et al. 2012, MercuryCG):
// a Gaussian of width w in z; contact stress by the line integral along each branch vector.
struct CoarseGrainedProfile {
  std::vector<double> z;
  double width = 1.0;
  std::vector<double> sigma_zz;         // m g/d^2, compressive positive, wall contacts included
  std::vector<double> volume_fraction;  // phi(z)
  std::vector<double> mass_density;     // m/d^3
};
CoarseGrainedProfile coarse_grain(const Simulation& sim, const std::vector<double>& z, double width);

// The momentum balance of column_analysis.hpp on slab profiles (the run's diagnostic), with the
// free surface found by its rule; no residual (rms 0) while the column is empty.
MomentumBalance momentum_balance(const SlabProfiles& profile, const SlabGrid& grid, double radius,
                                 double gravity, double diameter, double bead_mass,
                                 double floor_force);

}  // namespace siloscope::dem

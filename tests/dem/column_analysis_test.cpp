// Column analysis against exactly constructed columns: the free surface of a packing whose top
// layer is known, M_app(M_fill) of hydrostatic and Janssen profiles against their closed forms,
// the momentum balance of a column in equilibrium, and the seed statistics.
#include "siloscope/dem/column_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "siloscope/dem/measure.hpp"

using namespace siloscope::dem;

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> centres(int slabs, double dz) {
  std::vector<double> z;
  for (int k = 0; k < slabs; ++k) z.push_back((k + 0.5) * dz);
  return z;
}

// phi per slab of unit thickness of a simple cubic packing of `layers` layers of beads of
// diameter 1 at heights 0.5, 1.5, ..., each layer `per_layer` beads in a silo of radius R,
// from the fraction of each sphere inside each slab (sphere_fraction_below).
std::vector<double> lattice_phi(int layers, int per_layer, double radius, int slabs) {
  std::vector<double> phi(slabs, 0.0);
  for (int layer = 0; layer < layers; ++layer)
    for (int k = 0; k < slabs; ++k) {
      const double inside = sphere_fraction_below(k + 1.0, layer + 0.5, 0.5) -
                            sphere_fraction_below(k, layer + 0.5, 0.5);
      phi[k] += per_layer * inside * bead_volume(1.0) / (kPi * radius * radius);
    }
  return phi;
}

}  // namespace

TEST(ColumnAnalysis, GrainDensityIsTheBeadMassOverItsVolume) {
  EXPECT_NEAR(grain_density(1.0, 1.0), 6.0 / kPi, 1e-15);
  EXPECT_NEAR(grain_density(2.0, 0.5), 2.0 / (kPi * 0.125 / 6.0), 1e-12);
  EXPECT_NEAR(bead_volume(2.0), 4.0 / 3.0 * kPi, 1e-15);
}

TEST(ColumnAnalysis, FreeSurfaceOfALatticeIsTheTopOfItsTopLayer) {
  // Layers centred on the slabs: every filled slab holds the same phi, the first empty one none,
  // so phi falls to half between their centres, at the top of the top layer.
  const int layers = 12, slabs = 20;
  const std::vector<double> z = centres(slabs, 1.0);
  const std::vector<double> phi = lattice_phi(layers, 9, 2.0, slabs);
  const FreeSurface s = free_surface(z, phi, kSurfaceFraction, 1.0);
  EXPECT_NEAR(s.z, layers, 1e-12);
  EXPECT_NEAR(s.phi_bulk, 9 * bead_volume(1.0) / (kPi * 4.0), 1e-12);
}

TEST(ColumnAnalysis, FreeSurfaceInterpolatesIntoAPartlyFilledSlabAndIgnoresTheFloorLayering) {
  const std::vector<double> z = centres(20, 1.0);
  std::vector<double> phi(20, 0.0);
  for (int k = 0; k < 10; ++k) phi[k] = 0.6;
  phi[0] = 0.9;  // layering against the floor, not the bulk
  phi[1] = 0.4;
  phi[10] = 0.2;  // a sparse top layer
  const FreeSurface s = free_surface(z, phi, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(s.phi_bulk, 0.6);
  // From phi = 0.6 at z = 9.5 to 0.2 at z = 10.5, phi = 0.3 is reached 3/4 of the way up.
  EXPECT_NEAR(s.z, 10.25, 1e-12);
  // A column filled to the top slab: the surface is the slab's upper edge.
  std::vector<double> full(20, 0.6);
  EXPECT_NEAR(free_surface(z, full, 0.5, 1.0).z, 20.0, 1e-12);
  EXPECT_THROW(free_surface(z, std::vector<double>(20, 0.0), 0.5, 1.0), std::invalid_argument);
  EXPECT_THROW(free_surface(z, std::vector<double>(19, 0.6), 0.5, 1.0), std::invalid_argument);
}

TEST(ColumnAnalysis, HydrostaticProfileGivesMappEqualToMfill) {
  // phi = 0.6 to H = 15 (the surface: the top of the last filled slab), sigma_zz = rho g h.
  const double radius = 3.0, g = 2.0, rho_grain = grain_density(1.0, 1.0), H = 15.0;
  const std::vector<double> z = centres(60, 0.5);
  std::vector<double> phi(60, 0.0), sigma(60, 0.0);
  for (std::size_t k = 0; k < z.size(); ++k)
    if (z[k] < H) {
      phi[k] = 0.6;
      sigma[k] = 0.6 * rho_grain * g * (H - z[k]);
    }
  const double z_s = free_surface(z, phi, kSurfaceFraction, 1.0).z;
  ASSERT_NEAR(z_s, H, 1e-12);
  const ProfileMassCurve c = profile_mass_curve(z, phi, sigma, z_s, radius, g, rho_grain);
  ASSERT_EQ(c.depth.size(), 30u);
  for (std::size_t i = 0; i < c.depth.size(); ++i) {
    const double m = 0.6 * rho_grain * kPi * radius * radius * c.depth[i];
    EXPECT_NEAR(c.filling_mass[i], m, 1e-10 * m + 1e-12);
    EXPECT_NEAR(c.apparent_mass[i], c.filling_mass[i], 1e-10 * m + 1e-12);
  }
  // M_fill halfway through a slab.
  EXPECT_NEAR(filling_mass_above(z, phi, z_s, 3.3, radius, rho_grain),
              0.6 * rho_grain * kPi * radius * radius * 3.3, 1e-10);
}

TEST(ColumnAnalysis, JanssenProfileGivesTheSaturatingMassCurve) {
  // sigma_zz = rho g l (1 - exp(-h/l)) gives M_app = M_sat (1 - exp(-M_fill/M_sat)),
  // M_sat = rho pi R^2 l (docs/physics.md, Continuum models).
  const double radius = 2.5, g = 1.0, rho_grain = grain_density(1.0, 1.0), H = 30.0, l = 4.0;
  const double rho = 0.62 * rho_grain;
  const std::vector<double> z = centres(40, 1.0);
  std::vector<double> phi(40, 0.0), sigma(40, 0.0);
  for (std::size_t k = 0; k < z.size(); ++k)
    if (z[k] < H) {
      phi[k] = 0.62;
      sigma[k] = rho * g * l * (1.0 - std::exp(-(H - z[k]) / l));
    }
  const ProfileMassCurve c = profile_mass_curve(z, phi, sigma, H, radius, g, rho_grain);
  const double m_sat = rho * kPi * radius * radius * l;
  ASSERT_EQ(c.depth.size(), 30u);
  for (std::size_t i = 0; i < c.depth.size(); ++i) {
    const double expected = m_sat * (1.0 - std::exp(-c.filling_mass[i] / m_sat));
    EXPECT_NEAR(c.apparent_mass[i], expected, 1e-10 * m_sat) << "depth " << c.depth[i];
  }
  EXPECT_GT(c.filling_mass.front(), 5.0 * c.apparent_mass.front());  // the deep end is screened
}

TEST(ColumnAnalysis, MomentumBalanceHoldsForAJanssenColumnAndFailsWithoutItsWall) {
  // A column in equilibrium: sigma_zz = rho g l (1 - exp(-h/l)) and the wall friction that
  // carries the rest, tau_rz = (R/2)(rho g - d sigma/dh) = (R/2) sigma / l.
  const double radius = 3.0, g = 1.0, rho_grain = grain_density(1.0, 1.0), H = 20.0, l = 5.0;
  const double dz = 0.05, rho = 0.6 * rho_grain;
  const std::vector<double> z = centres(500, dz);
  std::vector<double> phi(z.size(), 0.0), sigma(z.size(), 0.0), tau(z.size(), 0.0);
  for (std::size_t k = 0; k < z.size(); ++k)
    if (z[k] < H) {
      phi[k] = 0.6;
      sigma[k] = rho * g * l * (1.0 - std::exp(-(H - z[k]) / l));
      tau[k] = 0.5 * radius * sigma[k] / l;
    }
  const double floor_force = kPi * radius * radius * rho * g * l * (1.0 - std::exp(-H / l));
  const ColumnProfile column{z, phi, sigma, tau, radius, g, rho_grain};
  const MomentumBalance mb = momentum_balance(column, H, floor_force);
  EXPECT_LT(mb.rms_relative, 1e-3);    // centred differences: O(dz^2)
  EXPECT_LT(mb.integrated_rms, 5e-3);  // trapezoids from the surface slab: O(dz)
  // Floor force + wall friction = weight.
  EXPECT_NEAR(mb.weight, kPi * radius * radius * rho * g * H, 1e-9 * mb.weight);
  EXPECT_NEAR(mb.force_residual, 0.0, 1e-3);
  EXPECT_NEAR(mb.floor_stress_force, floor_force / (kPi * radius * radius), 1e-12);
  EXPECT_NEAR(mb.floor_stress_profile, mb.floor_stress_force, 1e-4 * mb.floor_stress_force);

  // The same stresses without the wall's friction do not balance the weight.
  const std::vector<double> no_wall(z.size(), 0.0);
  const MomentumBalance off =
      momentum_balance({z, phi, sigma, no_wall, radius, g, rho_grain}, H, floor_force);
  EXPECT_GT(off.rms_relative, 0.2);
  EXPECT_GT(off.integrated_rms, 0.2);
  EXPECT_LT(off.force_residual, -0.2);
}

TEST(ColumnAnalysis, SeedStatistics) {
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(median({})));
  const std::vector<double> x{1.0, 2.0, 6.0};
  const MeanAndError m = mean_and_standard_error(x);
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  // s^2 = (4 + 1 + 9) / 2 = 7; s / sqrt(3)
  EXPECT_NEAR(m.standard_error, std::sqrt(7.0 / 3.0), 1e-15);
  const std::vector<double> one{5.0};
  EXPECT_EQ(mean_and_standard_error(one).standard_error, 0.0);
}

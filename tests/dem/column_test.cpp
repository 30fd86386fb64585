// A small poured and settled column: frictionless walls carry nothing, frictional ones screen.
#include <gtest/gtest.h>

#include "siloscope/dem/measure.hpp"
#include "siloscope/dem/protocol.hpp"

#include <cmath>

using namespace siloscope::dem;

namespace {

// Floor force over g, averaged over `window` tau after the protocol ends.
double settled_apparent_mass(Protocol& protocol) {
  protocol.run();
  Simulation& sim = protocol.simulation();
  double sum = 0;
  const int samples = 50;
  for (int k = 0; k < samples; ++k) {
    sim.run(400);
    sum += apparent_mass(sim);
  }
  return sum / samples;
}

Scenario small_column(double mu_wall) {
  return Scenario::resolve(R"(
[particles]
count = 600
[silo]
radius = 3.0
[walls]
mu_cylinder = )" + std::to_string(mu_wall) + R"(
[pour]
volume_fraction = 0.2
[settle]
ke_threshold = 1e-6
max_time = 60.0
)",
                           "column test", {});
}

}  // namespace

TEST(Column, FrictionlessWallsPutTheWholeWeightOnTheFloor) {
  Protocol protocol(small_column(0.0));
  const double m_app = settled_apparent_mass(protocol);
  EXPECT_NEAR(m_app / 600.0, 1.0, 0.005);
  EXPECT_EQ(protocol.stages().back().ended_by, "quiescent");

  // The profile is hydrostatic: sigma_zz(z) is the weight above z per area, slab by slab.
  const Simulation& sim = protocol.simulation();
  const SlabGrid& grid = protocol.slabs();
  const SlabProfiles prof = measure_slabs(sim, grid);
  const double area = M_PI * 3.0 * 3.0;
  const double rho_grain = grain_density(1.0, 1.0);
  double weight_above = 0.0, worst = 0.0, bulk = 0.0;
  int used = 0;
  for (int k = grid.count - 1; k >= 0; --k) {
    const double slab_weight = prof.volume_fraction[k] * rho_grain * area * grid.dz;
    // Hydrostatic stress at the slab centre: the weight above it, half of its own included.
    const double expected = (weight_above + 0.5 * slab_weight) / area;
    weight_above += slab_weight;
    if (k == 0 || prof.volume_fraction[k] < 0.45) continue;  // the surface and the floor layer
    worst = std::max(worst, std::abs(prof.sigma_zz[k] - expected));
    bulk = std::max(bulk, expected);
    ++used;
  }
  ASSERT_GT(used, 8);
  EXPECT_LT(worst, 0.05 * bulk) << "largest deviation from the weight above, m g/d^2";
  // The floor force and the profile extrapolated to the floor agree.
  const MomentumBalance mb = momentum_balance(prof, grid, 3.0, 1.0, 1.0, 1.0,
                                              -sim.wall_load(WallKind::kFloor).force.z());
  EXPECT_NEAR(mb.floor_stress_profile, mb.floor_stress_force, 0.02 * mb.floor_stress_force);
  EXPECT_LT(mb.rms_relative, 0.3);
  // The coarse-grained field carries the whole mass: integral of rho_cg over z times the area.
  std::vector<double> z;
  for (double h = -5.0; h < grid.count + 5.0; h += 0.05) z.push_back(h);
  const CoarseGrainedProfile cg = coarse_grain(sim, z, 1.0);
  double mass = 0.0;
  for (double rho : cg.mass_density) mass += rho * 0.05 * area;
  EXPECT_NEAR(mass, 600.0, 1e-6 * 600.0);
}

TEST(Column, FrictionalWallsCarryPartOfTheWeight) {
  Protocol protocol(small_column(0.5));
  const double m_app = settled_apparent_mass(protocol);
  EXPECT_LT(m_app / 600.0, 0.9);
  EXPECT_GT(m_app / 600.0, 0.2);
}

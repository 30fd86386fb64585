// A vertical stack of N equal beads on the floor, pressed down by the lid, run to rest by the
// engine: each contact carries the weight of the beads above it plus the lid's force, and its
// overlap is the Hertz law's for that load (docs/physics.md, Contact law),
//   P = k_n delta^(3/2) / sqrt(d_c)   (d_c = d for bead-bead and for bead-wall contacts),
// so that the lid's height fixes the lid's force through sum(delta) = N d - H.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "siloscope/dem/simulation.hpp"

using namespace siloscope::dem;

namespace {

constexpr int kBeads = 6;
constexpr double kDiameter = 1.0, kMass = 1.0, kGravity = 1.0, kLidForce = 10.0;

double hertz_overlap(const ContactParameters& p, double load) {
  return std::pow(load * std::sqrt(kDiameter) / p.k_n, 2.0 / 3.0);
}

// Loads from the floor contact (0) up to the lid's (kBeads).
std::vector<double> closed_form_loads() {
  std::vector<double> load;
  for (int c = 0; c <= kBeads; ++c) load.push_back(kLidForce + (kBeads - c) * kMass * kGravity);
  return load;
}

}  // namespace

TEST(BeadStack, OverlapsAndLidForceAtRestFollowHertzWithTheLoadAbove) {
  ContactParameters law;
  law.k_n = 2e5;
  law.gamma_n = 2000.0;  // strongly damped: rest within a few tau
  law.mu = 0.5;
  std::vector<double> delta;
  double total = 0.0;
  for (double load : closed_form_loads()) {
    delta.push_back(hertz_overlap(law, load));
    total += delta.back();
  }
  const double lid_height = kBeads * kDiameter - total;

  SimulationSettings s;
  s.contact = law;
  s.gravity = Vec3(0, 0, -kGravity);
  s.dt = 2e-4;  // about 100 steps in the stiffest mode's period
  s.sort_every = 0;
  s.walls[0] = Wall{WallKind::kFloor, true, 0.0, Vec3::Zero(), 0.5};
  s.walls[1] = Wall{WallKind::kCylinder, true, 3.0, Vec3::Zero(), 0.5};  // far from the axis
  s.walls[2] = Wall{WallKind::kLid, true, lid_height, Vec3::Zero(), 0.5};
  Simulation sim(s);
  // Evenly spaced between floor and lid, each overlap the mean one: out of equilibrium.
  for (int i = 0; i < kBeads; ++i)
    sim.add_particle(Vec3(0, 0, (i + 0.5) * lid_height / kBeads), Vec3::Zero(), 0.5 * kDiameter,
                     kMass);
  sim.run(30000);  // 6 tau: the slowest mode decays as exp(-4 t)

  std::vector<double> z(kBeads);
  for (std::size_t i = 0; i < sim.particles().size(); ++i) z[i] = sim.particles().position[i].z();
  std::sort(z.begin(), z.end());
  std::vector<double> measured;
  measured.push_back(0.5 * kDiameter - z[0]);  // floor
  for (int i = 0; i + 1 < kBeads; ++i) measured.push_back(kDiameter - (z[i + 1] - z[i]));
  measured.push_back(0.5 * kDiameter - (lid_height - z[kBeads - 1]));  // lid
  for (std::size_t c = 0; c < delta.size(); ++c)
    EXPECT_NEAR(measured[c], delta[c], 1e-6 * delta[c]) << "contact " << c << " from the floor";

  EXPECT_NEAR(sim.wall_load(WallKind::kLid).force.z(), kLidForce, 1e-5 * kLidForce);
  EXPECT_NEAR(-sim.wall_load(WallKind::kFloor).force.z(), kLidForce + kBeads * kMass * kGravity,
              1e-5 * kLidForce);
  EXPECT_TRUE(sim.wall_load(WallKind::kCylinder).force.isZero());
  EXPECT_LT(sim.kinetic_energy(), 1e-12);
}

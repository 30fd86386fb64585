// The elastic energy of the normal Hertzian spring (contact_law.hpp, hertz_normal_energy): the
// closed form of docs/physics.md's law, F_n = sqrt(delta/d) k_n delta, integrated,
// E = (2/5) k_n delta^(5/2) / sqrt(d), and its derivative against the law's force.
#include <gtest/gtest.h>

#include <cmath>

#include "siloscope/dem/contact_law.hpp"

using namespace siloscope::dem;

namespace {

// The law's normal force at rest (no relative velocity, so no dashpot).
double static_normal_force(const ContactParameters& p, double overlap, double d) {
  ContactState c;
  c.overlap = overlap;
  c.normal = Vec3(0, 0, 1);
  c.hertz_diameter = d;
  return hertz_history_force(p, c, Vec3::Zero(), 1e-4).normal_force.z();
}

}  // namespace

TEST(ElasticEnergy, IsTwoFifthsKnDeltaToTheFiveHalvesOverRootD) {
  const ContactParameters p{3e5, 1e5, 50, 0, 0.5};
  for (double d : {0.5, 1.0, 2.0})
    for (double delta : {1e-5, 1e-3, 2e-2}) {
      const double expected = 0.4 * 3e5 * std::pow(delta, 2.5) / std::sqrt(d);
      EXPECT_NEAR(hertz_normal_energy(p, delta, d), expected, 1e-13 * expected)
          << "d " << d << ", delta " << delta;
    }
  EXPECT_EQ(hertz_normal_energy(p, 0.0, 1.0), 0.0);
}

TEST(ElasticEnergy, ItsDerivativeIsTheLawsNormalForce) {
  // dE/d delta by a centred difference (error (h^2/6) E''' ~ 1e-8 relative at h = 1e-4 delta).
  const ContactParameters p{2e5, 2e5 * 2 / 7, 50, 0, 0.5};
  for (double d : {0.8, 1.0, 1.5})
    for (double delta : {2e-4, 1e-3, 5e-3}) {
      const double h = 1e-4 * delta;
      const double derivative =
          (hertz_normal_energy(p, delta + h, d) - hertz_normal_energy(p, delta - h, d)) / (2.0 * h);
      const double force = static_normal_force(p, delta, d);
      EXPECT_NEAR(derivative, force, 1e-6 * force) << "d " << d << ", delta " << delta;
    }
}

TEST(ElasticEnergy, TheWorkOfTheForceOverACompressionIsStored) {
  // Trapezoid sum of F_n d delta from 0 to delta_max over 20000 steps: the stored energy to the
  // quadrature's error, (h^2/12) F'(delta_max), about 1e-9 of it.
  const ContactParameters p{2e5, 2e5 * 2 / 7, 50, 0, 0.5};
  const double delta_max = 4e-3, d = 1.0;
  const int n = 20000;
  double work = 0.0;
  for (int i = 0; i < n; ++i) {
    const double a = delta_max * i / n, b = delta_max * (i + 1) / n;
    work += 0.5 * (b - a) * (static_normal_force(p, a, d) + static_normal_force(p, b, d));
  }
  const double stored = hertz_normal_energy(p, delta_max, d);
  EXPECT_NEAR(work, stored, 1e-6 * stored);
}

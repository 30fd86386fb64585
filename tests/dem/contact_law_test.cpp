// The contact kernel with plain numbers: eqs. 4-5 of the paper and the Coulomb cap.
#include <gtest/gtest.h>

#include <cmath>

#include "siloscope/dem/contact_law.hpp"

using namespace siloscope::dem;

namespace {
ContactState head_on(double overlap, double normal_speed) {
  ContactState c;
  c.overlap = overlap;
  c.normal = Vec3(0, 0, 1);
  c.relative_velocity = Vec3(0, 0, normal_speed);
  c.hertz_diameter = 1.0;
  c.effective_mass = 0.5;
  return c;
}
}  // namespace

TEST(ContactLaw, NormalForceIsHertzianSpringPlusDashpot) {
  const ContactParameters p{2e5, 2e5 * 2 / 7, 50, 0, 0.5};
  const double delta = 1e-3, vn = -0.3;
  const ContactForce f = hertz_history_force(p, head_on(delta, vn), Vec3::Zero(), 1e-4);
  const double expected = std::sqrt(delta) * (2e5 * delta - 0.5 * 50 * vn);
  EXPECT_NEAR(f.normal_force.z(), expected, 1e-12 * expected);
  EXPECT_DOUBLE_EQ(f.normal_force.x(), 0.0);
  EXPECT_TRUE(f.tangential_force.isZero());
  EXPECT_FALSE(f.sliding);
}

TEST(ContactLaw, HertzFactorUsesTheGivenDiameter) {
  const ContactParameters p{1e5, 0, 0, 0, 0.5};
  ContactState c = head_on(4e-3, 0.0);
  c.hertz_diameter = 4.0;
  const ContactForce f = hertz_history_force(p, c, Vec3::Zero(), 1e-4);
  EXPECT_NEAR(f.normal_force.z(), std::sqrt(1e-3) * 1e5 * 4e-3, 1e-9);
}

TEST(ContactLaw, ShearAccumulatesTangentialVelocityAndSpringOpposesIt) {
  const ContactParameters p{2e5, 1e5, 0, 10, 0.5};
  ContactState c = head_on(1e-3, 0.0);
  c.relative_velocity = Vec3(0.01, 0, 0);
  const Vec3 old_shear(1e-6, 0, 0);
  const ContactForce f = hertz_history_force(p, c, old_shear, 1e-4);
  EXPECT_NEAR(f.shear.x(), 1e-6 + 0.01 * 1e-4, 1e-18);
  const double h = std::sqrt(1e-3);
  EXPECT_NEAR(f.tangential_force.x(), -h * (1e5 * f.shear.x() + 0.5 * 10 * 0.01), 1e-12);
  EXPECT_FALSE(f.sliding);
}

TEST(ContactLaw, CoulombCapScalesForceAndResetsTheHistory) {
  const ContactParameters p{2e5, 1e5, 0, 50, 0.3};
  ContactState c = head_on(1e-3, 0.0);
  c.relative_velocity = Vec3(0.0, 2.0, 0);
  const ContactForce f = hertz_history_force(p, c, Vec3(0, 1e-3, 0), 1e-4);
  ASSERT_TRUE(f.sliding);
  const double fn = f.normal_force.norm();
  EXPECT_NEAR(f.tangential_force.norm(), 0.3 * fn, 1e-12 * fn);
  EXPECT_LT(f.tangential_force.y(), 0.0);  // opposes the sliding direction
  // Spring and dashpot together, -sqrt(delta/d)(k_t s + m_eff gamma_t v_t), give the capped force.
  const Vec3 law = -std::sqrt(1e-3) * (1e5 * f.shear + 0.5 * 50 * c.relative_velocity);
  EXPECT_NEAR((law - f.tangential_force).norm(), 0.0, 1e-12 * fn);
}

TEST(ContactLaw, BelowTheCapTheContactSticks) {
  const ContactParameters p{2e5, 1e5, 0, 0, 0.5};
  ContactState c = head_on(1e-3, 0.0);
  // Spring force is 0.4 of mu F_n: no sliding, the history is kept as it is.
  const double fn = std::sqrt(1e-3) * 2e5 * 1e-3;
  const double s = 0.4 * 0.5 * fn / (std::sqrt(1e-3) * 1e5);
  const ContactForce f = hertz_history_force(p, c, Vec3(s, 0, 0), 1e-4);
  EXPECT_FALSE(f.sliding);
  EXPECT_NEAR(f.tangential_force.norm(), 0.4 * 0.5 * fn, 1e-12);
  EXPECT_NEAR(f.shear.x(), s, 1e-18);
}

TEST(ContactLaw, SlidingWithoutDashpotLeavesTheSpringAtTheCap) {
  const ContactParameters p{2e5, 1e5, 0, 0, 0.3};
  ContactState c = head_on(1e-3, 0.0);
  c.relative_velocity = Vec3(0.5, 0, 0);
  const ContactForce f = hertz_history_force(p, c, Vec3(1e-2, 0, 0), 1e-4);
  ASSERT_TRUE(f.sliding);
  EXPECT_NEAR(std::sqrt(1e-3) * 1e5 * f.shear.norm(), 0.3 * f.normal_force.norm(), 1e-9);
}

TEST(ContactLaw, HistoryIsRotatedIntoTheTangentPlaneKeepingItsLength) {
  const Vec3 shear(1.0, 0.0, 0.5);
  const Vec3 n = Vec3(0.2, 0.1, 1.0).normalized();
  const Vec3 r = rotate_into_tangent_plane(shear, n);
  EXPECT_NEAR(r.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(r.norm(), shear.norm(), 1e-15);
}

TEST(ContactLaw, LinearContactTimeMatchesPhysicsMdScale) {
  // docs/physics.md: the linear spring-dashpot version of `landry` lasts about 5.0e-3 tau.
  const ContactParameters landry{2e5, 2e5 * 2 / 7, 50, 0, 0.5};
  EXPECT_NEAR(linear_contact_time(landry, 0.5), 5.0e-3, 0.05e-3);
  const double e = std::exp(-0.5 * 50 * linear_contact_time(landry, 0.5));
  EXPECT_NEAR(e, 0.88, 0.005);
}

// Closed-form and independently integrated checks of single contacts in the full engine:
// free fall, restitution, energy and momentum conservation, slide-to-roll, incline, oblique impact.
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gtest/gtest.h>

#include <cmath>

#include "siloscope/dem/simulation.hpp"

using namespace siloscope::dem;

namespace {

SimulationSettings no_walls(const ContactParameters& law, double g = 0.0) {
  SimulationSettings s;
  s.contact = law;
  s.gravity = Vec3(0, 0, -g);
  for (Wall& w : s.walls) w.enabled = false;
  s.sort_every = 0;
  return s;
}

SimulationSettings floor_only(const ContactParameters& law, double mu_floor, double g) {
  SimulationSettings s = no_walls(law, g);
  s.walls[0].enabled = true;
  s.walls[0].mu = mu_floor;
  return s;
}

// Independent reference: the head-on contact ODE m_eff x'' = -sqrt(x/d)(k_n x + m_eff gamma_n x')
// for the overlap x, integrated by GSL's rk8pd at 1e-13 until the overlap closes.
struct ContactOde {
  double k_n, gamma_n, m_eff, d;
};
int contact_rhs(double, const double y[], double dydt[], void* params) {
  const auto* p = static_cast<ContactOde*>(params);
  const double x = std::max(y[0], 0.0);
  dydt[0] = y[1];
  dydt[1] = -std::sqrt(x / p->d) * (p->k_n * x + p->m_eff * p->gamma_n * y[1]) / p->m_eff;
  return GSL_SUCCESS;
}
double reference_restitution(double k_n, double gamma_n, double m_eff, double speed) {
  ContactOde p{k_n, gamma_n, m_eff, 1.0};
  gsl_odeiv2_system sys{contact_rhs, nullptr, 2, &p};
  gsl_odeiv2_driver* drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-9, 1e-13, 0.0);
  double y[2] = {0.0, speed}, t = 0.0;
  const double h = 1e-7;
  double prev[2] = {y[0], y[1]};
  while (true) {
    prev[0] = y[0];
    prev[1] = y[1];
    const double target = t + h;
    if (gsl_odeiv2_driver_apply(drv, &t, target, y) != GSL_SUCCESS) break;
    if (y[0] < 0.0 && t > h) break;
  }
  gsl_odeiv2_driver_free(drv);
  const double w = prev[0] / (prev[0] - y[0]);  // linear interpolation to the zero of the overlap
  return -(prev[1] + w * (y[1] - prev[1])) / speed;
}

double pair_restitution(const ContactParameters& law, double speed, double dt) {
  SimulationSettings s = no_walls(law);
  s.dt = dt;
  Simulation sim(s);
  sim.add_particle(Vec3(0, 0, 0), Vec3(0, 0, 0.5 * speed), 0.5, 1.0);
  sim.add_particle(Vec3(0, 0, 1.0 + 1e-3), Vec3(0, 0, -0.5 * speed), 0.5, 1.0);
  const auto steps = static_cast<std::int64_t>(20.0 * linear_contact_time(law, 0.5) / dt + 2e-3 / speed / dt);
  sim.run(steps);
  const auto& v = sim.particles().velocity;
  return (v[1].z() - v[0].z()) / speed;
}

double floor_restitution(const ContactParameters& law, double speed, double dt) {
  SimulationSettings s = floor_only(law, 0.5, 0.0);
  s.dt = dt;
  Simulation sim(s);
  sim.add_particle(Vec3(0, 0, 0.5 + 1e-3), Vec3(0, 0, -speed), 0.5, 1.0);
  sim.run(static_cast<std::int64_t>(20.0 * linear_contact_time(law, 1.0) / dt + 2e-3 / speed / dt));
  return sim.particles().velocity[0].z() / speed;
}

}  // namespace

TEST(Collision, FreeFallIsExactForConstantGravity) {
  Simulation sim(no_walls({}, 1.0));
  sim.add_particle(Vec3(0, 0, 10), Vec3(0.3, 0, 0), 0.5, 1.0);
  sim.run(20000);
  const double t = sim.time();
  // Velocity Verlet is exact for a constant force; what is left is round-off of 2e4 steps.
  EXPECT_NEAR(sim.particles().position[0].z(), 10.0 - 0.5 * t * t, 1e-10);
  EXPECT_NEAR(sim.particles().position[0].x(), 0.3 * t, 1e-10);
  EXPECT_NEAR(sim.particles().velocity[0].z(), -t, 1e-10);
}

class RestitutionTest : public ::testing::TestWithParam<double> {};

TEST_P(RestitutionTest, PairAndFloorMatchTheContactOde) {
  const double gamma_n = GetParam();
  const ContactParameters law{2e5, 2e5 * 2 / 7, gamma_n, 0.0, 0.5};
  for (double speed : {0.1, 1.0, 5.0}) {
    const double pair_ref = reference_restitution(law.k_n, gamma_n, 0.5, speed);
    const double floor_ref = reference_restitution(law.k_n, gamma_n, 1.0, speed);
    EXPECT_NEAR(pair_restitution(law, speed, 1e-4), pair_ref, 2e-3) << "speed " << speed;
    EXPECT_NEAR(floor_restitution(law, speed, 1e-4), floor_ref, 2e-3) << "speed " << speed;
    if (gamma_n == 0.0) {
      EXPECT_NEAR(pair_ref, 1.0, 1e-6);
    } else {
      EXPECT_LT(pair_ref, 1.0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DampingSweep, RestitutionTest, ::testing::Values(0.0, 20.0, 50.0, 100.0, 200.0));

TEST(Collision, RestitutionFallsWithImpactSpeedAsPhysicsMdSays) {
  // sqrt(delta/d) multiplies the dashpot too, so slow impacts are nearly elastic (landry preset).
  const double slow = reference_restitution(2e5, 50, 0.5, 0.01);
  const double mid = reference_restitution(2e5, 50, 0.5, 1.0);
  const double fast = reference_restitution(2e5, 50, 0.5, 10.0);
  EXPECT_GT(slow, mid);
  EXPECT_GT(mid, fast);
  EXPECT_NEAR(pair_restitution({2e5, 2e5 * 2 / 7, 50, 50, 0.5}, 1.0, 1e-4), mid, 2e-3);
}

TEST(Collision, ElasticObliqueCollisionConservesEnergy) {
  const ContactParameters law{2e5, 2e5 * 2 / 7, 0.0, 0.0, 0.0};
  SimulationSettings s = no_walls(law);
  s.dt = 1e-5;
  Simulation sim(s);
  sim.add_particle(Vec3(0, 0, 0), Vec3(0.2, 0, 0.5), 0.5, 1.0);
  sim.add_particle(Vec3(0.3, 0, 1.0), Vec3(-0.2, 0, -0.5), 0.5, 1.0);
  const double before = sim.kinetic_energy();
  sim.run(40000);
  EXPECT_NEAR(sim.kinetic_energy(), before, 1e-6 * before);
  EXPECT_GT(sim.particles().velocity[1].z(), 0.0);  // they did collide and separate
}

TEST(Collision, FrictionalCollisionConservesMomentumAndAngularMomentum) {
  const ContactParameters law{2e5, 2e5 * 2 / 7, 50.0, 50.0, 0.5};
  Simulation sim(no_walls(law));
  sim.add_particle(Vec3(0, 0, 0), Vec3(0.5, 0.1, 1.0), 0.5, 1.0, Vec3(3, -1, 2));
  sim.add_particle(Vec3(0.4, 0.1, 1.0), Vec3(-0.5, 0, -1.0), 0.5, 1.0, Vec3(0, 4, 0));
  auto momenta = [&](Vec3& p, Vec3& l) {
    p.setZero();
    l.setZero();
    const Particles& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
      p += q.mass[i] * q.velocity[i];
      l += q.position[i].cross(q.mass[i] * q.velocity[i]) + q.inertia(i) * q.angular_velocity[i];
    }
  };
  Vec3 p0, l0, p1, l1;
  momenta(p0, l0);
  const double e0 = sim.kinetic_energy();
  sim.run(3000);
  momenta(p1, l1);
  EXPECT_LT((p1 - p0).norm(), 1e-12);
  // Velocity Verlet conserves L up to O(dt^2) per contact; the torques balance exactly.
  EXPECT_LT((l1 - l0).norm(), 1e-9);
  EXPECT_LT(sim.kinetic_energy(), 0.99 * e0);  // the contact did dissipate
}

// The force loop does not test the pairs of its contact list: the kernel must give a contact that
// opens no history, force or torque at once, so that it plays no part in the gather.
TEST(Collision, OpeningContactsDeleteTheirHistory) {
  const ContactParameters law{2e5, 2e5 * 2 / 7, 50.0, 0.0, 0.5};
  SimulationSettings s = floor_only(law, 0.5, 0.0);
  s.skin = 2.0;  // the pair stays in the list after it separates
  Simulation sim(s);
  sim.add_particle(Vec3(0, 0, 2.0), Vec3(0.3, 0.1, 0.5), 0.5, 1.0, Vec3(0, 2, 0));
  sim.add_particle(Vec3(0.3, 0, 3.0), Vec3(-0.3, 0, -0.5), 0.5, 1.0);
  // A third bead that hits the floor obliquely and leaves it.
  sim.add_particle(Vec3(3, 0, 0.52), Vec3(0.4, 0, -0.5), 0.5, 1.0);
  bool pair_touched = false, floor_touched = false;
  int open_in_list = 0;  // steps at which the pair was open but still in the contact list
  for (int step = 0; step < 20000; ++step) {
    sim.step();
    const PairList& pl = sim.neighbors().pairs();
    const Particles& p = sim.particles();
    // The step's evaluation saw these positions: an open pair of the contact list holds nothing.
    for (std::size_t i = 0; i < pl.row_count(); ++i) {
      for (std::uint32_t k = pl.contact_start[i]; k < pl.contact_end[i]; ++k) {
        pair_touched = pair_touched || pl.shear.get(k).squaredNorm() > 0.0;
        const std::uint32_t j = pl.partner[k];
        if ((p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j]) continue;
        ++open_in_list;
        EXPECT_EQ(pl.shear.get(k), Vec3::Zero()) << "step " << step;
        EXPECT_EQ(pl.output[k].force, Vec3::Zero()) << "step " << step;
        EXPECT_EQ(pl.output[k].partner_torque, Vec3::Zero()) << "step " << step;
      }
    }
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
      floor_touched = floor_touched || sim.wall_shear_on(WallKind::kFloor, i).squaredNorm() > 0.0;
  }
  ASSERT_TRUE(pair_touched);
  ASSERT_TRUE(floor_touched);
  ASSERT_GT(open_in_list, 0);
  // All three are apart now (no gravity): nothing may remain of either contact.
  const Particles& p = sim.particles();
  ASSERT_GT((p.position[0] - p.position[1]).norm(), 1.0);
  ASSERT_GT(sim.neighbors().pairs().pair_count(), 0u);  // still a Verlet pair
  EXPECT_TRUE(sim.pair_history().empty());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GT(p.position[i].z(), 0.5);
    EXPECT_EQ(sim.wall_shear_on(WallKind::kFloor, i), Vec3::Zero());
    EXPECT_EQ(sim.wall_force_on(WallKind::kFloor, i), Vec3::Zero());
    // Free flight: the forces the integrator uses are zero, so no stale contact acts.
    EXPECT_EQ(p.force[i], Vec3::Zero());
    EXPECT_EQ(p.torque[i], Vec3::Zero());
  }
}

TEST(Collision, SlidingSphereRollsAfterTwoSeventhsAtFiveSevenths) {
  // A sphere launched sliding without spin: friction mu g decelerates it and spins it up until
  // v = omega a at t = 2 v0 / (7 mu g); it then rolls at 5/7 v0.
  const ContactParameters law{2e5, 2e5 * 2 / 7, 50, 0, 0.5};
  const double mu = 0.3, g = 1.0, v0 = 1.0, a = 0.5;
  Simulation sim(floor_only(law, mu, g));
  const double rest = std::pow(1.0 / 2e5, 2.0 / 3.0);  // sqrt(delta) k delta = m g
  sim.add_particle(Vec3(0, 0, a - rest), Vec3(v0, 0, 0), a, 1.0);
  const double t_slip = 2.0 * v0 / (7.0 * mu * g);
  double t_rolling = -1.0;
  while (sim.time() < 3.0 * t_slip) {
    sim.step();
    const Particles& p = sim.particles();
    const double slip = p.velocity[0].x() - p.angular_velocity[0].y() * a;
    if (t_rolling < 0 && slip < 1e-3 * v0) t_rolling = sim.time();
  }
  EXPECT_NEAR(t_rolling, t_slip, 0.01 * t_slip);
  // With gamma_t = 0 the tangential spring rings after the transition; average over it.
  double mean = 0;
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    sim.step();
    mean += sim.particles().velocity[0].x() / n;
  }
  EXPECT_NEAR(mean, 5.0 / 7.0 * v0, 2e-3 * v0);
}

TEST(Collision, InclineRollsBelowAndSlidesAboveTheThreshold) {
  // On an incline a sphere rolls without slip (a = 5/7 g sin) while tan(theta) < 7 mu / 2 and
  // slides (a = g (sin - mu cos)) above it. The incline is gravity tilted over a flat floor.
  const ContactParameters law{2e5, 2e5 * 2 / 7, 50, 0, 0.5};
  const double mu = 0.2;
  for (double tan_theta : {0.5, 1.0}) {
    const double theta = std::atan(tan_theta);
    SimulationSettings s = floor_only(law, mu, 0.0);
    s.gravity = Vec3(std::sin(theta), 0, -std::cos(theta));
    Simulation sim(s);
    const double rest = std::pow(std::cos(theta) / 2e5, 2.0 / 3.0);
    sim.add_particle(Vec3(0, 0, 0.5 - rest), Vec3::Zero(), 0.5, 1.0);
    sim.run(5000);  // let the tangential spring load
    const double v1 = sim.particles().velocity[0].x(), t1 = sim.time();
    sim.run(10000);
    const double accel = (sim.particles().velocity[0].x() - v1) / (sim.time() - t1);
    const double expected = tan_theta < 3.5 * mu ? 5.0 / 7.0 * std::sin(theta)
                                                 : std::sin(theta) - mu * std::cos(theta);
    EXPECT_NEAR(accel, expected, 0.01 * expected) << "tan(theta) = " << tan_theta;
  }
}

TEST(Collision, ObliqueImpactInTheSlidingRegime) {
  // A bead hits the floor with normal speed v and a large tangential speed u: it slides through
  // the whole contact, so the tangential velocity drops by mu (1 + e) v and the spin grows by
  // 5/2 mu (1 + e) v / a (friction impulse mu times the normal impulse).
  const ContactParameters law{2e5, 2e5 * 2 / 7, 20, 0, 0.5};
  const double mu = 0.4, v = 1.0, u = 3.0, a = 0.5;
  Simulation sim(floor_only(law, mu, 0.0));
  sim.add_particle(Vec3(0, 0, a + 1e-3), Vec3(u, 0, -v), a, 1.0);
  sim.run(2000);
  const Particles& p = sim.particles();
  const double e = p.velocity[0].z() / v;
  EXPECT_NEAR(e, reference_restitution(2e5, 20, 1.0, v), 2e-3);
  EXPECT_NEAR(p.velocity[0].x(), u - mu * (1 + e) * v, 5e-3 * u);
  EXPECT_NEAR(p.angular_velocity[0].y(), 2.5 * mu * (1 + e) * v / a, 1e-2 * 2.5 * mu * (1 + e) * v / a);
}

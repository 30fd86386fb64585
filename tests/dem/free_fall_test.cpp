// The closed-form free fall of a poured batch (Simulation::fall_freely, pour.skip_free_fall):
// against velocity Verlet stepping through the same fall, the others stepping as without the
// batch, and where the protocol stops the batch above the column.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "siloscope/dem/protocol.hpp"
#include "siloscope/dem/simulation.hpp"

using namespace siloscope::dem;

namespace {

// Beads side by side in the air above the floor of a cylinder of radius 4, each with its own
// downward speed (d = 1, m = 1), none touching anything.
Simulation airborne(double z, const std::vector<double>& speeds) {
  SimulationSettings s;
  s.walls[1].position = 4.0;
  Simulation sim(s);
  for (std::size_t k = 0; k < speeds.size(); ++k)
    sim.add_particle(Vec3(-3.0 + 1.5 * double(k), 0.2 * double(k), z), Vec3(0, 0, -speeds[k]), 0.5,
                     1.0);
  return sim;
}

std::map<std::int64_t, std::size_t> rows_by_id(const Particles& p) {
  std::map<std::int64_t, std::size_t> rows;
  for (std::size_t i = 0; i < p.size(); ++i) rows[p.id[i]] = i;
  return rows;
}

// Bead i of a and bead j of b in the same place, with the same velocity, to the tolerances.
void expect_same_motion(const Particles& a, std::size_t i, const Particles& b, std::size_t j,
                        double position_tolerance, double velocity_tolerance) {
  EXPECT_NEAR((a.position[i] - b.position[j]).norm(), 0.0, position_tolerance) << a.id[i];
  EXPECT_NEAR((a.velocity[i] - b.velocity[j]).norm(), 0.0, velocity_tolerance) << a.id[i];
}

Scenario one_batch(bool skip) {
  return Scenario::resolve("", "free fall test",
                           {"particles.count=40", "silo.radius=3", "pour.settle_batches=true",
                            "pour.batch_size=40", "pour.z_top=30", "settle.check_interval=0.05",
                            "settle.max_time=3", "motion.wall=none",
                            std::string("pour.skip_free_fall=") + (skip ? "true" : "false")});
}

}  // namespace

// Under gravity alone velocity Verlet is exact, x(T) = x + v T + g T^2 / 2: the closed form and
// 5000 steps agree to round-off, and so do the 2000 steps after it, in which the two fastest beads
// land on the floor (which their wall list, built again after the fall, must see).
TEST(FreeFall, ClosedFormIsVelocityVerletThroughTheSameFall) {
  const std::vector<double> speeds = {0.0, 0.5, 1.0, 1.5, 2.0};
  // From z0 each bead is 0.05 above the floor after 0.5 tau at speed 2 (v T + g T^2/2 = 1.125).
  const double z0 = 0.55 + 1.125;
  Simulation stepped = airborne(z0, speeds), jumped = airborne(z0, speeds);
  stepped.run(5000);
  jumped.fall_freely(0, 5000);
  EXPECT_EQ(jumped.step_index(), 5000);
  EXPECT_EQ(jumped.time(), stepped.time());  // the clock summed as the steps sum it
  EXPECT_EQ(jumped.free_fall_steps(), 5000);
  EXPECT_EQ(stepped.free_fall_steps(), 0);
  for (std::size_t i = 0; i < speeds.size(); ++i)
    expect_same_motion(jumped.particles(), i, stepped.particles(), i, 1e-10, 1e-11);
  stepped.run(2000);
  jumped.run(2000);
  const auto stepped_rows = rows_by_id(stepped.particles()), jumped_rows = rows_by_id(jumped.particles());
  for (const auto& [id, i] : stepped_rows) {
    const std::size_t j = jumped_rows.at(id);
    // Not through the floor: in free fall the beads at speeds 1.5 and 2 would be below z = 0.4.
    EXPECT_GT(stepped.particles().position[i].z(), 0.45) << id;
    expect_same_motion(stepped.particles(), i, jumped.particles(), j, 1e-8, 1e-6);
  }
}

// The falling beads are out of the others' steps: those step bit for bit as a simulation that
// never had them (here beads landing on the floor and on each other), while the falling ones
// follow the closed form.
TEST(FreeFall, StepsTheOthersAsIfTheFallingBeadsWereNotThere) {
  const std::vector<double> speeds = {3.0, 2.0, 4.0, 1.0, 2.5};
  Simulation alone = airborne(1.2, speeds), with_batch = airborne(1.2, speeds);
  for (Simulation* sim : {&alone, &with_batch})
    sim->add_particle(Vec3(-1.5, 0.1, 2.3), Vec3(0, 0, -3.5), 0.5, 1.0);
  const std::size_t first = with_batch.particles().size();
  const Vec3 x0(0.5, -0.5, 40.0), v0(0, 0, -1.0), offset(1.2, 0, 0.3);
  with_batch.add_particle(x0, v0, 0.5, 1.0);
  with_batch.add_particle(x0 + offset, v0, 0.5, 1.0);
  const std::int64_t m = 8000;  // 0.8 tau: the others land and bounce
  alone.run(m);
  with_batch.fall_freely(first, m);
  EXPECT_EQ(with_batch.step_index(), alone.step_index());
  EXPECT_EQ(with_batch.time(), alone.time());
  EXPECT_EQ(with_batch.free_fall_steps(), 0);  // the others were stepped
  ASSERT_EQ(with_batch.particles().size(), first + 2);
  for (std::size_t i = 0; i < first; ++i) {
    EXPECT_EQ(with_batch.particles().id[i], alone.particles().id[i]);
    EXPECT_EQ(with_batch.particles().position[i], alone.particles().position[i]) << i;
    EXPECT_EQ(with_batch.particles().velocity[i], alone.particles().velocity[i]) << i;
    EXPECT_EQ(with_batch.particles().angular_velocity[i], alone.particles().angular_velocity[i]) << i;
  }
  const double T = static_cast<double>(m) * alone.settings().dt;
  // They did land: the first bead is not where a free fall would have taken it.
  EXPECT_GT(alone.particles().position[0].z(), 1.2 - speeds[0] * T - 0.5 * T * T + 1.0);
  for (std::size_t k = 0; k < 2; ++k) {
    const std::size_t i = first + k;
    EXPECT_EQ(with_batch.particles().id[i], static_cast<std::int64_t>(i));
    const Vec3 start = k == 0 ? x0 : Vec3(x0 + offset);
    const Vec3 expected = start + T * v0 + Vec3(0, 0, -0.5 * T * T);
    EXPECT_NEAR((with_batch.particles().position[i] - expected).norm(), 0.0, 1e-12) << i;
    EXPECT_NEAR((with_batch.particles().velocity[i] - (v0 + Vec3(0, 0, -T))).norm(), 0.0, 1e-12) << i;
  }
  with_batch.run(10);  // and it steps on with them
  EXPECT_EQ(with_batch.particles().size(), first + 2);
}

// A fall shorter than half the skin moves no bead far enough for step() to rebuild the lists on
// its own, but far enough to close a gap the contact list left out: fall_freely must have them
// built again, or the pair's contact goes unfelt until the contact list is next selected (some
// 40 steps here).
TEST(FreeFall, ListsAreBuiltAgainAfterAShortFall) {
  SimulationSettings s;
  s.walls[1].position = 4.0;
  s.skin = 2.0;  // a fall of 0.5 is then short (a rebuild at 1.0)
  Simulation sim(s);
  sim.add_particle(Vec3(0, 0, 10.0), Vec3::Zero(), 0.5, 1.0);
  sim.run(1);
  // A gap of 0.5 above the first, closing at 1 d/tau (both fall alike otherwise).
  sim.add_particle(Vec3(0, 0, 11.5), sim.particles().velocity[0] + Vec3(0, 0, -1.0), 0.5, 1.0);
  sim.fall_freely(1, 4995);  // to a gap of 0.0005, closed in 5 steps
  const auto approach = [&] {
    const Particles& p = sim.particles();
    const std::size_t upper = p.position[0].z() > p.position[1].z() ? 0 : 1;
    return (p.velocity[upper] - p.velocity[1 - upper]).z();
  };
  const double before = approach();  // -1 d/tau
  ASSERT_LT(before, -0.99);
  // Step on until the overlap is 0.001 (some 10 steps of contact): by then the contact has slowed
  // the approach (both beads fall alike; only the contact changes how fast they meet).
  for (int k = 0; k < 400; ++k) {
    sim.step();
    if ((sim.particles().position[0] - sim.particles().position[1]).norm() < 0.999) break;
  }
  EXPECT_GT(approach(), before + 0.002);  // by 0.007 d/tau; unfelt, by nothing
}

TEST(FreeFall, RefusesBeadsAlreadyListedOrBeyondTheCount) {
  Simulation sim = airborne(10.0, {1.0});
  EXPECT_THROW(sim.fall_freely(2, 10), std::logic_error);
  sim.run(1);
  EXPECT_THROW(sim.fall_freely(0, 10), std::logic_error);  // in the list now
}

// The first batch has no column under it, so holding one still changes nothing: the batch that
// skipped its fall is, at the first settle check after it, where the stepped batch is at the same
// step, to round-off; and its lowest bead is then between the floor and a bead and the skin above
// it, not yet touching.
TEST(FreeFall, FirstBatchOntoTheFloorIsTheSteppedFallToRoundOff) {
  Protocol skipped(one_batch(true));
  skipped.set_stop_time(1e-9);  // at the first settle check
  EXPECT_THROW(skipped.run(), Interrupted);
  const Simulation& a = skipped.simulation();
  ASSERT_GT(a.free_fall_steps(), 0);
  EXPECT_EQ(a.free_fall_steps() % 500, 0);  // whole settle checks (0.05 tau)

  Protocol full(one_batch(false));
  full.set_stop_time(a.time());
  EXPECT_THROW(full.run(), Interrupted);
  const Simulation& b = full.simulation();
  ASSERT_EQ(b.step_index(), a.step_index());
  EXPECT_EQ(b.time(), a.time());
  ASSERT_EQ(a.particles().size(), 40u);
  ASSERT_EQ(b.particles().size(), 40u);
  const auto rows_b = rows_by_id(b.particles());
  double lowest = 1e300;
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    const std::size_t j = rows_b.at(a.particles().id[i]);
    expect_same_motion(a.particles(), i, b.particles(), j, 1e-9, 1e-9);
    lowest = std::min(lowest, a.particles().position[i].z() - a.particles().radius[i]);
  }
  const Scenario& sc = skipped.scenario();
  EXPECT_GT(lowest, 0.0);
  EXPECT_LT(lowest, sc.diameter + sc.skin);
}

TEST(FreeFall, IsForBatchFillingOnly) {
  try {
    Scenario::resolve("", "free fall test", {"pour.skip_free_fall=true"});
    FAIL() << "accepted pour.skip_free_fall without batch filling";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("pour.settle_batches"), std::string::npos) << e.what();
  }
}

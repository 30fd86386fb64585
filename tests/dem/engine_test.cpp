// Neighbour list, history across rebuilds and re-sorting, reproducibility, bad states.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <string>

#include "siloscope/dem/simulation.hpp"

using namespace siloscope::dem;

namespace {

// A loose random cloud of beads inside the silo, falling onto the floor.
Simulation cloud(int n, double skin, int sort_every, std::uint64_t seed = 3,
                 double contact_skin_fraction = 1.0 / 16.0, double radius = 0.5, double mass = 1.0) {
  SimulationSettings s;
  s.skin = skin;
  s.contact_skin_fraction = contact_skin_fraction;
  s.sort_every = sort_every;
  s.walls[1].position = 4.0;
  Simulation sim(s);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> placed;
  while (static_cast<int>(placed.size()) < n) {
    const Vec3 x(3.2 * u(rng), 3.2 * u(rng), 2.0 + 20.0 * (1 + u(rng)));
    if (std::hypot(x.x(), x.y()) > 3.4) continue;
    bool free = true;
    for (const Vec3& y : placed) free = free && (x - y).norm() > 1.0;
    if (!free) continue;
    placed.push_back(x);
    sim.add_particle(x, Vec3(0.1 * u(rng), 0.1 * u(rng), -1.0), radius, mass);
  }
  return sim;
}

// `count` beads at rest, uniformly at random in a cube of `side` (overlaps allowed), radii
// 0.4-0.6, indices in no spatial order.
Particles random_box(int count, double side, std::uint64_t seed) {
  Particles p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < count; ++k)
    p.add(Vec3(side * u(rng), side * u(rng), side * u(rng)), Vec3::Zero(), 0.4 + 0.2 * u(rng), 1.0,
          k);
  return p;
}

std::vector<Vec3> by_id(const Simulation& sim) {
  std::vector<Vec3> out(sim.particles().size());
  for (std::size_t i = 0; i < out.size(); ++i) out[sim.particles().id[i]] = sim.particles().position[i];
  return out;
}

}  // namespace

TEST(NeighborList, FindsExactlyThePairsWithinTheCutoff) {
  Simulation sim = cloud(300, 0.3, 0);
  sim.run(1);
  const Particles& p = sim.particles();
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  std::set<std::pair<std::uint32_t, std::uint32_t>> contacts;
  const PairList& pl = sim.neighbors().pairs();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k) listed.insert({i, pl.candidate[k]});
    for (std::uint32_t k = pl.contact_start[i]; k < pl.contact_end[i]; ++k) contacts.insert({i, pl.partner[k]});
  }
  // Every pair closer than a_i + a_j (touching) must be listed, in the Verlet list and in the
  // contact list; nothing beyond the cut-off.
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double r = (p.position[i] - p.position[j]).norm();
      if (r < 1.0) {
        EXPECT_TRUE(listed.count({i, j})) << i << " " << j;
        EXPECT_TRUE(contacts.count({i, j})) << i << " " << j;
      }
    }
  for (auto [i, j] : listed) EXPECT_LT((p.position[i] - p.position[j]).norm(), 1.0 + 0.3 + 0.15 + 1e-9);
  for (auto c : contacts) EXPECT_TRUE(listed.count(c));
  EXPECT_LT(contacts.size(), listed.size());
}

// The Verlet list of a dense random box of beads against all N^2/2 pairs: each row exactly the
// partners j > i closer than a_i + a_j + skin, ascending, and the same list on 1 and 2 threads.
// 3000 beads: the build works in chunks of rows, and this spans several.
TEST(NeighborList, RowsAreExactlyThePairsWithinTheSkinOnAnyTeam) {
  const Particles p = random_box(3000, 12.0, 11);
  const double skin = 0.3;
  std::vector<std::vector<std::uint32_t>> expected(p.size());
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j)
      if ((p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j] + skin) expected[i].push_back(j);
  std::vector<std::uint32_t> first_team;
  const int team = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    NeighborList list;
    list.rebuild(p, skin, nullptr);
    const PairList& pl = list.pairs();
    ASSERT_EQ(pl.row_start.size(), p.size() + 1);
    std::size_t rows_with_pairs = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::vector<std::uint32_t> row(pl.candidate.begin() + pl.row_start[i],
                                           pl.candidate.begin() + pl.row_start[i + 1]);
      ASSERT_EQ(row, expected[i]) << "row " << i << " on " << threads << " threads";
      rows_with_pairs += row.empty() ? 0 : 1;
    }
    EXPECT_GT(rows_with_pairs, p.size() / 2);
    if (threads == 1) first_team = pl.candidate;
    else EXPECT_EQ(pl.candidate, first_team);
  }
  omp_set_num_threads(team);
}

// The contact list selected from a Verlet list, with the histories carried into it, and its
// incoming view, against what a serial walk gives: in a random box whose indices are in no
// spatial order (each team member's partner range is then reached from rows far before it), and
// in the same box sorted by cell (the range is reached a few layers before), on teams of 1, 2
// and 3. Every selected pair keeps its seeded history; every partner's incoming entries are its
// contacts in pair order. (A lost ordering, a wrong range start or a missed pair fails it.)
TEST(ContactList, SelectionAndIncomingViewAreTheSerialOnesOnAnyTeam) {
  const Particles box = random_box(4000, 13.0, 5);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0, 1);
  const double skin = 0.3, contact_skin = 0.1;
  const int team = omp_get_max_threads();
  for (const bool sorted : {false, true}) {
    Particles p = box;
    if (sorted) {
      NeighborList grid;
      permute(p, grid.spatial_order(p, skin));
    }
    // Histories seeded on a third of the Verlet pairs (a restart's), by pair.
    std::vector<NeighborList::SeedContact> seeds;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t j = i + 1; j < p.size(); ++j)
        if ((p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j] + skin &&
            u(rng) < 1.0 / 3.0)
          seeds.push_back({i, j, Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5)});
    std::map<std::pair<std::uint32_t, std::uint32_t>, Vec3> seeded;
    for (const auto& c : seeds) seeded[{c.first, c.second}] = c.shear;
    std::vector<std::uint32_t> first_partners, first_incoming;
    for (int threads : {1, 2, 3}) {
      omp_set_num_threads(threads);
      NeighborList list;
      list.rebuild_with_history(p, skin, seeds);
      list.select_contacts(p, contact_skin);
      const PairList& pl = list.pairs();
      ASSERT_EQ(pl.row_count(), p.size());
      std::vector<std::vector<std::uint32_t>> incoming(p.size());
      std::vector<std::uint32_t> partners;
      std::size_t with_history = 0;
      for (std::uint32_t i = 0; i < p.size(); ++i) {
        std::vector<std::uint32_t> expected;
        for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k) {
          const std::uint32_t j = pl.candidate[k];
          if ((p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j] + contact_skin)
            expected.push_back(j);
        }
        const std::vector<std::uint32_t> row(pl.partner.begin() + pl.contact_start[i],
                                             pl.partner.begin() + pl.contact_end[i]);
        ASSERT_EQ(row, expected) << "row " << i << ", sorted " << sorted << ", " << threads
                                 << " threads";
        for (std::uint32_t k = pl.contact_start[i]; k < pl.contact_end[i]; ++k) {
          const auto it = seeded.find({i, pl.partner[k]});
          const Vec3 expected_shear = it == seeded.end() ? Vec3::Zero() : it->second;
          ASSERT_EQ(pl.shear.get(k), expected_shear)
              << "pair " << i << " " << pl.partner[k] << ", " << threads << " threads";
          with_history += it == seeded.end() ? 0 : 1;
          incoming[pl.partner[k]].push_back(k);
          partners.push_back(pl.partner[k]);
        }
      }
      EXPECT_GT(with_history, partners.size() / 5);
      ASSERT_EQ(pl.incoming_start.size(), p.size() + 1);
      ASSERT_EQ(pl.incoming_pair.size(), partners.size());
      for (std::uint32_t j = 0; j < p.size(); ++j) {
        const std::vector<std::uint32_t> view(pl.incoming_pair.begin() + pl.incoming_start[j],
                                              pl.incoming_pair.begin() + pl.incoming_start[j + 1]);
        ASSERT_EQ(view, incoming[j])
            << "partner " << j << ", sorted " << sorted << ", " << threads << " threads";
      }
      if (threads == 1) {
        first_partners = partners;
        first_incoming = pl.incoming_pair;
      } else {
        EXPECT_EQ(partners, first_partners);
        EXPECT_EQ(pl.incoming_pair, first_incoming);
      }
    }
  }
  omp_set_num_threads(team);
}

// The set-up a rate leaves out (the first list and forces) is timed by the first step only; a
// pour's later evaluations after an insertion are stepping.
TEST(Simulation, TimesItsSetUpOnceAtTheFirstStep) {
  Simulation sim = cloud(300, 0.3, 0);
  EXPECT_EQ(sim.setup_seconds(), 0.0);
  sim.run(1);
  const double setup = sim.setup_seconds();
  EXPECT_GT(setup, 0.0);
  sim.add_particle(Vec3(0, 0, 60), Vec3::Zero(), 0.5, 1.0);
  sim.run(5);
  EXPECT_EQ(sim.setup_seconds(), setup);
}

// The contact list only skips pairs that cannot touch before it is selected again, so how
// tight it is changes no bit: here beads fall ~9 d/tau onto the floor and each other, and the
// tight list (skin 0.3/64) is selected again every few steps, the loose one (the whole skin)
// almost never. A pair missed while it touches would lose its force and history at once.
TEST(ContactList, HowTightItIsChangesNoBit) {
  Simulation tight = cloud(300, 0.3, 10, 3, 1.0 / 64.0);
  Simulation loose = cloud(300, 0.3, 10, 3, 1.0);
  tight.run(20000);
  loose.run(20000);
  EXPECT_GT(tight.contact_selection_count(), 1000);
  EXPECT_LT(tight.neighbors().pairs().contact_list_size(), loose.neighbors().pairs().contact_list_size());
  EXPECT_EQ(by_id(tight), by_id(loose));
  // The list's layout after many selections: each block of rows from a whole block of lanes on,
  // its rows one after the other, each sorted and within the Verlet list; an open pair holds no
  // history (the last step's evaluation saw these positions), and some touching ones do.
  const PairList& pl = tight.neighbors().pairs();
  const Particles& p = tight.particles();
  std::size_t with_history = 0, open = 0;
  for (std::size_t i = 0; i < pl.row_count(); ++i) {
    if (i % PairList::kRowsPerBlock == 0) {
      EXPECT_EQ(pl.contact_start[i] % kContactBlock, 0u) << "row " << i;
      if (i > 0) {
        EXPECT_GE(pl.contact_start[i], pl.contact_end[i - 1]) << "row " << i;  // no overlap
      }
    } else {
      EXPECT_EQ(pl.contact_start[i], pl.contact_end[i - 1]) << "row " << i;
    }
    ASSERT_LE(pl.contact_start[i], pl.contact_end[i]);
    const auto verlet_begin = pl.candidate.begin() + pl.row_start[i];
    const auto verlet_end = pl.candidate.begin() + pl.row_start[i + 1];
    for (std::uint32_t k = pl.contact_start[i]; k < pl.contact_end[i]; ++k) {
      const std::uint32_t j = pl.partner[k];
      if (k > pl.contact_start[i]) {
        EXPECT_LT(pl.partner[k - 1], j) << "row " << i;
      }
      EXPECT_TRUE(std::binary_search(verlet_begin, verlet_end, j)) << "row " << i << " partner " << j;
      if ((p.position[i] - p.position[j]).norm() >= p.radius[i] + p.radius[j]) {
        EXPECT_EQ(pl.shear.get(k), Vec3::Zero()) << "contact " << k;
        ++open;
      } else {
        with_history += pl.shear.get(k) != Vec3::Zero();
      }
    }
  }
  EXPECT_GT(with_history, 0u);
  EXPECT_GT(open, 0u);
  EXPECT_EQ(pl.contact_start[pl.row_count()] % kContactBlock, 0u);
  EXPECT_LE(pl.contact_end[pl.row_count() - 1], pl.contact_start[pl.row_count()]);
}

TEST(Engine, ResultDoesNotDependOnTheSkinOrSortingBeyondRoundOff) {
  // b rebuilds and re-sorts far more often: if history were lost or mis-assigned on a rebuild,
  // the tangential forces would differ at once by their full size.
  Simulation a = cloud(400, 0.8, 0);
  Simulation b = cloud(400, 0.1, 1);
  a.run(30000);
  b.run(30000);
  ASSERT_GT(b.neighbors().rebuild_count(), 5 * a.neighbors().rebuild_count());
  const auto xa = by_id(a), xb = by_id(b);
  double worst = 0;
  for (std::size_t i = 0; i < xa.size(); ++i) worst = std::max(worst, (xa[i] - xb[i]).norm());
  // 3 tau of colliding beads: round-off may grow, but stays far below any contact scale.
  EXPECT_LT(worst, 1e-6);
}

// Equal beads take the force loop's and the kicks' shared-size path; one smaller bead far from
// the others (it never touches them) sends the same beads down the per-bead path. Both must give
// the same bits.
TEST(Engine, EqualBeadsPathGivesThePerBeadPathsBits) {
  // A radius and mass that round, even 0.4 m a a against 0.4 m (a a) (0.5 and 1 make all exact).
  Simulation equal = cloud(300, 0.3, 0, 3, 1.0 / 16.0, 0.47, 0.91);
  Simulation mixed = cloud(300, 0.3, 0, 3, 1.0 / 16.0, 0.47, 0.91);
  mixed.add_particle(Vec3(0, 0, 500), Vec3::Zero(), 0.25, 0.125);  // free fall, far above
  equal.run(20000);
  mixed.run(20000);
  std::vector<Vec3> common = by_id(mixed);
  ASSERT_LT(common.back().z(), 500.0);  // it did move (and so was integrated)
  common.pop_back();
  EXPECT_EQ(by_id(equal), common);
  double spin = 0.0;  // the rotational kick is exercised too
  for (const Vec3& w : equal.particles().angular_velocity) spin = std::max(spin, w.norm());
  EXPECT_GT(spin, 0.0);
}

TEST(Engine, SameSeedAndThreadsGiveBitIdenticalResults) {
  auto final_state = [](int threads) {
    omp_set_num_threads(threads);
    Simulation sim = cloud(300, 0.3, 10);
    sim.run(20000);
    return by_id(sim);
  };
  // Three threads as well: each team boundary has beads whose gather waits for the barrier.
  const auto first = final_state(2), second = final_state(2), single = final_state(1),
             three = final_state(3);
  // A team smaller than the thread count asked for: inside another parallel region the force
  // loop's region gets one thread, which must then take all three ranges of blocks in turn.
  std::vector<Vec3> nested;
  omp_set_num_threads(3);
#pragma omp parallel num_threads(2)
  {
#pragma omp master
    {
      Simulation sim = cloud(300, 0.3, 10);
      sim.run(20000);
      nested = by_id(sim);
    }
  }
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(nested.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    ASSERT_EQ(first[i], second[i]) << i;
    ASSERT_EQ(first[i], single[i]) << i;  // the gather makes even the team size irrelevant
    ASSERT_EQ(first[i], three[i]) << i;
    ASSERT_EQ(first[i], nested[i]) << i;
  }
}

// run() drifts the beads for the next step inside each force loop but the last; step() drifts
// them in a pass of its own. Both must give the same bits, for either bead-size path and for a
// team whose boundaries defer gathers to the barrier, through list rebuilds, re-sorts and a
// moving wall, and the state between runs must be whole (velocities at the step, forces of it).
TEST(Engine, RunGivesTheBitsOfSingleSteps) {
  // (Equal beads on a team of 3, beads of two sizes on 1 thread.)
  for (const auto& [radius, threads] : {std::pair{0.5, 3}, std::pair{0.47, 1}}) {
    {
      omp_set_num_threads(threads);
      Simulation stepped = cloud(300, 0.3, 2, 3, 1.0 / 16.0, radius, 0.91);
      Simulation chunked = cloud(300, 0.3, 2, 3, 1.0 / 16.0, radius, 0.91);
      if (radius != 0.5) {  // one smaller bead, far above: the per-bead path
        stepped.add_particle(Vec3(0, 0, 500), Vec3::Zero(), 0.25, 0.125);
        chunked.add_particle(Vec3(0, 0, 500), Vec3::Zero(), 0.25, 0.125);
      }
      for (Simulation* sim : {&stepped, &chunked}) sim->wall(WallKind::kFloor).velocity = Vec3(0, 0, 0.02);
      std::vector<std::int64_t> chunks = {1, 2, 7, 990, 4000, 15000};
      chunks.resize(chunks.size() + 20, 500);  // while beads land: some touch the floor at an end
      double floor_load = 0.0;
      for (const std::int64_t steps : chunks) {
        for (std::int64_t s = 0; s < steps; ++s) stepped.step();
        chunked.run(steps);
        const std::string where = "radius " + std::to_string(radius) + ", " +
                                  std::to_string(threads) + " threads, step " +
                                  std::to_string(chunked.step_index());
        ASSERT_EQ(stepped.step_index(), chunked.step_index());
        ASSERT_EQ(stepped.rebuild_count(), chunked.rebuild_count()) << where;
        ASSERT_EQ(stepped.contact_selection_count(), chunked.contact_selection_count()) << where;
        const Particles& a = stepped.particles();
        const Particles& b = chunked.particles();
        ASSERT_EQ(a.id, b.id) << where;
        ASSERT_EQ(a.position, b.position) << where;
        ASSERT_EQ(a.velocity, b.velocity) << where;
        ASSERT_EQ(a.angular_velocity, b.angular_velocity) << where;
        ASSERT_EQ(a.force, b.force) << where;
        ASSERT_EQ(a.torque, b.torque) << where;
        ASSERT_EQ(stepped.wall(WallKind::kFloor).position, chunked.wall(WallKind::kFloor).position);
        ASSERT_EQ(stepped.wall_load(WallKind::kFloor).force, chunked.wall_load(WallKind::kFloor).force)
            << where;
        floor_load = std::max(floor_load, chunked.wall_load(WallKind::kFloor).force.norm());
      }
      // The beads fell onto the floor and each other, the lists were built and the beads
      // re-sorted many times.
      EXPECT_GT(chunked.rebuild_count(), 20) << radius << " " << threads;
      std::size_t touching = 0;
      chunked.for_each_pair_contact([&](const PairContactView&) { ++touching; });
      EXPECT_GT(touching, 0u) << radius << " " << threads;
      EXPECT_GT(floor_load, 0.0) << radius << " " << threads;
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

// The list is rebuilt at exactly the steps after which some bead is more than skin/2 from its
// place at the last build, although the drift measures the displacements only once a bound on
// them (the sum of dt max|v|) has passed half that: a check after every step, by id.
TEST(NeighborList, RebuiltExactlyWhenABeadMovedHalfTheSkin) {
  for (const bool chunked : {false, true}) {
    Simulation sim = cloud(200, 0.3, 3);
    const double trigger = 0.5 * sim.settings().skin;
    int rebuilds = 0, checked_steps = 0;
    std::vector<Vec3> build_before, now;
    for (int s = 0; s < 12000; ++s) {
      build_before.assign(sim.particles().size(), Vec3::Zero());
      for (std::size_t i = 0; i < build_before.size(); ++i)
        build_before[sim.particles().id[i]] = sim.position_at_build()[i];
      const std::int64_t count = sim.rebuild_count();
      if (chunked) sim.run(1); else sim.step();
      if (s == 0) continue;  // the first step builds the list from scratch
      double moved = 0.0;
      now = by_id(sim);
      for (std::size_t i = 0; i < now.size(); ++i) moved = std::max(moved, (now[i] - build_before[i]).norm());
      const bool rebuilt = sim.rebuild_count() != count;
      ASSERT_EQ(rebuilt, moved > trigger) << "step " << s << ": moved " << moved;
      rebuilds += rebuilt;
      ++checked_steps;
    }
    EXPECT_GE(rebuilds, 10);
    EXPECT_EQ(checked_steps, 11999);
  }
}

TEST(Engine, NonFiniteStateIsAClearError) {
  SimulationSettings s;
  s.finite_check_every = 10;
  Simulation sim(s);
  sim.add_particle(Vec3(0, 0, 0.5), Vec3(NAN, 0, 0), 0.5, 1.0);
  try {
    sim.run(20);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("particle id 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("time.dt"), std::string::npos) << e.what();
  }
}

TEST(Engine, NegativeRadiusIsRejected) {
  Simulation sim(SimulationSettings{});
  EXPECT_THROW(sim.add_particle(Vec3::Zero(), Vec3::Zero(), -0.5, 1.0), std::invalid_argument);
}

TEST(WallContacts, AFloorRisingFromFarAwayStillMeetsTheBead) {
  // The bead rests, so the neighbour list is never rebuilt: only the floor's own motion can
  // bring the bead into the floor's contact list. Were it missed, the floor would pass through.
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.skin = 0.3;
  s.walls[1].position = 4.0;
  Simulation sim(s);
  sim.add_particle(Vec3(0, 0, 3.0), Vec3::Zero(), 0.5, 1.0);  // 2.5 d above the floor's reach
  sim.wall(WallKind::kFloor).velocity = Vec3(0, 0, 0.5);
  double largest_push = 0.0;
  for (int step = 0; step < 80000; ++step) {  // 8 tau: the floor travels 4 d
    if (step == 45000) {  // the floor at z = 2.25, still 0.25 d short of the bead
      ASSERT_EQ(sim.neighbors().rebuild_count(), 1u);
      ASSERT_EQ(sim.particles().position[0].z(), 3.0);
    }
    sim.step();
    largest_push = std::max(largest_push, sim.wall_force_on(WallKind::kFloor, 0).z());
  }
  EXPECT_GT(largest_push, 0.0);
  const double floor = sim.wall(WallKind::kFloor).position;
  EXPECT_GT(sim.particles().position[0].z() - floor, 0.49);  // riding on the floor, not below it
  EXPECT_GT(sim.particles().velocity[0].z(), 0.4);
}

TEST(Engine, ReleasedPairResultsComeBackWithTheSameBits) {
  // A pile: columns of beads just touching, on the floor, compressed by gravity.
  const auto pile = [] {
    SimulationSettings s;
    s.walls[1].position = 4.0;
    s.sort_every = 2;
    Simulation sim(s);
    for (int ix = 0; ix < 5; ++ix)
      for (int iy = 0; iy < 5; ++iy)
        for (int iz = 0; iz < 6; ++iz)
          sim.add_particle(Vec3(1.01 * (ix - 2) + 0.02 * iz, 1.01 * (iy - 2), 0.5 + iz), Vec3::Zero(), 0.5, 1.0);
    return sim;
  };
  Simulation kept = pile(), released = pile();
  kept.run(5000);
  released.run(5000);
  std::size_t contacts = 0;
  kept.for_each_pair_contact([&](const PairContactView&) { ++contacts; });
  ASSERT_GT(contacts, 50u);
  released.release_pair_results();
  EXPECT_THROW(released.for_each_pair_contact([](const PairContactView&) {}), std::logic_error);
  kept.run(2000);
  released.run(2000);
  const Particles &a = kept.particles(), &b = released.particles();  // the same order: same sorts
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.id[i], b.id[i]) << i;
    ASSERT_EQ(a.position[i], b.position[i]) << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << i;
  }
  std::size_t again = 0;
  released.for_each_pair_contact([&](const PairContactView&) { ++again; });
  EXPECT_EQ(again, [&] {
    std::size_t n = 0;
    kept.for_each_pair_contact([&](const PairContactView&) { ++n; });
    return n;
  }());
}

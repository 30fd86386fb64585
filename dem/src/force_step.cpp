// The force loop: forces and torques of the current positions over the half list, with a
// race-free gather, the wall contacts and velocity Verlet's closing half kick.
//
// A step of it, in order: select (the neighbour list rebuilt, or the contact list selected again,
// and the wall lists renewed when stale); then, per block of rows, fill and evaluate (the block's
// contacts gathered into lanes and evaluated by the contact law) and scatter (each pair's result
// stored at its place in the contact list, the row's own sums formed); then, per bead,
// gather with walls (its incoming pairs and its wall contacts) and kick.
#include <omp.h>

#include <algorithm>
#include <array>
#include <utility>

#include "siloscope/dem/bead_sizes.hpp"
#include "siloscope/dem/simulation.hpp"

namespace siloscope::dem {

void Simulation::select_contacts() {
  if (needs_rebuild_) {
    rebuild_neighbors();
  } else if (2.0 * contact_drift_ >= 0.999 * contact_skin_) {
    // A pair left out of the contact list may have closed its gap (0.999: a margin far above the
    // rounding of the positions): select it again for these positions.
    contact_skin_ = next_contact_skin();
    neighbors_.select_contacts(particles_, contact_skin_);
    contact_drift_ = 0.0;
    ++contact_selections_;
  }
}

Simulation::ActiveWalls Simulation::renew_wall_contacts() {
  const std::size_t n = particles_.size();
  ActiveWalls active;
  bool stale = false;
  for (std::size_t k = 0; k < kWallCount; ++k) {
    const Wall& wall = settings_.walls[k];
    const WallContactList& list = wall_contacts_[k];
    // Lists again when a wall was switched on or off, or has moved skin/2 since its list.
    stale = stale || (wall.enabled ? list.record_of.size() != n ||
                                         std::abs(wall.position - list.wall_position_at_build) >
                                             0.5 * settings_.skin
                                   : !list.record_of.empty());
    if (wall.enabled) active.index[active.count++] = k;
  }
  if (stale) rebuild_wall_contacts(nullptr);
  for (std::size_t e = 0; e < active.count; ++e) {
    const std::size_t k = active.index[e];
    active.law[e] = settings_.contact;
    active.law[e].mu = settings_.walls[k].mu;
    active.bead[e] = wall_contacts_[k].bead.data();
    active.records[e] = static_cast<std::uint32_t>(wall_contacts_[k].bead.size());
  }
  return active;
}

void Simulation::compute_forces(double closing_kick, bool drift_next) {
  select_contacts();
  const ActiveWalls walls = renew_wall_contacts();
  PairList& pl = neighbors_.pairs();
  // Sized for the list just selected, or after release_pair_results, but not cleared: every pair
  // of the list writes its result before any gather reads it.
  resize_to_overwrite(pl.output, pl.output_size());
  with_bead_sizes(equal_beads_, particles_,
                  [&](const auto& sizes) { evaluate_forces(sizes, walls, closing_kick, drift_next); });
  forces_valid_ = true;
  drifted_ = drift_next;
}

// The hot loops use raw pointers, taken once by each thread: a store through a double may alias
// the std::vectors' own pointers, and would make the compiler load each again after it (and the
// region's shared variables too, which it reaches by reference).
struct Simulation::ForceViews {
  Vec3* x;
  Vec3* v;
  Vec3* w;
  Vec3* force_on;
  Vec3* torque_on;
  const std::uint32_t* contact_start;
  const std::uint32_t* contact_end;
  const std::uint32_t* partner;
  const std::uint32_t* incoming_start;
  const std::uint32_t* incoming_pair;
  double* pair_shear;
  PairList::Output* pair_output;
  const std::uint8_t* wall_records;
  const Vec3* x_build;

  ForceViews(Particles& p, PairList& pl, const std::vector<std::uint8_t>& walls,
             const std::vector<Vec3>& position_at_build)
      : x(p.position.data()),
        v(p.velocity.data()),
        w(p.angular_velocity.data()),
        force_on(p.force.data()),
        torque_on(p.torque.data()),
        contact_start(pl.contact_start.data()),
        contact_end(pl.contact_end.data()),
        partner(pl.partner.data()),
        incoming_start(pl.incoming_start.data()),
        incoming_pair(pl.incoming_pair.data()),
        pair_shear(pl.shear.lanes()),
        pair_output(pl.output.data()),
        wall_records(walls.data()),
        x_build(position_at_build.data()) {}
};

// What a thread carries along one ascending sequence of gathered beads (those gathered at once,
// or those deferred to the barrier): the extent of the next step's drift so far, and per active
// wall the first record not yet passed. A wall's records are in bead order, so walking them
// with the beads finds each bead's record in a stream rather than by a look-up per bead (at
// 2e6 beads that look-up missed the cache for nearly every bead near a wall).
struct GatherSequence {
  detail::DriftExtent drift_extent;
  std::array<std::uint32_t, kWallCount> wall_cursor{};
};

// One thread's part of a force evaluation: the steps a block of rows and a bead go through.
template <class Sizes>
struct Simulation::ForceStep {
  Simulation& sim;
  const ForceViews view;
  const ActiveWalls walls;  // (a copy per thread, as the views)
  const Sizes sizes;
  const ContactParameters law;
  const Vec3 g;
  const double dt;
  const double closing_kick;
  const decltype(std::declval<const Sizes&>().per_mass(0.0)) kick_per_mass;
  const decltype(std::declval<const Sizes&>().per_inertia(0.0)) kick_per_inertia;
  // The next step's drift after each closing kick (Simulation::run), as Simulation::step forms it.
  const bool drift_next;
  const bool drift_measures_displacement;
  const decltype(std::declval<const Sizes&>().per_mass(0.0)) inverse_mass;
  const decltype(std::declval<const Sizes&>().per_inertia(0.0)) inverse_inertia;

  ForceStep(Simulation& s, const ActiveWalls& active, const Sizes& bead_sizes, double kick,
            bool drift, bool measure_displacement)
      : sim(s),
        view(s.particles_, s.neighbors_.pairs(), s.wall_records_, s.position_at_build_),
        walls(active),
        sizes(bead_sizes),
        law(s.settings_.contact),
        g(s.settings_.gravity),
        dt(s.settings_.dt),
        closing_kick(kick),
        kick_per_mass(bead_sizes.per_mass(kick)),
        kick_per_inertia(bead_sizes.per_inertia(kick)),
        drift_next(drift && kick != 0.0),
        drift_measures_displacement(measure_displacement),
        inverse_mass(bead_sizes.per_mass(1.0)),
        inverse_inertia(bead_sizes.per_inertia(1.0)) {}

  // The contacts of rows [first, last) into the batch's lanes (contact block_first + q in lane q,
  // PairList), evaluated with their history in place (the open pairs get zeros there).
  SILOSCOPE_HOT_INLINE void fill_and_evaluate(ContactBatch& batch, std::size_t first,
                                              std::size_t last, std::uint32_t block_first) const {
    batch.reset(view.contact_end[last - 1] - block_first, sizes.equal());
    for (std::size_t i = first; i < last; ++i) {
      // (Row values go into locals: the batch's stores could otherwise alias them.)
      const Vec3 x_i = view.x[i], v_i = view.v[i], w_i = view.w[i];
      const auto row = sizes.row(i);
      for (std::uint32_t k = view.contact_start[i]; k < view.contact_end[i]; ++k) {
        const std::uint32_t j = view.partner[k];
        row.add(batch, x_i - view.x[j], v_i - view.v[j], w_i, view.w[j], j);
      }
    }
    batch.evaluate(law, dt, view.pair_shear + shear_offset(block_first));
  }

  // Pass 1's results of rows [first, last): each pair's stored at its place in the contact list
  // (PairList::output; no two threads write one place), the row's own side summed (gravity, then the
  // forces on i in row order). A bead whose incoming pairs are all done (rows of this thread's
  // range, from own_first_contact on, which precede it) is gathered now, while its pairs are in
  // cache; the others wait in `deferred` for the barrier.
  SILOSCOPE_HOT_INLINE void scatter(const ContactBatch& batch, std::size_t first, std::size_t last,
                                    std::uint32_t block_first, std::uint32_t own_first_contact,
                                    std::vector<std::uint32_t>& deferred,
                                    GatherSequence& gathered) const {
    // (A local copy stays in registers: the state's stores could alias the caller's.)
    GatherSequence sequence = gathered;
    const ContactBatch::Columns out = batch.columns();
    for (std::size_t i = first; i < last; ++i) {
      Vec3 f = sizes.mass(i) * g;
      Vec3 t = Vec3::Zero();
      for (std::uint32_t k = view.contact_start[i]; k < view.contact_end[i]; ++k) {
        const double* const c = out.contact(k - block_first);
        const Vec3 force = ContactBatch::Columns::get(c, kForce);
        view.pair_output[k] = {force, ContactBatch::Columns::get(c, kTorquePartner)};
        f += force;
        t -= ContactBatch::Columns::get(c, kTorqueArmRow);
      }
      // Incoming pairs are listed in pair order, so the first is the earliest row's.
      const std::uint32_t q0 = view.incoming_start[i];
      if (q0 == view.incoming_start[i + 1] || view.incoming_pair[q0] >= own_first_contact) {
        gather_with_walls_and_kick(i, f, t, sequence);
      } else {
        view.force_on[i] = f;
        view.torque_on[i] = t;
        deferred.push_back(static_cast<std::uint32_t>(i));
      }
    }
    gathered = sequence;
  }

  // A sequence starting at bead `first`: each wall's cursor at its first record from there.
  GatherSequence start_sequence(std::size_t first) const {
    GatherSequence sequence;
    sequence.drift_extent.measured = drift_measures_displacement;
    for (std::size_t e = 0; e < walls.count; ++e)
      sequence.wall_cursor[e] = static_cast<std::uint32_t>(
          std::lower_bound(walls.bead[e], walls.bead[e] + walls.records[e], first) - walls.bead[e]);
    return sequence;
  }

  // Pass 2 for bead i, given the sums of its own row: the results of its pairs as partner j (its
  // incoming entries, in pair order) and its wall contacts; then the kick, while the bead is in
  // cache. No pair reads the bead's position or velocity after this: its own row is done, and its
  // incoming pairs, the only other rows that have it as partner, are done before pass 2.
  SILOSCOPE_HOT_INLINE void gather_with_walls_and_kick(std::size_t i, Vec3 f, Vec3 t,
                                                       GatherSequence& sequence) const {
    for (std::uint32_t q = view.incoming_start[i]; q < view.incoming_start[i + 1]; ++q) {
      const PairList::Output& result = view.pair_output[view.incoming_pair[q]];
      f -= result.force;
      t -= result.partner_torque;
    }
    // (Most beads are far from every wall: one byte tells.)
    const std::uint8_t near = view.wall_records[i];
    if (near != 0) {
      for (std::size_t e = 0; e < walls.count; ++e) {
        if (!(near & (1u << walls.index[e]))) continue;  // too far from it to touch before the next list
        std::uint32_t& record = sequence.wall_cursor[e];
        while (walls.bead[e][record] < i) ++record;  // records of the other sequence's beads
        add_wall_contact(e, i, record, f, t);
      }
    }
    // Only the next step's opening half kick reads the stored forces; when it comes right here
    // (drift_next), they need no store.
    if (!drift_next) {
      view.force_on[i] = f;
      view.torque_on[i] = t;
    }
    kick(i, f, t, sequence.drift_extent);
  }

  // Bead i against active wall e: the wall is the contact partner j with infinite mass
  // (docs/physics.md, Walls), through the pairs' own contact path (contact_on_sphere).
  SILOSCOPE_HOT_INLINE void add_wall_contact(std::size_t e, std::size_t i, std::uint32_t record,
                                              Vec3& f, Vec3& t) const {
    const std::size_t k = walls.index[e];
    WallContactList& list = sim.wall_contacts_[k];
    const Wall& wall = sim.settings_.walls[k];
    const double a_i = sizes.radius(i);
    const bool apart = wall.clearly_apart(view.x[i], a_i);
    const auto [gap, normal] = apart ? Wall::Surface{a_i, Vec3::UnitZ()} : wall.surface(view.x[i]);
    Vec3& shear = list.shear[record];
    Vec3& wall_force = list.force[record];
    std::uint8_t& touching = list.touching[record];
    if (gap >= a_i) {
      // Contact open: history deleted. Beads that were not touching this wall either hold zeros
      // already (touching), so they cost a byte's load and no store.
      if (touching) {
        shear.setZero();
        wall_force.setZero();
        touching = 0;
      }
      return;
    }
    const WallPartner partner{2.0 * a_i, sizes.mass(i)};
    const SphereContact<double> c =
        contact_on_sphere(walls.law[e], partner, a_i, triple(view.w[i]), a_i - gap, triple(normal),
                          triple(view.v[i] - wall.velocity), triple(shear), dt);
    shear = vec3(c.law.shear);
    wall_force = vec3(c.force);
    touching = 1;
    f += wall_force;
    t += vec3(c.torque);
  }

  // Velocity Verlet's second half kick, within a step (closing_kick = dt/2); then, if asked, the
  // next step's first half kick and drift.
  SILOSCOPE_HOT_INLINE void kick(std::size_t i, const Vec3& f, const Vec3& t,
                                 detail::DriftExtent& drift_extent) const {
    if (closing_kick == 0.0) return;
    view.v[i] += kick_per_mass(i) * f;
    view.w[i] += kick_per_inertia(i) * t;
    if (drift_next)
      detail::open_and_drift(i, view.x[i], view.v[i], view.w[i], f, t, view.x_build[i], closing_kick,
                             dt, inverse_mass, inverse_inertia, drift_extent);
  }
};

template <class Sizes>
void Simulation::evaluate_forces(const Sizes& sizes, const ActiveWalls& walls, double closing_kick,
                                 bool drift_next) {
  const std::size_t n = particles_.size();
  // Rows go in fixed blocks, whatever the thread count: a block's contact list is gathered into
  // lanes (ContactBatch), evaluated a SIMD vector at a time with its history in place, and
  // scattered back in row order. Blocks of 64 rows (a batch of ~180 contacts, 36 kB) ran 8-12%
  // faster than blocks of 16 on the benchmark work, 128 no faster.
  constexpr std::size_t kRows = kRowsPerBlock;
  const std::size_t blocks = (n + kRows - 1) / kRows;
  const auto team = static_cast<std::size_t>(omp_get_max_threads());
  if (workspaces_.size() < team)
    workspaces_.resize(team, ForceWorkspace{ContactBatch(kernel_isa_), {}});
  balance_.prepare(team, blocks);
  double max_displacement_sq = 0.0, max_speed_sq = 0.0;
  // (Decided after select_contacts: a rebuild there resets the bound.)
  const bool measure_displacement = drift_measures_displacement();
#pragma omp parallel num_threads(static_cast <int>(team)) \
    reduction(max : max_displacement_sq, max_speed_sq)
  {
    const ForceStep<Sizes> step(*this, walls, sizes, closing_kick, drift_next,
                                measure_displacement);
    detail::DriftExtent drift_extent;  // of this thread's beads gathered before the barrier
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    ForceWorkspace& workspace = workspaces_[thread];
    // balance_ gives range r of blocks to thread r (and, should the team be smaller than asked,
    // ranges r, r + team size, ... in turn). A range runs in order, so every row from its first up
    // to the current one is done when a gather runs. The order of every sum is the same whether a
    // bead is gathered at once or after the barrier.
    std::vector<std::uint32_t>& deferred = workspace.deferred;
    deferred.clear();
    const auto members = static_cast<std::size_t>(omp_get_num_threads());
    for (std::size_t range = thread; range < team; range += members) {
      const double started = omp_get_wtime();
      const std::size_t own_blocks_begin = balance_.begin(range),
                        own_blocks_end = balance_.end(range);
      if (own_blocks_begin >= own_blocks_end) continue;
      const std::uint32_t own_first_contact = step.view.contact_start[own_blocks_begin * kRows];
      GatherSequence gathered = step.start_sequence(own_blocks_begin * kRows);
      for (std::size_t b = own_blocks_begin; b < own_blocks_end; ++b) {
        const std::size_t first = b * kRows;
        const std::size_t last = std::min(n, first + kRows);
        const std::uint32_t block_first = step.view.contact_start[first];
        step.fill_and_evaluate(workspace.batch, first, last, block_first);
        step.scatter(workspace.batch, first, last, block_first, own_first_contact, deferred,
                     gathered);
      }
      drift_extent.include(gathered.drift_extent);
      balance_.record(range, omp_get_wtime() - started);
    }
#pragma omp barrier
    // Every row's pass 1 is done.
    const double resumed = omp_get_wtime();
    GatherSequence after_barrier = step.start_sequence(deferred.empty() ? 0 : deferred.front());
    for (const std::uint32_t i : deferred)
      step.gather_with_walls_and_kick(i, step.view.force_on[i], step.view.torque_on[i],
                                      after_barrier);
    drift_extent.include(after_barrier.drift_extent);
    // The balance counts this thread's work on both sides of the barrier, not its wait.
    balance_.record(thread, omp_get_wtime() - resumed);
    max_displacement_sq = drift_extent.displacement_sq;
    max_speed_sq = drift_extent.speed_sq;
  }
  balance_.end_step();
  drifted_extent_ = {max_speed_sq, max_displacement_sq, measure_displacement};
}

}  // namespace siloscope::dem

// Velocity-Verlet stepping (translation and rotation, as LAMMPS nve/sphere), force evaluation
// over the half list with a race-free gather, and the wall contacts.
#include "siloscope/dem/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <omp.h>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace siloscope::dem {

Simulation::Simulation(SimulationSettings settings)
    : settings_(std::move(settings)), kernel_isa_(default_kernel_isa()) {
  if (!(settings_.dt > 0.0)) throw std::invalid_argument("time.dt must be positive");
  if (!(settings_.skin > 0.0)) throw std::invalid_argument("neighbor.skin must be positive");
  if (!(settings_.contact_skin_fraction > 0.0 && settings_.contact_skin_fraction <= 1.0))
    throw std::invalid_argument("contact_skin_fraction must be in (0, 1]");
}

std::int64_t Simulation::add_particle(const Vec3& position, const Vec3& velocity, double radius,
                                      double mass, const Vec3& angular_velocity) {
  if (!(radius > 0.0)) throw std::invalid_argument("particle radius must be positive");
  if (!(mass > 0.0)) throw std::invalid_argument("particle mass must be positive");
  const auto id = static_cast<std::int64_t>(particles_.size());
  particles_.add(position, velocity, radius, mass, id);
  particles_.angular_velocity.back() = angular_velocity;
  position_at_build_.push_back(position);  // the wall lists follow at the rebuild
  needs_rebuild_ = true;
  forces_valid_ = false;
  return id;
}

void Simulation::rebuild_neighbors() {
  const bool sort = settings_.sort_every > 0 &&
                    neighbors_.rebuild_count() % static_cast<std::size_t>(settings_.sort_every) == 0;
  std::vector<std::uint32_t> order;
  if (sort) {
    order = neighbors_.spatial_order(particles_, settings_.skin);
    permute(particles_, order);
  }
  find_equal_beads();
  contact_skin_ = next_contact_skin();
  neighbors_.rebuild(particles_, settings_.skin, sort ? &order : nullptr, contact_skin_);
  contact_drift_ = 0.0;
  position_at_build_ = particles_.position;
  rebuild_wall_contacts(sort ? &order : nullptr);
  needs_rebuild_ = false;
}

double Simulation::next_contact_skin() {
  double top_speed_sq = 0.0, farthest = 0.0;
  for (const Vec3& v : particles_.velocity) top_speed_sq = std::max(top_speed_sq, v.squaredNorm());
  for (const Vec3& x : particles_.position) farthest = std::max(farthest, x.cwiseAbs().maxCoeff());
  // x += dt v rounds each coordinate by up to half an ulp of it, whatever v is; the list's bound
  // adds a generous 2 ulp per step of the largest coordinate it can reach (plus the skin).
  contact_rounding_per_step_ = 2.0 * std::numeric_limits<double>::epsilon() * (farthest + settings_.skin);
  const double widest = settings_.contact_skin_fraction * settings_.skin;
  const double covered = 2.0 * kStepsPerContactSelection * settings_.dt * std::sqrt(top_speed_sq);
  return std::clamp(covered, widest / 16.0, widest);
}

void Simulation::find_equal_beads() {
  const Particles& p = particles_;
  equal_beads_.reset();
  if (p.size() == 0) return;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (p.radius[i] != p.radius[0] || p.mass[i] != p.mass[0]) return;
  equal_beads_ = EqualBeads{p.radius[0], p.mass[0]};
}

namespace {
struct WallHistory {
  Vec3 shear, force;
};
}  // namespace

template <class History>
void Simulation::build_wall_contacts(std::size_t k, History&& history) {
  const Wall& wall = settings_.walls[k];
  const std::size_t n = particles_.size();
  WallContactList list;
  list.wall_position_at_build = wall.position;
  list.record_of.assign(n, -1);
  // A bead at least a + skin from the wall (with a margin for rounding) cannot touch it before
  // this list is built again; one with history is kept whatever the geometry says.
  const double reach = settings_.skin * (1.0 + 1e-9);
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<WallHistory> carried = history(i);
    if (!carried && wall.clearly_apart(position_at_build_[i], particles_.radius[i] + reach)) continue;
    list.record_of[i] = static_cast<std::int32_t>(list.bead.size());
    list.bead.push_back(static_cast<std::uint32_t>(i));
    list.shear.push_back(carried ? carried->shear : Vec3::Zero());
    list.force.push_back(carried ? carried->force : Vec3::Zero());
    list.touching.push_back(carried ? 1 : 0);
  }
  wall_contacts_[k] = std::move(list);
}

void Simulation::rebuild_wall_contacts(const std::vector<std::uint32_t>* new_to_old) {
  for (std::size_t k = 0; k < kWallCount; ++k) {
    if (!settings_.walls[k].enabled) {
      wall_contacts_[k] = WallContactList{};
      continue;
    }
    const WallContactList old = std::move(wall_contacts_[k]);
    build_wall_contacts(k, [&](std::size_t i) -> std::optional<WallHistory> {
      const std::size_t before = new_to_old ? (*new_to_old)[i] : i;
      if (before >= old.record_of.size() || old.record_of[before] < 0) return std::nullopt;
      const auto r = static_cast<std::size_t>(old.record_of[before]);
      if (!old.touching[r]) return std::nullopt;
      return WallHistory{old.shear[r], old.force[r]};
    });
  }
  note_wall_records();
}

void Simulation::note_wall_records() {
  wall_records_.assign(particles_.size(), 0);
  for (std::size_t k = 0; k < kWallCount; ++k) {
    const std::vector<std::int32_t>& record_of = wall_contacts_[k].record_of;
    for (std::size_t i = 0; i < record_of.size(); ++i)
      if (record_of[i] >= 0) wall_records_[i] |= static_cast<std::uint8_t>(1u << k);
  }
}

namespace {
// Bead i's entry of one of a wall list's per-record arrays; zero for a bead with no record.
Vec3 of_record(const std::vector<std::int32_t>& record_of, const std::vector<Vec3>& values, std::size_t i) {
  return i < record_of.size() && record_of[i] >= 0 ? values[static_cast<std::size_t>(record_of[i])] : Vec3::Zero();
}
}  // namespace

Vec3 Simulation::wall_force_on(WallKind kind, std::size_t i) const {
  const WallContactList& list = wall_contacts_[static_cast<std::size_t>(kind)];
  return of_record(list.record_of, list.force, i);
}

Vec3 Simulation::wall_shear_on(WallKind kind, std::size_t i) const {
  const WallContactList& list = wall_contacts_[static_cast<std::size_t>(kind)];
  return of_record(list.record_of, list.shear, i);
}

void Simulation::compute_forces(double closing_kick) {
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
  const std::size_t n = particles_.size();
  const double dt = settings_.dt;
  const ContactParameters& law = settings_.contact;
  PairList& pl = neighbors_.pairs();
  // Released after a run (release_pair_results): every pair of the list writes its result before
  // any gather reads it.
  if (pl.output.size() != pl.contact_list_size()) pl.output.assign(pl.contact_list_size(), PairList::Output{});
  // Pass 1: every pair once, its results stored at its entry in the partner j's incoming list (no
  // two threads write one place); the row's own side (gravity, then the forces on i in row order)
  // is summed here.
  const Vec3 g = settings_.gravity;
  std::array<ContactParameters, kWallCount> wall_law;
  std::array<std::size_t, kWallCount> enabled{};
  std::size_t enabled_count = 0;
  bool walls_changed = false;
  for (std::size_t k = 0; k < kWallCount; ++k) {
    wall_law[k] = law;
    wall_law[k].mu = settings_.walls[k].mu;
    const Wall& wall = settings_.walls[k];
    const WallContactList& list = wall_contacts_[k];
    // Lists again when a wall was switched on or off, or has moved skin/2 since its list.
    walls_changed = walls_changed ||
                    (wall.enabled ? list.record_of.size() != n ||
                                        std::abs(wall.position - list.wall_position_at_build) > 0.5 * settings_.skin
                                  : !list.record_of.empty());
    if (wall.enabled) enabled[enabled_count++] = k;
  }
  if (walls_changed) rebuild_wall_contacts(nullptr);
  // For equal beads, shared values with the per-bead bits.
  const EqualBeads* equal = equal_beads_ ? &*equal_beads_ : nullptr;
  const double closing_kick_per_mass = equal ? closing_kick / equal->mass : 0.0;
  const double closing_kick_per_inertia = equal ? closing_kick / equal->inertia() : 0.0;
  // Rows go in fixed blocks, whatever the thread count: a block's contact list is gathered into
  // lanes (ContactBatch), evaluated a SIMD vector at a time with its history in place (the open
  // pairs get zeros there), and scattered back in row order. Blocks of 64 rows (a batch of ~180
  // contacts, 36 kB) ran 8-12% faster than blocks of 16 on the benchmark work, 128 no faster.
  constexpr std::size_t kRows = kRowsPerBlock;
  const std::size_t blocks = (n + kRows - 1) / kRows;
  const auto team = static_cast<std::size_t>(omp_get_max_threads());
  if (workspaces_.size() < team) workspaces_.resize(team, ForceWorkspace{ContactBatch(kernel_isa_), {}});
  balance_.prepare(team, blocks);
#pragma omp parallel num_threads(static_cast<int>(team))
  {
    // The hot loops use raw pointers, taken once by each thread: a store through a double may
    // alias the std::vectors' own pointers, and would make the compiler load each again after it
    // (and the region's shared variables too, which it reaches by reference).
    const Vec3* const x = particles_.position.data();
    Vec3* const v = particles_.velocity.data();
    Vec3* const w = particles_.angular_velocity.data();
    const double* const a = particles_.radius.data();
    const double* const m = particles_.mass.data();
    Vec3* const force_on = particles_.force.data();
    Vec3* const torque_on = particles_.torque.data();
    const std::uint32_t* const contact_start = pl.contact_start.data();
    const std::uint32_t* const contact_end = pl.contact_end.data();
    const std::uint32_t* const partner = pl.partner.data();
    const std::uint32_t* const incoming_start = pl.incoming_start.data();
    const std::uint32_t* const incoming_pair = pl.incoming_pair.data();
    const std::uint32_t* const output_of = pl.output_of.data();
    double* const pair_shear = pl.shear.lanes();
    PairList::Output* const pair_output = pl.output.data();
    // Pass 2 for particle i, given the sums of its own row: the results of its pairs as partner j
    // (its incoming entries, in pair order) and its wall contacts; then, within a step, velocity
    // Verlet's second half kick (while the bead is in cache). No pair reads the bead's velocity after this: its own row is done, and
    // its incoming pairs, the only other rows that have it as partner, are done before pass 2.
    std::array<const std::int32_t*, kWallCount> wall_record_of{};  // of the enabled walls, in order
    for (std::size_t e = 0; e < enabled_count; ++e) wall_record_of[e] = wall_contacts_[enabled[e]].record_of.data();
    const std::uint8_t* const wall_records = wall_records_.data();
    const auto finish = [&](std::size_t i, Vec3 f, Vec3 t) SILOSCOPE_HOT_LAMBDA {
      for (std::uint32_t q = incoming_start[i]; q < incoming_start[i + 1]; ++q) {
        f -= pair_output[q].force;
        t -= pair_output[q].partner_torque;
      }
      // (Most beads are far from every wall: one byte tells.)
      const std::size_t walls_near = enabled_count != 0 && wall_records[i] != 0 ? enabled_count : 0;
      for (std::size_t e = 0; e < walls_near; ++e) {
        const std::int32_t record = wall_record_of[e][i];
        if (record < 0) continue;  // too far from the wall to touch it before the next list
        const std::size_t k = enabled[e];
        WallContactList& list = wall_contacts_[k];
        const Wall& wall = settings_.walls[k];
        const bool apart = wall.clearly_apart(x[i], a[i]);
        const auto [gap, normal] = apart ? Wall::Surface{a[i], Vec3::UnitZ()} : wall.surface(x[i]);
        Vec3& shear = list.shear[record];
        Vec3& wall_force = list.force[record];
        std::uint8_t& touching = list.touching[record];
        if (gap >= a[i]) {
          // Contact open: history deleted. Beads that were not touching this wall either hold
          // zeros already (touching), so they cost a byte's load and no store.
          if (touching) {
            shear.setZero();
            wall_force.setZero();
            touching = 0;
          }
          continue;
        }
        // The wall is the contact partner j with infinite mass (docs/physics.md, Walls).
        ContactState c;
        c.normal = normal;
        c.overlap = a[i] - gap;
        const double arm = lever_arm(a[i], c.overlap);
        c.relative_velocity = v[i] - wall.velocity - arm * w[i].cross(normal);
        c.hertz_diameter = 2.0 * a[i];
        c.effective_mass = m[i];
        const ContactForce fw = hertz_history_force(wall_law[k], c, shear, dt);
        shear = fw.shear;
        wall_force = fw.normal_force + fw.tangential_force;
        touching = 1;
        f += wall_force;
        t += (-arm * normal).cross(fw.tangential_force);
      }
      force_on[i] = f;
      torque_on[i] = t;
      if (closing_kick != 0.0) {
        v[i] += (equal ? closing_kick_per_mass : closing_kick / m[i]) * f;
        w[i] += (equal ? closing_kick_per_inertia : closing_kick / particles_.inertia(i)) * t;
      }
    };
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    ForceWorkspace& workspace = workspaces_[thread];
    ContactBatch& batch = workspace.batch;
    // Pass 2 runs right after a block's pass 1, while the block's pairs are still in cache, for
    // every particle whose incoming pairs all belong to this thread's rows (so are done: they
    // precede it). The others, near the start of the thread's rows, wait for the barrier. The
    // order of every sum is the same either way.
    // balance_ gives range r of blocks to thread r (and, should the team be smaller than asked,
    // ranges r, r + team size, ... in turn). A range runs in order, so every row from its first
    // up to the current one is done when a gather runs.
    std::vector<std::uint32_t>& deferred = workspace.deferred;
    deferred.clear();
    const auto members = static_cast<std::size_t>(omp_get_num_threads());
    for (std::size_t range = thread; range < team; range += members) {
      const double started = omp_get_wtime();
      const std::size_t own_blocks_begin = balance_.begin(range), own_blocks_end = balance_.end(range);
      if (own_blocks_begin >= own_blocks_end) continue;
      const std::uint32_t own_first_contact = contact_start[own_blocks_begin * kRows];
      for (std::size_t b = own_blocks_begin; b < own_blocks_end; ++b) {
        const std::size_t first = b * kRows;
        const std::size_t last = std::min(n, first + kRows);
        // The block's contacts are lanes [0, count) of the batch and of the history, contact
        // block_first + q in lane q (PairList).
        const std::uint32_t block_first = contact_start[first];
        batch.reset(contact_end[last - 1] - block_first, equal);
        // (Row values go into locals: the stores below could otherwise alias them.)
        const auto fill_batch = [&](auto&& add) SILOSCOPE_HOT_LAMBDA {
          for (std::size_t i = first; i < last; ++i) {
            const Vec3 x_i = x[i], v_i = v[i], w_i = w[i];
            const double a_i = a[i], m_i = m[i];
            for (std::uint32_t k = contact_start[i]; k < contact_end[i]; ++k) {
              const std::uint32_t j = partner[k];
              add(x_i - x[j], v_i - v[j], w_i, w[j], a_i, a[j], m_i, m[j]);
            }
          }
        };
        if (equal) {
          fill_batch([&](const Vec3& d, const Vec3& u, const Vec3& w_i, const Vec3& w_j, double, double,
                         double, double) { batch.add_equal(d, u, w_i, w_j); });
        } else {
          fill_batch([&](const Vec3& d, const Vec3& u, const Vec3& w_i, const Vec3& w_j, double a_i,
                         double a_j, double m_i, double m_j) { batch.add(d, u, w_i, w_j, a_i, a_j, m_i, m_j); });
        }
        batch.evaluate(law, dt, pair_shear + shear_offset(block_first));
        const ContactBatch::Columns out = batch.columns();
        for (std::size_t i = first; i < last; ++i) {
          Vec3 f = m[i] * g;
          Vec3 t = Vec3::Zero();
          for (std::uint32_t k = contact_start[i]; k < contact_end[i]; ++k) {
            const double* const c = out.contact(k - block_first);
            const Vec3 force = ContactBatch::Columns::get(c, kForce);
            pair_output[output_of[k]] = {force, ContactBatch::Columns::get(c, kTorquePartner)};
            f += force;
            t -= ContactBatch::Columns::get(c, kTorqueArmRow);
          }
          // Incoming pairs are listed in pair order, so the first is the earliest row's.
          const std::uint32_t q0 = incoming_start[i];
          if (q0 == incoming_start[i + 1] || incoming_pair[q0] >= own_first_contact) {
            finish(i, f, t);
          } else {
            force_on[i] = f;
            torque_on[i] = t;
            deferred.push_back(static_cast<std::uint32_t>(i));
          }
        }
      }
      balance_.record(range, omp_get_wtime() - started);
    }
#pragma omp barrier
    // Every row's pass 1 is done.
    const double resumed = omp_get_wtime();
    for (const std::uint32_t i : deferred) finish(i, force_on[i], torque_on[i]);
    // The balance counts this thread's work on both sides of the barrier, not its wait.
    balance_.record(thread, omp_get_wtime() - resumed);
  }
  balance_.end_step();
  forces_valid_ = true;
}

void Simulation::release_pair_results() {
  std::vector<PairList::Output>().swap(neighbors_.pairs().output);
}

void Simulation::step() {
  if (!forces_valid_) compute_forces();
  const std::size_t n = particles_.size();
  const double dt = settings_.dt;
  const double half = 0.5 * dt;
  auto& p = particles_;
  double max_sq = 0.0;  // largest displacement since the last build, checked every step
  double max_speed_sq = 0.0;  // of this step's drift, for the contact list's bound
  // The threads take the rows the force loop's balance gave them (a slower core, fewer rows).
  const auto team = static_cast<std::size_t>(omp_get_max_threads());
  balance_.prepare(team, (n + kRowsPerBlock - 1) / kRowsPerBlock);  // as compute_forces does
  // Equal beads: one division for all (with the per-bead bits).
  const bool equal = equal_beads_.has_value();
  const double equal_inverse_mass = equal ? 1.0 / equal_beads_->mass : 0.0;
  const double equal_inverse_inertia = equal ? 1.0 / equal_beads_->inertia() : 0.0;
#pragma omp parallel num_threads(static_cast<int>(team)) reduction(max : max_sq, max_speed_sq)
  {
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    const auto members = static_cast<std::size_t>(omp_get_num_threads());
    // Raw pointers, taken by each thread (as in compute_forces: no reloads of the vectors'
    // data pointers per bead).
    Vec3* const x = p.position.data();
    Vec3* const v = p.velocity.data();
    Vec3* const w = p.angular_velocity.data();
    const Vec3* const f = p.force.data();
    const Vec3* const t = p.torque.data();
    const Vec3* const x_build = position_at_build_.data();
    const auto kick_and_drift = [&](std::size_t begin, std::size_t end, auto&& inverse_mass,
                                    auto&& inverse_inertia) SILOSCOPE_HOT_LAMBDA {
      for (std::size_t i = begin; i < end; ++i) {
        v[i] += half * inverse_mass(i) * f[i];
        w[i] += half * inverse_inertia(i) * t[i];
        x[i] += dt * v[i];
        max_speed_sq = std::max(max_speed_sq, v[i].squaredNorm());
        max_sq = std::max(max_sq, (x[i] - x_build[i]).squaredNorm());
      }
    };
    for (std::size_t range = thread; range < team; range += members) {
      const std::size_t begin = balance_.begin(range) * kRowsPerBlock;
      const std::size_t end = std::min(n, balance_.end(range) * kRowsPerBlock);
      if (equal) {
        kick_and_drift(begin, end, [&](std::size_t) { return equal_inverse_mass; },
                       [&](std::size_t) { return equal_inverse_inertia; });
      } else {
        kick_and_drift(begin, end, [&](std::size_t i) { return 1.0 / p.mass[i]; },
                       [&](std::size_t i) { return 1.0 / p.inertia(i); });
      }
    }
  }
  for (Wall& wall : settings_.walls) {
    // Planes move with their velocity; the cylinder's geometry is invariant along its axis.
    if (wall.kind != WallKind::kCylinder) wall.position += dt * wall.velocity.z();
  }
  const double trigger = 0.5 * settings_.skin;
  if (max_sq > trigger * trigger) needs_rebuild_ = true;
  contact_drift_ += dt * std::sqrt(max_speed_sq) + contact_rounding_per_step_;
  compute_forces(half);  // and the second half kick
  time_ += dt;
  ++step_;
  if (settings_.finite_check_every > 0 && step_ % settings_.finite_check_every == 0) check_finite();
}

void Simulation::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

void Simulation::check_finite() const {
  const auto& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() ||
        !p.angular_velocity[i].allFinite()) {
      std::ostringstream msg;
      msg << "non-finite state of particle id " << p.id[i] << " at step " << step_ << " (t = "
          << time_ << "): the integration blew up; reduce time.dt or check contact.k_n";
      throw std::runtime_error(msg.str());
    }
  }
}

SimulationState Simulation::state() const {
  SimulationState st;
  st.particles = particles_;
  st.position_at_build = position_at_build_;
  st.pair_history = pair_history();
  for (std::size_t w = 0; w < kWallCount; ++w) {
    // Dense per bead, as before the lists: all zero far from the wall, empty for a disabled one.
    if (!settings_.walls[w].enabled) continue;
    const auto kind = static_cast<WallKind>(w);
    st.wall_shear[w].resize(particles_.size());
    st.wall_force[w].resize(particles_.size());
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      st.wall_shear[w][i] = wall_shear_on(kind, i);
      st.wall_force[w][i] = wall_force_on(kind, i);
    }
  }
  for (std::size_t w = 0; w < kWallCount; ++w) {
    st.wall_position[w] = settings_.walls[w].position;
    st.wall_velocity[w] = settings_.walls[w].velocity;
  }
  st.time = time_;
  st.step = step_;
  st.rebuilds = rebuild_count();
  return st;
}

std::vector<NeighborList::SeedContact> Simulation::pair_history() const {
  std::size_t count = 0;
  for_each_pair_history([&](std::uint32_t, std::uint32_t, const Vec3&) { ++count; });
  std::vector<NeighborList::SeedContact> history;
  history.reserve(count);
  for_each_pair_history([&](std::uint32_t i, std::uint32_t j, const Vec3& shear) {
    history.push_back({i, j, shear});
  });
  return history;
}

void Simulation::restore(const SimulationState& st) {
  const std::size_t n = st.particles.size();
  if (st.complete && st.position_at_build.size() != n)
    throw std::invalid_argument("restart state: reference positions do not match the particles");
  for (std::size_t w = 0; w < kWallCount; ++w) {
    const std::size_t size = st.wall_shear[w].size();
    if ((size != n && size != 0) || st.wall_force[w].size() != size)
      throw std::invalid_argument("restart state: wall histories do not match the particles");
  }
  for (const auto& c : st.pair_history)
    if (c.first >= n || c.second >= n)
      throw std::invalid_argument("restart state: a contact names a particle that does not exist");
  particles_ = st.particles;
  find_equal_beads();
  if (st.complete) {
    for (std::size_t w = 0; w < kWallCount; ++w) {
      settings_.walls[w].position = st.wall_position[w];
      settings_.walls[w].velocity = st.wall_velocity[w];
    }
  }
  position_at_build_ = st.complete ? st.position_at_build : particles_.position;
  for (std::size_t w = 0; w < kWallCount; ++w) {
    // Histories for the walls this simulation has: none where the state has none (a wall
    // disabled when it was saved), and no list for a wall disabled here.
    if (!settings_.walls[w].enabled) {
      wall_contacts_[w] = WallContactList{};
      continue;
    }
    const std::vector<Vec3>& shear = st.wall_shear[w];
    const std::vector<Vec3>& force = st.wall_force[w];
    build_wall_contacts(w, [&](std::size_t i) -> std::optional<WallHistory> {
      if (shear.empty() || (shear[i] == Vec3::Zero() && force[i] == Vec3::Zero())) return std::nullopt;
      return WallHistory{shear[i], force[i]};
    });
  }
  note_wall_records();
  time_ = st.time;
  step_ = st.step;
  if (!st.complete) {
    neighbors_ = NeighborList{};  // no history of an earlier run's beads may be carried over
    needs_rebuild_ = true;
    forces_valid_ = false;
    return;
  }
  // The list is rebuilt from the positions of the last build, so it is the list the interrupted
  // run had: same pairs, same rebuild schedule.
  Particles at_build = particles_;
  at_build.position = st.position_at_build;
  neighbors_.rebuild_with_history(at_build, settings_.skin, st.pair_history);
  neighbors_.set_rebuild_count(static_cast<std::size_t>(st.rebuilds));
  needs_rebuild_ = false;
  // The contact list is every Verlet pair now; it is selected for the current positions before
  // the next evaluation.
  contact_drift_ = std::numeric_limits<double>::infinity();
  // Forces of the last evaluation come with the state; evaluating again would add v_t dt to the
  // history a second time.
  forces_valid_ = true;
}

double Simulation::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    e += 0.5 * particles_.mass[i] * particles_.velocity[i].squaredNorm() +
         0.5 * particles_.inertia(i) * particles_.angular_velocity[i].squaredNorm();
  }
  return e;
}

WallLoad Simulation::wall_load(WallKind kind) const {
  const Wall& wall = settings_.walls[static_cast<std::size_t>(kind)];
  WallLoad load;
  for_each_wall_force(kind, [&](std::size_t i, const Vec3& f) {
    const auto [gap, normal] = wall.surface(particles_.position[i]);
    const Vec3 contact_point = particles_.position[i] - gap * normal;
    load.force -= f;
    load.torque -= contact_point.cross(f);
  });
  return load;
}

}  // namespace siloscope::dem

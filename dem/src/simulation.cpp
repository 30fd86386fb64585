// Velocity-Verlet stepping (translation and rotation, as LAMMPS nve/sphere), the wall contact
// lists, and the state for restarts. The force evaluation is force_step.cpp.
#include "siloscope/dem/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "siloscope/dem/bead_sizes.hpp"
#include "siloscope/dem/ordered_compaction.hpp"
#include "siloscope/dem/verlet_drift.hpp"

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
  build_drift_ = 0.0;
  copy_positions_at_build();
  rebuild_wall_contacts(sort ? &order : nullptr);
  needs_rebuild_ = false;
}

void Simulation::copy_positions_at_build() {
  const std::size_t n = particles_.size();
  position_at_build_.resize(n);
  const Vec3* const x = particles_.position.data();
  Vec3* const at_build = position_at_build_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) at_build[i] = x[i];
}

double Simulation::next_contact_skin() {
  double top_speed_sq = 0.0, farthest = 0.0;
  const std::size_t n = particles_.size();
  const Vec3* const v = particles_.velocity.data();
  const Vec3* const x = particles_.position.data();
#pragma omp parallel for schedule(static) reduction(max : top_speed_sq, farthest)
  for (std::size_t i = 0; i < n; ++i) {
    top_speed_sq = std::max(top_speed_sq, v[i].squaredNorm());
    farthest = std::max(farthest, x[i].cwiseAbs().maxCoeff());
  }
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
  const std::size_t n = p.size();
  if (n == 0) return;
  const double* const radius = p.radius.data();
  const double* const mass = p.mass.data();
  bool equal = true;
#pragma omp parallel for schedule(static) reduction(&& : equal)
  for (std::size_t i = 1; i < n; ++i) equal = equal && radius[i] == radius[0] && mass[i] == mass[0];
  if (equal) equal_beads_ = EqualBeads{radius[0], mass[0]};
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
  list.record_of.resize(n);
  // A bead at least a + skin from the wall (with a margin for rounding) cannot touch it before
  // this list is built again; one with history is kept whatever the geometry says.
  const double reach = settings_.skin * (1.0 + 1e-9);
  const auto listed = [&](std::size_t i) {
    return history(i) || !wall.clearly_apart(position_at_build_[i], particles_.radius[i] + reach);
  };
  // The records in bead order, written by all the threads (the same list for any team).
  ordered_compaction(
      n, 1024, [&](std::size_t i) -> std::size_t { return listed(i) ? 1 : 0; },
      [&](std::size_t records) {
        list.bead.resize(records);
        list.shear.resize(records);
        list.force.resize(records);
        list.touching.resize(records);
      },
      [&](std::size_t i, std::size_t r) {
        if (!listed(i)) {
          list.record_of[i] = -1;
          return r;
        }
        const std::optional<WallHistory> carried = history(i);
        list.record_of[i] = static_cast<std::int32_t>(r);
        list.bead[r] = static_cast<std::uint32_t>(i);
        list.shear[r] = carried ? carried->shear : Vec3::Zero();
        list.force[r] = carried ? carried->force : Vec3::Zero();
        list.touching[r] = carried ? 1 : 0;
        return r + 1;
      });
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
  for (std::size_t k = 0; k < kWallCount; ++k)
    for (const std::uint32_t i : wall_contacts_[k].bead)
      wall_records_[i] |= static_cast<std::uint8_t>(1u << k);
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

void Simulation::release_pair_results() {
  std::vector<PairList::Output>().swap(neighbors_.pairs().output);
}

void Simulation::step() { advance(false); }

void Simulation::run(std::int64_t steps) {
  // Each step but the last drifts the beads for the next one inside its force loop.
  for (std::int64_t s = 0; s < steps; ++s) advance(s + 1 < steps);
}

void Simulation::advance(bool drift_next) {
  if (!stepped_) {
    const double started = omp_get_wtime();
    if (!forces_valid_) compute_forces();
    setup_seconds_ = omp_get_wtime() - started;
    stepped_ = true;
  } else if (!forces_valid_) {
    compute_forces();  // beads were added (a pour's insertion): part of the stepping
  }
  const double dt = settings_.dt;
  const double half = 0.5 * dt;
  detail::DriftExtent extent;
  if (drifted_) {
    extent = drifted_extent_;  // the last force loop drifted the beads already
  } else {
    const std::size_t n = particles_.size();
    auto& p = particles_;
    double max_displacement_sq = 0.0, max_speed_sq = 0.0;
    const bool measure = drift_measures_displacement();
    // The threads take the rows the force loop's balance gave them (a slower core, fewer rows).
    const auto team = static_cast<std::size_t>(omp_get_max_threads());
    balance_.prepare(team, (n + kRowsPerBlock - 1) / kRowsPerBlock);  // as compute_forces does
#pragma omp parallel num_threads(static_cast<int>(team)) reduction(max : max_displacement_sq, max_speed_sq)
    {
      const auto thread = static_cast<std::size_t>(omp_get_thread_num());
      const auto members = static_cast<std::size_t>(omp_get_num_threads());
      // Raw pointers, taken by each thread (as in the force loop: no reloads of the vectors' data
      // pointers per bead).
      Vec3* const x = p.position.data();
      Vec3* const v = p.velocity.data();
      Vec3* const w = p.angular_velocity.data();
      const Vec3* const f = p.force.data();
      const Vec3* const t = p.torque.data();
      const Vec3* const x_build = position_at_build_.data();
      detail::DriftExtent own;
      own.measured = measure;
      with_bead_sizes(equal_beads_, p, [&](const auto& sizes) SILOSCOPE_HOT_LAMBDA {
        const auto inverse_mass = sizes.per_mass(1.0);
        const auto inverse_inertia = sizes.per_inertia(1.0);
        for (std::size_t range = thread; range < team; range += members) {
          const std::size_t end = std::min(n, balance_.end(range) * kRowsPerBlock);
          for (std::size_t i = balance_.begin(range) * kRowsPerBlock; i < end; ++i)
            detail::open_and_drift(i, x[i], v[i], w[i], f[i], t[i], x_build[i], half, dt,
                                   inverse_mass, inverse_inertia, own);
        }
      });
      max_displacement_sq = own.displacement_sq;
      max_speed_sq = own.speed_sq;
    }
    extent = {max_speed_sq, max_displacement_sq, measure};
  }
  for (Wall& wall : settings_.walls) {
    // Planes move with their velocity; the cylinder's geometry is invariant along its axis.
    if (wall.kind != WallKind::kCylinder) wall.position += dt * wall.velocity.z();
  }
  const double trigger = 0.5 * settings_.skin;
  const double moved_at_most = dt * std::sqrt(extent.speed_sq) + contact_rounding_per_step_;
  contact_drift_ += moved_at_most;
  build_drift_ += moved_at_most;
  // (0.999: a margin far above the rounding of the displacements.)
  if (!extent.measured && build_drift_ >= 0.999 * trigger) extent.displacement_sq = largest_displacement_sq();
  if (extent.displacement_sq > trigger * trigger) needs_rebuild_ = true;
  compute_forces(half, drift_next);  // and the second half kick (and the next drift)
  time_ += dt;
  ++step_;
  if (settings_.finite_check_every > 0 && step_ % settings_.finite_check_every == 0) check_finite();
}

bool Simulation::drift_measures_displacement() const {
  return build_drift_ >= 0.25 * settings_.skin;  // half the trigger
}

double Simulation::largest_displacement_sq() const {
  double largest = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    largest = std::max(largest, (particles_.position[i] - position_at_build_[i]).squaredNorm());
  return largest;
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
  build_drift_ = std::numeric_limits<double>::infinity();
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

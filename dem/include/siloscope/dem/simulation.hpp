// The DEM engine: spheres in a silo, Hertzian history contacts, velocity-Verlet integration.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "siloscope/dem/contact_law.hpp"
#include "siloscope/dem/contact_batch.hpp"
#include "siloscope/dem/neighbor_list.hpp"
#include "siloscope/dem/particles.hpp"
#include "siloscope/dem/thread_balance.hpp"
#include "siloscope/dem/verlet_drift.hpp"
#include "siloscope/dem/walls.hpp"

namespace siloscope::dem {

struct SimulationSettings {
  double dt = 1e-4;
  Vec3 gravity{0, 0, -1};
  ContactParameters contact;  // particle-particle; walls use it with their own mu
  std::array<Wall, kWallCount> walls{
      Wall{WallKind::kFloor, true, 0.0, Vec3::Zero(), 0.5},
      Wall{WallKind::kCylinder, true, 5.0, Vec3::Zero(), 0.5},
      Wall{WallKind::kLid, false, 1e9, Vec3::Zero(), 0.5}};
  double skin = 0.3;         // Verlet skin, rebuild when a particle moved more than skin/2
  // The contact list's largest skin as a fraction of `skin` (see PairList). Within it the skin
  // follows the beads' top speed (Simulation::next_contact_skin); smaller skips more open pairs in
  // every step and selects the list again more often. Results do not depend on it.
  double contact_skin_fraction = 1.0 / 16.0;
  int sort_every = 20;       // re-sort particles spatially every this many rebuilds (0: never)
  int finite_check_every = 1000;  // steps between checks that the state holds no NaN/inf
};

// A contact between two particles as seen by a measurement: indices, branch, force on i.
struct PairContactView {
  std::uint32_t i, j;
  Vec3 normal;  // from j to i
  double overlap;
  Vec3 force;   // on i; on j it is minus this
};

// Everything needed to continue a run bit for bit: particle state in its internal order, the
// forces of the last evaluation (velocity Verlet's first half kick needs them), every contact's
// history, the neighbour list's reference positions and counters, and the walls.
struct SimulationState {
  Particles particles;
  std::vector<Vec3> position_at_build;
  std::vector<NeighborList::SeedContact> pair_history;  // by index into particles
  std::array<std::vector<Vec3>, kWallCount> wall_shear;
  std::array<std::vector<Vec3>, kWallCount> wall_force;
  std::array<double, kWallCount> wall_position{};
  std::array<Vec3, kWallCount> wall_velocity{};
  double time = 0.0;
  std::int64_t step = 0;
  std::int64_t rebuilds = 0;
  // False for a bare packing (positions only, e.g. from another code): forces, history and
  // neighbour list are then built afresh.
  bool complete = true;
};

class Simulation {
 public:
  explicit Simulation(SimulationSettings settings);

  // Adds a bead; returns its stable id. The neighbour list is rebuilt before the next step.
  std::int64_t add_particle(const Vec3& position, const Vec3& velocity, double radius, double mass,
                            const Vec3& angular_velocity = Vec3::Zero());

  void step();
  // `steps` steps: the same bits as as many step() calls, faster (each step but the last drifts
  // the beads for the next one inside its force loop, while they are in cache).
  void run(std::int64_t steps);

  const SimulationSettings& settings() const { return settings_; }
  // The instruction set of the pair kernel (default_kernel_isa(): fixed at construction).
  KernelIsa kernel_isa() const { return kernel_isa_; }
  // Wall motion is changed between steps by the protocols (drag, stop).
  Wall& wall(WallKind kind) { return settings_.walls[static_cast<std::size_t>(kind)]; }
  const Wall& wall(WallKind kind) const { return settings_.walls[static_cast<std::size_t>(kind)]; }
  void set_wall_friction(WallKind kind, double mu) { wall(kind).mu = mu; }

  const Particles& particles() const { return particles_; }
  double time() const { return time_; }
  std::int64_t step_index() const { return step_; }
  const NeighborList& neighbors() const { return neighbors_; }

  // Measurements: const, they never change the state.
  double kinetic_energy() const;            // translational + rotational, summed in index order
  WallLoad wall_load(WallKind kind) const;  // force and torque the grains exert on the wall
  // The last force of that wall on bead i and the bead's tangential history there; zero when it
  // did not touch the wall (or the wall is disabled).
  Vec3 wall_force_on(WallKind kind, std::size_t i) const;
  Vec3 wall_shear_on(WallKind kind, std::size_t i) const;
  // Calls visit(i, force) for each bead on which that wall's last force is non-zero, by index.
  template <class Visitor>
  void for_each_wall_force(WallKind kind, Visitor&& visit) const;
  template <class Visitor>
  void for_each_pair_contact(Visitor&& visit) const;  // throws after release_pair_results()

  // Frees the pair results of the last evaluation, about a fifth of the engine's memory, which only
  // for_each_pair_contact and the next step read: called once a run is over, before its output
  // is written (that is the run's memory peak otherwise). The state is untouched; the next step
  // evaluates the results again with the same bits.
  void release_pair_results();

  // The pieces of state() without copying the particles (the run file writes them in place).
  std::vector<NeighborList::SeedContact> pair_history() const;  // contacts with history, by index
  // Calls visit(first, second, shear) for each of pair_history()'s contacts, in its order, with
  // no copy of the list.
  template <class Visitor>
  void for_each_pair_history(Visitor&& visit) const;
  const std::vector<Vec3>& position_at_build() const { return position_at_build_; }
  std::int64_t rebuild_count() const { return static_cast<std::int64_t>(neighbors_.rebuild_count()); }
  // How often the contact list was selected again between rebuilds (diagnostics).
  std::int64_t contact_selection_count() const { return contact_selections_; }
  // Wall time of the force evaluation before this object's first step: the neighbour list from
  // scratch (with its spatial sort), the wall lists and the first forces. It is what LAMMPS does in
  // a run's set-up, outside its "Loop time"; a diagnostic, not part of the state.
  double setup_seconds() const { return setup_seconds_; }

  SimulationState state() const;
  // Continues from `state`; the walls' friction stays that of this simulation's settings.
  void restore(const SimulationState& state);

 private:
  void rebuild_neighbors();
  void copy_positions_at_build();  // position_at_build_ = the positions, on all threads
  // Forces and torques of the current positions; with closing_kick = dt/2 (inside step()) also
  // velocity Verlet's second half kick with them. Its steps are in force_step.cpp.
  // With drift_next as well, each bead's opening half kick and drift of the next step right after
  // its closing kick (the state between the two steps is then never formed).
  void compute_forces(double closing_kick = 0.0, bool drift_next = false);
  // One velocity Verlet step; drift_next as compute_forces (only run() asks for it, never for its
  // last step, so the state seen between calls is always whole).
  void advance(bool drift_next);
  // The neighbour list rebuilt when a bead moved skin/2, else the contact list selected again
  // when a left-out pair may have closed its gap.
  void select_contacts();
  // The enabled walls, in order, with their contact law and lists.
  struct ActiveWalls {
    std::size_t count = 0;
    std::array<std::size_t, kWallCount> index{};
    std::array<ContactParameters, kWallCount> law{};  // the pairs' law with the wall's mu
    std::array<const std::uint32_t*, kWallCount> bead{};  // the beads with records, ascending
    std::array<std::uint32_t, kWallCount> records{};
  };
  // The wall lists built again when stale (a wall switched on or off, or moved skin/2).
  ActiveWalls renew_wall_contacts();
  struct ForceViews;
  template <class Sizes>
  struct ForceStep;
  // Pass 1 and 2 of the force loop over the threads, for the beads' sizes (bead_sizes.hpp).
  template <class Sizes>
  void evaluate_forces(const Sizes& sizes, const ActiveWalls& walls, double closing_kick,
                       bool drift_next);
  void check_finite() const;
  // Sets equal_beads_ from the particles (after any change to them).
  void find_equal_beads();

  SimulationSettings settings_;
  KernelIsa kernel_isa_;  // of the pair kernel; every choice gives the same bits
  Particles particles_;
  NeighborList neighbors_;
  std::vector<Vec3> position_at_build_;
  // The skin for a contact list selected now: what the beads' top speed covers in
  // kStepsPerContactSelection steps (twice: two beads approach), within [1/16, 1] of
  // contact_skin_fraction x skin. A tight list is cheaper to walk, and selecting it costs about a
  // tenth of a step per bead: at the benchmark's 0.16 d/tau that is 0.0016 d and 2.6 list pairs
  // per bead instead of 3.1 at skin/16.
  // (Also sets contact_rounding_per_step_ for the positions now.)
  double next_contact_skin();
  static constexpr double kStepsPerContactSelection = 50.0;
  double contact_skin_ = 0.0;  // of the contact list in use
  // A bound on how far any bead moved since the contact list was selected: the sum over steps of
  // dt max_i |v_i| (the drift's velocities). Two beads closed their gap by at most twice this, so
  // the list must be selected again before 2 contact_drift_ reaches contact_skin_.
  double contact_drift_ = 0.0;
  double contact_rounding_per_step_ = 0.0;  // added to it per step: the drift's rounding
  // The same bound since the neighbour build (infinite when unknown, after a restore). While it
  // stays below half the rebuild trigger (skin/2) no bead can have moved that far, and the drift
  // skips measuring each bead's displacement (a load of position_at_build_ per bead and step):
  // the rebuilds come at the same steps.
  double build_drift_ = std::numeric_limits<double>::infinity();
  // Whether the next drift measures the displacements; and, for a step that did not, the exact
  // largest displacement, should the bound have passed the trigger within that one step.
  bool drift_measures_displacement() const;
  double largest_displacement_sq() const;
  // Every bead's radius and mass when they are all the same: the force loop and the kicks then
  // use these, and no division per bead (the same bits as per-bead values).
  std::optional<EqualBeads> equal_beads_;
  std::int64_t contact_selections_ = 0;
  // Per wall, the beads that can touch it before its list is built again, with their history
  // there. A bead farther than its radius plus the skin from the wall at the build cannot reach
  // it before then: it moves at most skin/2 before the next neighbour build, and the lists are
  // built again once the wall has moved skin/2. So the cylinder keeps records for the outer
  // ring of beads, not for all of them (4 bytes per bead and wall instead of 49).
  struct WallContactList {
    std::vector<std::int32_t> record_of;  // per bead: its record, or -1 (too far to touch)
    std::vector<std::uint32_t> bead;      // per record, ascending
    std::vector<Vec3> shear;              // Delta s_t of the bead on the wall
    std::vector<Vec3> force;              // the wall's last force on the bead
    // 1 while the bead touched the wall at the last evaluation; 0 means its shear and force are
    // zero (so a bead that stays off the wall needs no store).
    std::vector<std::uint8_t> touching;
    double wall_position_at_build = 0.0;
  };
  std::array<WallContactList, kWallCount> wall_contacts_;
  // Builds the enabled walls' lists from position_at_build_ and carries the history over (beads
  // re-ordered by `new_to_old`, if given); a disabled wall's list is emptied.
  void rebuild_wall_contacts(const std::vector<std::uint32_t>* new_to_old);
  // Builds wall k's list with the history of bead i taken from history(i) -> const record or null.
  // (Callers then note the records: note_wall_records.)
  template <class History>
  void build_wall_contacts(std::size_t k, History&& history);
  // Per bead: bit k set when wall k's list holds a record for it (the force loop skips the walls
  // for the beads far from all of them, most beads, at one byte's load). Set from the lists by
  // note_wall_records, after every change of them.
  std::vector<std::uint8_t> wall_records_;
  static_assert(kWallCount <= 8, "wall_records_ holds one bit per wall");
  void note_wall_records();
  double time_ = 0.0;
  std::int64_t step_ = 0;
  bool needs_rebuild_ = true;
  // The beads hold the next step's positions and half-step velocities (inside run() only), and
  // the extent of that drift.
  bool drifted_ = false;
  detail::DriftExtent drifted_extent_;
  bool forces_valid_ = false;
  bool stepped_ = false;  // setup_seconds_ is measured (by the first step)
  double setup_seconds_ = 0.0;
  // Per-thread scratch of the force loop, kept across steps so that a step allocates nothing.
  // A cache line of its own each: a thread writes its batch's count with every contact, and a
  // neighbour's fields on the same line would bounce between the cores.
  struct alignas(64) ForceWorkspace {
    ContactBatch batch;
    std::vector<std::uint32_t> deferred;        // beads whose gather waits for the barrier
  };
  std::vector<ForceWorkspace> workspaces_;
  // Which thread takes which row blocks; moved by measured time, never changes a result.
  ThreadBalance balance_;
  static constexpr std::size_t kRowsPerBlock = PairList::kRowsPerBlock;  // rows of a force-loop block
};

template <class Visitor>
void Simulation::for_each_pair_history(Visitor&& visit) const {
  const PairList& pl = neighbors_.pairs();
  const std::size_t rows = pl.row_count();
  for (std::size_t i = 0; i < rows; ++i)
    for (std::uint32_t k = pl.contact_start[i]; k < pl.contact_end[i]; ++k) {
      const Vec3 shear = pl.shear.get(k);
      if (shear != Vec3::Zero()) visit(static_cast<std::uint32_t>(i), pl.partner[k], shear);
    }
}

template <class Visitor>
void Simulation::for_each_wall_force(WallKind kind, Visitor&& visit) const {
  const WallContactList& list = wall_contacts_[static_cast<std::size_t>(kind)];
  for (std::size_t r = 0; r < list.bead.size(); ++r)
    if (list.force[r].squaredNorm() != 0.0) visit(static_cast<std::size_t>(list.bead[r]), list.force[r]);
}

template <class Visitor>
void Simulation::for_each_pair_contact(Visitor&& visit) const {
  const PairList& pl = neighbors_.pairs();
  if (pl.output.size() != pl.output_size())
    throw std::logic_error("pair contacts measured after release_pair_results(): step first");
  const auto& x = particles_.position;
  const auto& a = particles_.radius;
  const std::size_t rows = pl.row_count();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::uint32_t k = pl.contact_start[i]; k < pl.contact_end[i]; ++k) {
      const std::uint32_t j = pl.partner[k];
      const Vec3 d = x[i] - x[j];
      const double r = d.norm();
      const double overlap = a[i] + a[j] - r;
      const Vec3& force = pl.output[k].force;
      if (overlap <= 0.0 || force.squaredNorm() == 0.0) continue;
      visit(PairContactView{static_cast<std::uint32_t>(i), j, d / r, overlap, force});
    }
  }
}

}  // namespace siloscope::dem

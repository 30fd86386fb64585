// The DEM engine: spheres in a silo, Hertzian history contacts, velocity-Verlet integration.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "siloscope/dem/contact_law.hpp"
#include "siloscope/dem/contact_batch.hpp"
#include "siloscope/dem/neighbor_list.hpp"
#include "siloscope/dem/particles.hpp"
#include "siloscope/dem/thread_balance.hpp"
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
  // Per bead, the last force of that wall on it and its tangential history there; empty for a
  // disabled wall.
  const std::vector<Vec3>& wall_force_on_particles(WallKind kind) const {
    return wall_force_[static_cast<std::size_t>(kind)];
  }
  const std::vector<Vec3>& wall_shear(WallKind kind) const {
    return wall_shear_[static_cast<std::size_t>(kind)];
  }
  template <class Visitor>
  void for_each_pair_contact(Visitor&& visit) const;

  // The pieces of state() without copying the particles (the run file writes them in place).
  std::vector<NeighborList::SeedContact> pair_history() const;  // contacts with history, by index
  // Calls visit(first, second, shear) for each of pair_history()'s contacts, in its order, with
  // no copy of the list.
  template <class Visitor>
  void for_each_pair_history(Visitor&& visit) const;
  const std::vector<Vec3>& position_at_build() const { return position_at_build_; }
  std::int64_t rebuild_count() const { return static_cast<std::int64_t>(neighbors_.rebuild_count()); }

  SimulationState state() const;
  // Continues from `state`; the walls' friction stays that of this simulation's settings.
  void restore(const SimulationState& state);

 private:
  void rebuild_neighbors();
  // Forces and torques of the current positions; with closing_kick = dt/2 (inside step()) also
  // velocity Verlet's second half kick with them.
  void compute_forces(double closing_kick = 0.0);
  void check_finite() const;

  SimulationSettings settings_;
  KernelIsa kernel_isa_;  // of the pair kernel; every choice gives the same bits
  Particles particles_;
  NeighborList neighbors_;
  std::vector<Vec3> position_at_build_;
  std::array<std::vector<Vec3>, kWallCount> wall_shear_;
  std::array<std::vector<Vec3>, kWallCount> wall_force_;
  // 1 while the bead touched that wall at the last evaluation; 0 means its shear and force there
  // are zero (so a bead that stays off the wall needs no store).
  std::array<std::vector<std::uint8_t>, kWallCount> wall_touching_;
  double time_ = 0.0;
  std::int64_t step_ = 0;
  bool needs_rebuild_ = true;
  bool forces_valid_ = false;
  // Per-thread scratch of the force loop, kept across steps so that a step allocates nothing.
  // A cache line of its own each: a thread writes its batch's count with every contact, and a
  // neighbour's fields on the same line would bounce between the cores.
  struct alignas(64) ForceWorkspace {
    ContactBatch batch;
    std::vector<std::uint32_t> touching_pairs;  // pair index k of each contact in the batch
    std::vector<std::uint32_t> deferred;        // beads whose gather waits for the barrier
  };
  std::vector<ForceWorkspace> workspaces_;
  // Which thread takes which row blocks; moved by measured time, never changes a result.
  ThreadBalance balance_;
  static constexpr std::size_t kRowsPerBlock = 16;  // rows of a force-loop block
};

template <class Visitor>
void Simulation::for_each_pair_history(Visitor&& visit) const {
  const PairList& pl = neighbors_.pairs();
  const std::size_t rows = pl.row_start.empty() ? 0 : pl.row_start.size() - 1;
  for (std::size_t i = 0; i < rows; ++i)
    for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k)
      if (pl.shear[k].squaredNorm() != 0.0) visit(static_cast<std::uint32_t>(i), pl.partner[k], pl.shear[k]);
}

template <class Visitor>
void Simulation::for_each_pair_contact(Visitor&& visit) const {
  const PairList& pl = neighbors_.pairs();
  const auto& x = particles_.position;
  const auto& a = particles_.radius;
  const std::size_t rows = pl.row_start.empty() ? 0 : pl.row_start.size() - 1;
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::uint32_t k = pl.row_start[i]; k < pl.row_start[i + 1]; ++k) {
      const std::uint32_t j = pl.partner[k];
      const Vec3 d = x[i] - x[j];
      const double r = d.norm();
      const double overlap = a[i] + a[j] - r;
      if (overlap <= 0.0 || pl.output[k].force.squaredNorm() == 0.0) continue;
      visit(PairContactView{static_cast<std::uint32_t>(i), j, d / r, overlap, pl.output[k].force});
    }
  }
}

}  // namespace siloscope::dem

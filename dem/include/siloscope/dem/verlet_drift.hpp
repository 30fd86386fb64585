// Velocity Verlet's opening half kick and drift of one bead, with the forces of the last
// evaluation: v += (dt/2) F/m, w += (dt/2) T/I, x += dt v (docs/physics.md, Integration). It also
// notes the bead's speed and, when its extent asks for it, its displacement since the neighbour
// build: their largest values decide the lists' renewal. Simulation::step runs it as a pass over
// all beads; Simulation::run runs it inside the force loop, for the next step, right after a
// bead's closing kick, while the bead is in cache. Both give it the same values in the same
// order: the same bits.
#pragma once

#include <algorithm>
#include <cstddef>

#include "siloscope/dem/simd.hpp"

namespace siloscope::dem::detail {

// The largest squared speed (of the drift's velocities) and squared displacement since the
// neighbour build over the beads drifted; the displacement only when asked for (`measured`).
struct DriftExtent {
  double speed_sq = 0.0;
  double displacement_sq = 0.0;
  bool measured = false;

  void include(const DriftExtent& other) {
    speed_sq = std::max(speed_sq, other.speed_sq);
    displacement_sq = std::max(displacement_sq, other.displacement_sq);
  }
};

template <class PerMass, class PerInertia>
SILOSCOPE_HOT_INLINE void open_and_drift(std::size_t i, Vec3& x, Vec3& v, Vec3& w, const Vec3& f,
                                         const Vec3& t, const Vec3& x_build, double half, double dt,
                                         const PerMass& inverse_mass,
                                         const PerInertia& inverse_inertia, DriftExtent& extent) {
  v += half * inverse_mass(i) * f;
  w += half * inverse_inertia(i) * t;
  x += dt * v;
  extent.speed_sq = std::max(extent.speed_sq, v.squaredNorm());
  if (extent.measured)
    extent.displacement_sq = std::max(extent.displacement_sq, (x - x_build).squaredNorm());
}

}  // namespace siloscope::dem::detail

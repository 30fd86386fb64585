// The beads' radii and masses as the force loop and the kicks read them: per bead, or, when all
// beads are equal (EqualBeads, the paper's monodisperse packings), one shared value with the
// per-bead bits and no load or division per bead. with_bead_sizes is the one place that chooses;
// everything downstream is compiled for the choice.
#pragma once

#include <cstddef>
#include <optional>

#include "siloscope/dem/contact_batch.hpp"
#include "siloscope/dem/particles.hpp"

namespace siloscope::dem {

struct PerBeadSizes {
  const double* radius_of;
  const double* mass_of;

  double radius(std::size_t i) const { return radius_of[i]; }
  double mass(std::size_t i) const { return mass_of[i]; }
  // s / m_i and s / I_i as functions of i (I_i as Particles::inertia forms it).
  auto per_mass(double s) const {
    return [s, m = mass_of](std::size_t i) { return s / m[i]; };
  }
  auto per_inertia(double s) const {
    return
        [s, m = mass_of, a = radius_of](std::size_t i) { return s / (0.4 * m[i] * a[i] * a[i]); };
  }
  // The batch gets no sizes of its own to share.
  const EqualBeads* equal() const { return nullptr; }
  // Row i's sizes, held in registers while its contacts go into the batch.
  struct Row {
    double a_i, m_i;
    const double* radius_of;
    const double* mass_of;
    void add(ContactBatch& batch, const Vec3& separation, const Vec3& velocity, const Vec3& w_i,
             const Vec3& w_j, std::uint32_t j) const {
      batch.add(separation, velocity, w_i, w_j, a_i, radius_of[j], m_i, mass_of[j]);
    }
  };
  Row row(std::size_t i) const { return {radius_of[i], mass_of[i], radius_of, mass_of}; }
};

struct EqualBeadSizes {
  EqualBeads beads;

  double radius(std::size_t) const { return beads.radius; }
  double mass(std::size_t) const { return beads.mass; }
  auto per_mass(double s) const {
    return [q = s / beads.mass](std::size_t) { return q; };
  }
  auto per_inertia(double s) const {
    return [q = s / beads.inertia()](std::size_t) { return q; };
  }
  const EqualBeads* equal() const { return &beads; }
  struct Row {
    void add(ContactBatch& batch, const Vec3& separation, const Vec3& velocity, const Vec3& w_i,
             const Vec3& w_j, std::uint32_t) const {
      batch.add_equal(separation, velocity, w_i, w_j);
    }
  };
  Row row(std::size_t) const { return {}; }
};

// Calls use(sizes) with EqualBeadSizes when `equal` holds, else with the particles' PerBeadSizes.
template <class Use>
decltype(auto) with_bead_sizes(const std::optional<EqualBeads>& equal, const Particles& p,
                               Use&& use) {
  if (equal) return use(EqualBeadSizes{*equal});
  return use(PerBeadSizes{p.radius.data(), p.mass.data()});
}

}  // namespace siloscope::dem

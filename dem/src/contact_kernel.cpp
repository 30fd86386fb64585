// The lane kernel of contact_batch.hpp. CMake compiles this file once per instruction set, with
// SILOSCOPE_KERNEL_FUNCTION naming the entry point and -ffp-contract=off, so that every build
// rounds as the scalar law does. Everything here is inlined into the entry point (flatten): no
// out-of-line helper compiled for a wider instruction set can be shared with the others.
#include <experimental/simd>

#include "siloscope/dem/contact_batch.hpp"

#ifndef SILOSCOPE_KERNEL_FUNCTION
#error "SILOSCOPE_KERNEL_FUNCTION must name the entry point"
#endif

namespace siloscope::dem::detail {

namespace {
namespace stdx = std::experimental;
using Lane = stdx::native_simd<double>;
static_assert(kContactBlock % Lane::size() == 0);
}  // namespace

[[gnu::flatten]] void SILOSCOPE_KERNEL_FUNCTION(const ContactParameters& law, double dt,
                                                double* values, double* shear, std::size_t count,
                                                const EqualBeads* equal) {
  // `at` is the first of Lane::size() contacts of one block (Lane::size() divides kContactBlock):
  // field f of them is one vector at at + f kContactBlock, aligned (the blocks start on cache
  // lines, and a vector starts at a multiple of its width within its block). Their histories are
  // laid out alike (shear_offset), from `shear` on.
  const auto load = [](std::size_t f, const double* at) {
    return Lane(at + f * kContactBlock, stdx::vector_aligned);
  };
  const auto load3 = [&](std::size_t f, const double* at) {
    return Triple<Lane>{load(f, at), load(f + 1, at), load(f + 2, at)};
  };
  const auto store = [](std::size_t f, double* at, const Lane& value) {
    value.copy_to(at + f * kContactBlock, stdx::vector_aligned);
  };
  const auto store3 = [&](std::size_t f, double* at, const Triple<Lane>& value) {
    store(f, at, value.x);
    store(f + 1, at, value.y);
    store(f + 2, at, value.z);
  };
  struct Sizes {
    Lane a_i, a_j, effective_mass;
  };
  // `sizes(at)` gives the radii and effective mass of the vector at `at`: loaded, or for equal beads
  // the same lanes every time (m m / (m + m) rounds as m_i m_j / (m_i + m_j) does for equal ones).
  const auto evaluate_all = [&](auto&& sizes) {
    for (std::size_t q = 0; q < count; q += Lane::size()) {
      double* const at = values + contact_offset(q);
      double* const history = shear + shear_offset(q);
      const Triple<Lane> d = load3(kSeparation, at);
      const Lane r_sq = dot(d, d);
      const Lane r = sqrt(r_sq);
      const auto [a_i, a_j, effective_mass] = sizes(at);
      const Lane contact = a_i + a_j;
      // An open pair (the force loop's test, |x_i - x_j|^2 < (a_i + a_j)^2, fails) gets zeros:
      // no force, and its history deleted.
      const auto touching = r_sq < contact * contact;
      const auto or_zero = [&](const Triple<Lane>& value) {
        const Lane zero(0.0);
        return Triple<Lane>{choose(touching, value.x, zero), choose(touching, value.y, zero),
                            choose(touching, value.z, zero)};
      };
      const Lane overlap = contact - r;
      // d = a_i + a_j: the mean diameter, d for equal beads.
      const SpherePartner<Lane> partner{a_j, load3(kSpinPartner, at), contact, effective_mass};
      const SphereContact<Lane> cs = contact_on_sphere(law, partner, a_i, load3(kSpinRow, at), overlap, d / r,
                                                       load3(kVelocity, at), load3(0, history), dt);
      store3(0, history, or_zero(cs.law.shear));
      store3(kForce, at, or_zero(cs.force));
      // On j: -(a_j - h) n x F_t, h = delta/2, formed from the positions as (a_j - h)/r (x_i - x_j) x F
      // (n x F = n x F_t).
      store3(kTorquePartner, at, or_zero((lever_arm(a_j, overlap) / r) * cross(d, cs.force)));
      store3(kTorqueArmRow, at, or_zero(-cs.torque));
    }
  };
  if (equal) {
    const Lane a(equal->radius), m(equal->mass);
    const Sizes same{a, a, m * m / (m + m)};
    evaluate_all([&](const double*) { return same; });
  } else {
    evaluate_all([&](const double* at) {
      const Lane m_i = load(kMassRow, at), m_j = load(kMassPartner, at);
      return Sizes{load(kRadiusRow, at), load(kRadiusPartner, at), m_i * m_j / (m_i + m_j)};
    });
  }
}

}  // namespace siloscope::dem::detail

// The Hertzian history-dependent contact law of the paper (eqs. 3-5, physics.md): a stateless
// kernel of overlap, normal, relative velocity and tangential history.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace siloscope::dem {

using Vec3 = Eigen::Vector3d;

// The kernel runs once per contact per step inside the force loop; GCC otherwise keeps it out of
// line (a call, and an 80-byte result through memory, per contact: measured, bench/README.md).
#if defined(__GNUC__)
#define SILOSCOPE_HOT_INLINE [[gnu::always_inline]] inline
#else
#define SILOSCOPE_HOT_INLINE inline
#endif

// Material constants of one kind of contact (particle-particle, or particle-wall with that wall's
// friction). Units: k in m g/d, gamma in 1/tau, all per physics.md.
struct ContactParameters {
  double k_n = 2e5;
  double k_t = 2.0 / 7.0 * 2e5;
  double gamma_n = 50.0;
  double gamma_t = 0.0;
  double mu = 0.5;
};

// Lever arm from a sphere's centre to the contact point, taken in the middle of the overlap, so
// that the two arms of a pair add up to the centre distance. With the arm a_i of physics.md the
// pair's torques would not balance the moment of its forces: angular momentum would drift by
// (delta/d) of the tangential impulse at every contact. The difference is O(delta/d) ~ 1e-3.
inline double lever_arm(double radius, double overlap) { return radius - 0.5 * overlap; }

// Everything the law needs about one contact at this instant.
struct ContactState {
  double overlap = 0.0;       // delta > 0
  Vec3 normal{0, 0, 1};       // unit vector from j (or the wall) towards i
  Vec3 relative_velocity{0, 0, 0};  // v_ij at the contact point, eq. of physics.md
  double hertz_diameter = 1.0;      // the d in sqrt(delta/d)
  double effective_mass = 0.5;      // m_i m_j / (m_i + m_j); m_i for a wall
};

struct ContactForce {
  Vec3 normal_force;      // on i
  Vec3 tangential_force;  // on i
  Vec3 shear;             // updated elastic shear displacement Delta s_t
  bool sliding = false;   // Coulomb cap was active
};

// Rotates the stored shear displacement into the plane normal to `normal`, keeping its length
// (the contact frame turns with the pair; physics.md "kept in the current tangent plane").
SILOSCOPE_HOT_INLINE Vec3 rotate_into_tangent_plane(const Vec3& shear, const Vec3& normal) {
  const double length_sq = shear.squaredNorm();
  if (length_sq == 0.0) return shear;
  Vec3 projected = shear - shear.dot(normal) * normal;
  const double projected_sq = projected.squaredNorm();
  if (projected_sq == 0.0) return Vec3::Zero();
  return projected * std::sqrt(length_sq / projected_sq);
}

// Paper eqs. 4-5 with the Coulomb cap. `shear` is the history from the previous step; the result
// carries the history to store. dt is the step over which v_t accumulates into the history.
SILOSCOPE_HOT_INLINE ContactForce hertz_history_force(const ContactParameters& p, const ContactState& c,
                                        const Vec3& shear, double dt) {
  const Vec3& n = c.normal;
  const double vn = c.relative_velocity.dot(n);
  const Vec3 v_t = c.relative_velocity - vn * n;
  const double hertz = std::sqrt(c.overlap / c.hertz_diameter);  // f(delta/d) = sqrt(delta/d)

  ContactForce out;
  out.shear = rotate_into_tangent_plane(shear, n) + v_t * dt;
  // eq. 4: F_n = sqrt(delta/d) (k_n delta n - m_eff gamma_n v_n), all along n
  const double fn = hertz * (p.k_n * c.overlap - c.effective_mass * p.gamma_n * vn);
  out.normal_force = fn * n;
  // eq. 5: F_t = sqrt(delta/d) (-k_t Delta s_t - m_eff gamma_t v_t)
  out.tangential_force = -hertz * (p.k_t * out.shear + c.effective_mass * p.gamma_t * v_t);

  const double ft_sq = out.tangential_force.squaredNorm();
  const double cap = p.mu * std::abs(fn);
  if (ft_sq > cap * cap) {
    // Coulomb: scale F_t onto the cone and reset the history so that spring and dashpot together
    // give the capped force (Luding 2008; LAMMPS gran/*/history). physics.md asks for the spring
    // alone to give it; with gamma_t > 0 that resets |Delta s_t| upwards whenever the dashpot
    // dominates, creating elastic energy from nothing (the frictional-collision test gains 14% of
    // the kinetic energy that way). The derivation wins: see README, "Contact law".
    out.tangential_force *= cap / std::sqrt(ft_sq);
    const double spring = hertz * p.k_t;
    if (spring > 0.0) {
      const Vec3 dashpot = -hertz * c.effective_mass * p.gamma_t * v_t;
      out.shear = -(out.tangential_force - dashpot) / spring;
    } else {
      out.shear.setZero();
    }
    out.sliding = true;
  }
  return out;
}

// Elastic energy stored in the normal Hertzian spring: integral of sqrt(x/d) k_n x dx from 0 to
// delta = (2/5) k_n delta^{5/2} / sqrt(d). Used by the energy tests.
inline double hertz_normal_energy(const ContactParameters& p, double overlap, double d) {
  return 0.4 * p.k_n * overlap * overlap * std::sqrt(overlap / d);
}

// Duration of a head-on collision for the *linear* spring-dashpot with the same k_n, gamma_n
// (physics.md "checks on scales"): pi / sqrt(k_n/m_eff - (gamma_n/2)^2). Returns +inf when
// overdamped. The time step is judged against this.
inline double linear_contact_time(const ContactParameters& p, double effective_mass) {
  const double omega_sq = p.k_n / effective_mass - 0.25 * p.gamma_n * p.gamma_n;
  return omega_sq > 0.0 ? M_PI / std::sqrt(omega_sq) : INFINITY;
}

}  // namespace siloscope::dem

// The Hertzian history-dependent contact law of the paper (eqs. 3-5, docs/physics.md): a stateless
// kernel of overlap, normal, relative velocity and tangential history,
//   F = F_n + F_t                                               (eq. 3)
//   F_n = sqrt(delta/d) (k_n delta n - m_eff gamma_n v_n)        (eq. 4)
//   F_t = sqrt(delta/d) (-k_t Delta s_t - m_eff gamma_t v_t)     (eq. 5)
// with |F_t| capped at mu |F_n| (Coulomb). It is written once for one contact or one contact per
// SIMD lane (simd.hpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "siloscope/dem/simd.hpp"

namespace siloscope::dem {

// Material constants of one kind of contact (particle-particle, or particle-wall with that wall's
// friction). Units: k in m g/d, gamma in 1/tau, all per docs/physics.md.
struct ContactParameters {
  double k_n = 2e5;
  double k_t = 2.0 / 7.0 * 2e5;
  double gamma_n = 50.0;
  double gamma_t = 0.0;
  double mu = 0.5;
};

// Lever arm from a sphere's centre to the contact point, taken in the middle of the overlap, so
// that the two arms of a pair add up to the centre distance. With the arm a_i of docs/physics.md the
// pair's torques would not balance the moment of its forces: angular momentum would drift by
// (delta/d) of the tangential impulse at every contact. The difference is O(delta/d) ~ 1e-3.
template <class Real>
SILOSCOPE_HOT_INLINE Real lever_arm(const Real& radius, const Real& overlap) {
  return radius - Real(0.5) * overlap;
}

// Everything the law needs about one contact at this instant.
struct ContactState {
  double overlap = 0.0;       // delta > 0
  Vec3 normal{0, 0, 1};       // unit vector from j (or the wall) towards i
  Vec3 relative_velocity{0, 0, 0};  // v_ij at the contact point, eq. of docs/physics.md
  double hertz_diameter = 1.0;      // the d in sqrt(delta/d)
  double effective_mass = 0.5;      // m_i m_j / (m_i + m_j); m_i for a wall
};

struct ContactForce {
  Vec3 normal_force;      // on i
  Vec3 tangential_force;  // on i
  Vec3 shear;             // updated elastic shear displacement Delta s_t
  bool sliding = false;   // Coulomb cap was active
};

// One contact per lane: what the law needs at this instant (see ContactState) ...
template <class Real>
struct ContactLanes {
  Real overlap;
  Triple<Real> normal;
  Triple<Real> relative_velocity;
  Real hertz_diameter;
  Real effective_mass;
};
// ... and what it returns (see ContactForce).
template <class Real>
struct ContactForceLanes {
  Triple<Real> normal_force;
  Triple<Real> tangential_force;
  Triple<Real> shear;
  decltype(Real{} > Real{}) sliding;
};

// Rotates the stored shear displacement into the plane normal to `normal`, keeping its length
// (the contact frame turns with the pair; docs/physics.md "kept in the current tangent plane"). A shear
// with no component in the plane (or none at all) becomes zero.
template <class Real>
SILOSCOPE_HOT_INLINE Triple<Real> rotate_into_tangent_plane(const Triple<Real>& shear,
                                                            const Triple<Real>& normal) {
  using std::sqrt;
  const Real length_sq = dot(shear, shear);
  const Triple<Real> projected = shear - dot(shear, normal) * normal;
  const Real projected_sq = dot(projected, projected);
  const auto in_plane = projected_sq > Real(0.0);
  const Real scale = choose(in_plane, Real(sqrt(length_sq / choose(in_plane, projected_sq, Real(1.0)))),
                            Real(0.0));
  return scale * projected;
}

// Paper eqs. 4-5 with the Coulomb cap, for one contact per lane. `shear` is the history from the
// previous step; the result carries the history to store. dt is the step over which v_t
// accumulates into the history.
template <class Real>
SILOSCOPE_HOT_INLINE ContactForceLanes<Real> hertz_history_force(const ContactParameters& p,
                                                                 const ContactLanes<Real>& c,
                                                                 const Triple<Real>& shear,
                                                                 double dt) {
  using std::abs;
  using std::sqrt;
  const Triple<Real>& n = c.normal;
  const Real vn = dot(c.relative_velocity, n);
  const Triple<Real> v_t = c.relative_velocity - vn * n;
  const Real hertz = sqrt(c.overlap / c.hertz_diameter);  // f(delta/d) = sqrt(delta/d)

  ContactForceLanes<Real> out;
  out.shear = rotate_into_tangent_plane(shear, n) + Real(dt) * v_t;
  // eq. 4: F_n = sqrt(delta/d) (k_n delta n - m_eff gamma_n v_n), all along n
  const Real fn = hertz * (Real(p.k_n) * c.overlap - c.effective_mass * Real(p.gamma_n) * vn);
  out.normal_force = fn * n;
  // eq. 5: F_t = sqrt(delta/d) (-k_t Delta s_t - m_eff gamma_t v_t)
  const Triple<Real> dashpot = (c.effective_mass * Real(p.gamma_t)) * v_t;
  out.tangential_force = -hertz * (Real(p.k_t) * out.shear + dashpot);

  const Real ft_sq = dot(out.tangential_force, out.tangential_force);
  const Real cap = Real(p.mu) * abs(fn);
  out.sliding = ft_sq > cap * cap;
  if (any_lane(out.sliding)) {
    // Coulomb: scale F_t onto the cone and reset the history so that spring and dashpot together
    // give the capped force (Luding 2008; LAMMPS gran/*/history; docs/physics.md, Contact law).
    // Letting the spring alone give it would, with gamma_t > 0, reset |Delta s_t| upwards whenever
    // the dashpot dominates, creating elastic energy from nothing (the frictional-collision test
    // gains 14% of the kinetic energy that way).
    const Real scale = cap / sqrt(choose(out.sliding, ft_sq, Real(1.0)));
    const Triple<Real> capped = scale * out.tangential_force;
    const Real spring = hertz * Real(p.k_t);
    const auto elastic = spring > Real(0.0);
    const Triple<Real> reset = (capped - -hertz * dashpot) / choose(elastic, spring, Real(1.0));
    const Real keep = choose(elastic, Real(1.0), Real(0.0));
    out.tangential_force = {choose(out.sliding, capped.x, out.tangential_force.x),
                            choose(out.sliding, capped.y, out.tangential_force.y),
                            choose(out.sliding, capped.z, out.tangential_force.z)};
    out.shear = {choose(out.sliding, -(keep * reset.x), out.shear.x),
                 choose(out.sliding, -(keep * reset.y), out.shear.y),
                 choose(out.sliding, -(keep * reset.z), out.shear.z)};
  }
  return out;
}

// The same for one contact given with Eigen vectors (walls, tests, tools).
SILOSCOPE_HOT_INLINE Vec3 rotate_into_tangent_plane(const Vec3& shear, const Vec3& normal) {
  return vec3(rotate_into_tangent_plane(triple(shear), triple(normal)));
}
SILOSCOPE_HOT_INLINE ContactForce hertz_history_force(const ContactParameters& p,
                                                      const ContactState& c, const Vec3& shear,
                                                      double dt) {
  const ContactLanes<double> lanes{c.overlap, triple(c.normal), triple(c.relative_velocity),
                                   c.hertz_diameter, c.effective_mass};
  const ContactForceLanes<double> f = hertz_history_force(p, lanes, triple(shear), dt);
  return {vec3(f.normal_force), vec3(f.tangential_force), vec3(f.shear), f.sliding};
}

// ---- One contact of sphere i, from its geometry to its torques.
// The partner j is another sphere or a wall, a body of infinite mass and no spin (docs/physics.md,
// Walls). Given the overlap delta, the normal n (from j to i) and v_i - v_j, the contact point is
// mid-overlap (lever_arm), the relative velocity there adds the spins' part, the law gives F_n
// and F_t (eqs. 3-5), and the torque on i is -(a_i - delta/2) n x F_t. A partner kind gives its
// hertz diameter d and effective mass, and forms the two spin sums in an order of rounding of its
// own (so that the results of either kind keep their bits): the spins' velocity at the contact
// point and the torque on i.
template <class Real>
struct SphereContact {
  ContactForceLanes<Real> law;
  Triple<Real> force;   // F_n + F_t on i
  Triple<Real> torque;  // on i, about its centre
};

template <class Real, class Partner>
SILOSCOPE_HOT_INLINE SphereContact<Real> contact_on_sphere(const ContactParameters& p,
                                                           const Partner& j, const Real& a_i,
                                                           const Triple<Real>& w_i,
                                                           const Real& overlap,
                                                           const Triple<Real>& normal,
                                                           const Triple<Real>& velocity,
                                                           const Triple<Real>& shear, double dt) {
  const Real arm = lever_arm(a_i, overlap);
  ContactLanes<Real> c;
  c.normal = normal;
  c.overlap = overlap;
  c.relative_velocity = velocity - j.spin_velocity(arm, w_i, normal, overlap);
  c.hertz_diameter = j.hertz_diameter;
  c.effective_mass = j.effective_mass;
  SphereContact<Real> out;
  out.law = hertz_history_force(p, c, shear, dt);
  out.force = out.law.normal_force + out.law.tangential_force;
  out.torque = j.torque_on_sphere(arm, normal, out.law.tangential_force);
  return out;
}

// Partner j another sphere, radius a_j and spin w_j: d = a_i + a_j (the mean diameter), m_eff =
// m_i m_j / (m_i + m_j).
template <class Real>
struct SpherePartner {
  Real radius;
  Triple<Real> spin;
  Real hertz_diameter;
  Real effective_mass;
  // ((a_i - delta/2) w_i + (a_j - delta/2) w_j) x n
  SILOSCOPE_HOT_INLINE Triple<Real> spin_velocity(const Real& arm_i, const Triple<Real>& w_i,
                                                  const Triple<Real>& n, const Real& overlap) const {
    return cross(arm_i * w_i + lever_arm(radius, overlap) * spin, n);
  }
  // -((a_i - delta/2) (n x F_t))
  SILOSCOPE_HOT_INLINE Triple<Real> torque_on_sphere(const Real& arm_i, const Triple<Real>& n,
                                                     const Triple<Real>& f_t) const {
    return -(arm_i * cross(n, f_t));
  }
};

// Partner j a wall: infinite mass and no spin, so m_eff = m_i; d = 2 a_i.
struct WallPartner {
  double hertz_diameter;
  double effective_mass;
  // (a_i - delta/2) (w_i x n)
  Triple<double> spin_velocity(double arm_i, const Triple<double>& w_i, const Triple<double>& n,
                               double) const {
    return arm_i * cross(w_i, n);
  }
  // (-(a_i - delta/2) n) x F_t
  Triple<double> torque_on_sphere(double arm_i, const Triple<double>& n,
                                  const Triple<double>& f_t) const {
    return cross(-arm_i * n, f_t);
  }
};

// Elastic energy stored in the normal Hertzian spring: integral of sqrt(x/d) k_n x dx from 0 to
// delta = (2/5) k_n delta^{5/2} / sqrt(d). Used by the energy tests.
inline double hertz_normal_energy(const ContactParameters& p, double overlap, double d) {
  return 0.4 * p.k_n * overlap * overlap * std::sqrt(overlap / d);
}

// Duration of a head-on collision for the *linear* spring-dashpot with the same k_n, gamma_n
// (docs/physics.md "checks on scales"): pi / sqrt(k_n/m_eff - (gamma_n/2)^2). Returns +inf when
// overdamped. The time step is judged against this.
inline double linear_contact_time(const ContactParameters& p, double effective_mass) {
  const double omega_sq = p.k_n / effective_mass - 0.25 * p.gamma_n * p.gamma_n;
  return omega_sq > 0.0 ? M_PI / std::sqrt(omega_sq) : INFINITY;
}

}  // namespace siloscope::dem

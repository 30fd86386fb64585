// What the contact law needs to run on one contact (double) or on one contact per SIMD lane
// (std::experimental::native_simd<double>) with the same code and the same bits: 3-vectors as
// structures of lanes, element-wise arithmetic, and lane selection.
#pragma once

#include <Eigen/Core>

namespace siloscope::dem {

using Vec3 = Eigen::Vector3d;

// The kernel runs once per contact per step inside the force loop; GCC otherwise keeps it out of
// line (a call, and an 80-byte result through memory, per contact: measured, bench/README.md).
#if defined(__GNUC__)
#define SILOSCOPE_HOT_INLINE [[gnu::always_inline]] inline
#define SILOSCOPE_HOT_LAMBDA __attribute__((always_inline))
#else
#define SILOSCOPE_HOT_INLINE inline
#define SILOSCOPE_HOT_LAMBDA
#endif

// The contact law (contact_law.hpp) is written once, for a number type `Real` that is either
// `double` (one contact) or a SIMD vector of doubles such as std::experimental::native_simd<double>
// (one contact per lane, the force loop's batches). Every operation is element-wise, so a lane gets
// the same bits as the scalar evaluation of its contact. Triple<Real> holds the x, y, z components
// of one 3-vector per lane (structure of arrays: Eigen's fixed 3-vectors have no lane layout).
template <class Real>
struct Triple {
  Real x, y, z;
};
template <class Real>
SILOSCOPE_HOT_INLINE Triple<Real> operator+(const Triple<Real>& a, const Triple<Real>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class Real>
SILOSCOPE_HOT_INLINE Triple<Real> operator-(const Triple<Real>& a, const Triple<Real>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class Real>
SILOSCOPE_HOT_INLINE Triple<Real> operator-(const Triple<Real>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class Real>
SILOSCOPE_HOT_INLINE Triple<Real> operator*(const Real& s, const Triple<Real>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class Real>
SILOSCOPE_HOT_INLINE Triple<Real> operator/(const Triple<Real>& a, const Real& s) {
  return {a.x / s, a.y / s, a.z / s};
}
// Same association as Eigen's dot, squaredNorm and cross on Vector3d: (x + y) + z.
template <class Real>
SILOSCOPE_HOT_INLINE Real dot(const Triple<Real>& a, const Triple<Real>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class Real>
SILOSCOPE_HOT_INLINE Triple<Real> cross(const Triple<Real>& a, const Triple<Real>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Triple<double> triple(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 vec3(const Triple<double>& t) { return {t.x, t.y, t.z}; }

// Lane selection: `choose(m, a, b)` is a where m holds, else b; `any_lane(m)` whether m holds
// anywhere. For SIMD masks these go through the mask type's own where/any_of (found by ADL).
inline double choose(bool m, double a, double b) { return m ? a : b; }
template <class Mask, class Real>
SILOSCOPE_HOT_INLINE Real choose(const Mask& m, const Real& a, Real b) {
  where(m, b) = a;
  return b;
}
inline bool any_lane(bool m) { return m; }
template <class Mask>
SILOSCOPE_HOT_INLINE bool any_lane(const Mask& m) {
  return any_of(m);
}

}  // namespace siloscope::dem

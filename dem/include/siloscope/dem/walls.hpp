// The silo's boundaries: a flat floor, the inside of a vertical cylinder and an optional lid,
// each a rigid body of infinite mass with its own friction and velocity.
#pragma once

#include <array>
#include <cmath>
#include <string_view>

#include "siloscope/dem/contact_law.hpp"

namespace siloscope::dem {

enum class WallKind { kFloor = 0, kCylinder = 1, kLid = 2 };
inline constexpr std::size_t kWallCount = 3;
inline constexpr std::array<std::string_view, kWallCount> kWallNames = {"floor", "cylinder", "lid"};

struct Wall {
  WallKind kind = WallKind::kFloor;
  bool enabled = true;
  // Floor and lid: the height z of the plane; cylinder: its radius R (axis x = y = 0).
  double position = 0.0;
  // Velocity of the wall's material. A plane moving along z moves its surface; the infinite
  // cylinder sliding along its axis keeps its geometry, only its surface velocity changes.
  Vec3 velocity{0, 0, 0};
  double mu = 0.5;  // particle-wall friction mu_w

  // Gap between a sphere's centre and the wall surface, and the unit normal from the wall into
  // the granular domain.
  struct Surface {
    double gap;
    Vec3 normal;
  };
  // True when a sphere of `radius` at x surely does not touch (surface(x).gap >= radius), found
  // without the cylinder's square root; false means "compute surface(x)". The cylinder's margin
  // of 1e-12 keeps the answer exact despite rounding in the squares.
  bool clearly_apart(const Vec3& x, double radius) const {
    if (kind != WallKind::kCylinder) return surface(x).gap >= radius;
    const double inner = position - radius;
    return inner > 0.0 && x.x() * x.x() + x.y() * x.y() < inner * inner * (1.0 - 1e-12);
  }
  Surface surface(const Vec3& x) const {
    switch (kind) {
      case WallKind::kFloor:
        return {x.z() - position, Vec3(0, 0, 1)};
      case WallKind::kLid:
        return {position - x.z(), Vec3(0, 0, -1)};
      case WallKind::kCylinder:
      default: {
        const double rho = std::sqrt(x.x() * x.x() + x.y() * x.y());  // hypot's care is not needed here
        // On the axis any direction will do: the bead is then far from the wall anyway.
        const Vec3 normal = rho > 0.0 ? Vec3(-x.x() / rho, -x.y() / rho, 0.0) : Vec3(1, 0, 0);
        return {position - rho, normal};
      }
    }
  }
};

// What a wall has received from the grains: force and torque about the origin.
struct WallLoad {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};

}  // namespace siloscope::dem

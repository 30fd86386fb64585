// Per-particle state stored as a structure of arrays, so the hot loops stream one field at a time.
#pragma once

#include <cstdint>
#include <vector>

#include "siloscope/dem/contact_law.hpp"

namespace siloscope::dem {

struct Particles {
  std::vector<Vec3> position;
  std::vector<Vec3> velocity;
  std::vector<Vec3> angular_velocity;
  std::vector<Vec3> force;
  std::vector<Vec3> torque;
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<std::int64_t> id;  // stable label; the array order changes on spatial sorting

  std::size_t size() const { return position.size(); }

  void add(const Vec3& x, const Vec3& v, double r, double m, std::int64_t label) {
    position.push_back(x);
    velocity.push_back(v);
    angular_velocity.push_back(Vec3::Zero());
    force.push_back(Vec3::Zero());
    torque.push_back(Vec3::Zero());
    radius.push_back(r);
    mass.push_back(m);
    id.push_back(label);
  }

  // Moment of inertia of a solid sphere, 2/5 m a^2.
  double inertia(std::size_t i) const { return 0.4 * mass[i] * radius[i] * radius[i]; }
};

// Applies `new_to_old` (entry k names the old index that moves to k) to every array.
template <class T>
void permute(std::vector<T>& values, const std::vector<std::uint32_t>& new_to_old) {
  std::vector<T> out(values.size());
  const std::size_t n = new_to_old.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) out[k] = values[new_to_old[k]];
  values.swap(out);
}

inline void permute(Particles& p, const std::vector<std::uint32_t>& new_to_old) {
  permute(p.position, new_to_old);
  permute(p.velocity, new_to_old);
  permute(p.angular_velocity, new_to_old);
  permute(p.force, new_to_old);
  permute(p.torque, new_to_old);
  permute(p.radius, new_to_old);
  permute(p.mass, new_to_old);
  permute(p.id, new_to_old);
}

}  // namespace siloscope::dem

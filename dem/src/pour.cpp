// Random sequential insertion of batches into the pouring region.
#include "siloscope/dem/pour.hpp"

#include <cmath>
#include <sstream>
#include <unordered_map>

#include "siloscope/dem/column_analysis.hpp"

namespace siloscope::dem {

Pourer::Pourer(const Scenario& scenario)
    : scenario_(scenario), rng_(scenario.seed), target_(scenario.particle_count) {
  const double a = 0.5 * scenario.diameter;
  // Centres stay a radius (plus a hair) inside the cylinder and within the region's height.
  region_radius_ = scenario.silo_radius - a - 1e-3 * scenario.diameter;
  // The batch fills the region pi (R - a)^2 (z_top - z_bottom) at pour.volume_fraction.
  const double volume = M_PI * std::pow(scenario.silo_radius - a, 2) *
                        (scenario.pour_z_top - scenario.pour_z_bottom);
  const double bead = bead_volume(scenario.diameter);
  batch_capacity_ = static_cast<std::int64_t>(scenario.pour_volume_fraction * volume / bead + 1e-9);
  if (batch_capacity_ < 1) {
    throw ScenarioError("pour region (pour.z_bottom to pour.z_top, radius silo.radius) holds no "
                        "bead at pour.volume_fraction; enlarge the region");
  }
  batch_size_ = batch_capacity_;
  if (scenario.pour_batch_size > 0) {
    if (scenario.pour_batch_size > batch_capacity_)
      throw ScenarioError("pour.batch_size = " + std::to_string(scenario.pour_batch_size) +
                          " exceeds the " + std::to_string(batch_capacity_) +
                          " beads the region holds at pour.volume_fraction; raise pour.z_top");
    batch_size_ = scenario.pour_batch_size;
  }
}

std::string Pourer::rng_state() const {
  std::ostringstream out;
  out << rng_;
  return out.str();
}

void Pourer::restore(std::int64_t inserted, const std::string& rng_state) {
  inserted_ = inserted;
  std::istringstream in(rng_state);
  in >> rng_;
  if (!in) throw ScenarioError("checkpoint: the pouring random state cannot be read");
}

bool Pourer::region_clear(const Simulation& sim) const {
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.position[i].z() + p.radius[i] > scenario_.pour_z_bottom) return false;
  return true;
}

std::int64_t Pourer::insert_batch(Simulation& sim) {
  const std::int64_t count = std::min(batch_size_, target_ - inserted_);
  if (count <= 0) return 0;
  const double d = scenario_.diameter;
  const double a = 0.5 * d;
  const double z_lo = scenario_.pour_z_bottom + a;
  const double z_hi = scenario_.pour_z_top - a;
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  // Hash grid of cell size d over the batch: a new bead only needs the 27 cells around it.
  auto key = [&](const Vec3& x) {
    const auto c = [&](double v) { return static_cast<std::int64_t>(std::floor(v / d)) + (1 << 20); };
    return (c(x.x()) << 42) ^ (c(x.y()) << 21) ^ c(x.z());
  };
  std::unordered_multimap<std::int64_t, Vec3> placed;
  placed.reserve(static_cast<std::size_t>(count) * 2);
  const Vec3 velocity(0, 0, -scenario_.pour_velocity);

  for (std::int64_t n = 0; n < count; ++n) {
    bool ok = false;
    for (int attempt = 0; attempt < scenario_.pour_max_attempts && !ok; ++attempt) {
      const double rho = region_radius_ * std::sqrt(unit(rng_));
      const double phi = 2.0 * M_PI * unit(rng_);
      const Vec3 x(rho * std::cos(phi), rho * std::sin(phi), z_lo + (z_hi - z_lo) * unit(rng_));
      ok = true;
      for (int dx = -1; dx <= 1 && ok; ++dx)
        for (int dy = -1; dy <= 1 && ok; ++dy)
          for (int dz = -1; dz <= 1 && ok; ++dz) {
            const auto range = placed.equal_range(key(x + d * Vec3(dx, dy, dz)));
            for (auto it = range.first; it != range.second; ++it)
              if ((it->second - x).squaredNorm() < d * d) {
                ok = false;
                break;
              }
          }
      if (ok) {
        placed.emplace(key(x), x);
        sim.add_particle(x, velocity, a, scenario_.mass);
      }
    }
    if (!ok) {
      std::ostringstream msg;
      msg << "pour: placed only " << n << " of " << count << " beads of this batch after "
          << scenario_.pour_max_attempts << " tries each; pour.volume_fraction = "
          << scenario_.pour_volume_fraction
          << " is too dense for random insertion: lower it (0.13 in the paper) or raise pour.z_top";
      throw ScenarioError(msg.str());
    }
  }
  inserted_ += count;
  return count;
}

}  // namespace siloscope::dem

// Free surface, density, profile mass curve, momentum balance and seed statistics of a column
// (see column_analysis.hpp).
#include "siloscope/dem/column_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace siloscope::dem {

double bead_volume(double diameter) { return std::numbers::pi * std::pow(diameter, 3) / 6.0; }

double grain_density(double bead_mass, double diameter) {
  return bead_mass / bead_volume(diameter);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

MeanAndError mean_and_standard_error(std::span<const double> x) {
  if (x.empty())
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double n = static_cast<double>(x.size());
  MeanAndError out;
  for (double v : x) out.mean += v / n;
  if (x.size() < 2) return out;
  double ss = 0.0;
  for (double v : x) ss += std::pow(v - out.mean, 2);
  out.standard_error = std::sqrt(ss / (n - 1.0) / n);
  return out;
}

FreeSurface free_surface(std::span<const double> z, std::span<const double> phi, double fraction,
                         double diameter) {
  if (z.empty() || z.size() != phi.size())
    throw std::invalid_argument(
        "volume-fraction profile: no slabs, or z and phi of unequal length");
  const double top = *std::max_element(phi.begin(), phi.end());
  if (!(top > 0.0)) throw std::invalid_argument("volume-fraction profile: the column is empty");
  std::vector<double> filled;
  for (std::size_t k = 0; k < z.size(); ++k)
    if (phi[k] >= 0.5 * top && z[k] >= 2.0 * diameter) filled.push_back(phi[k]);
  if (filled.size() < 2)
    for (std::size_t k = 0; k < z.size(); ++k)
      if (phi[k] >= 0.5 * top) filled.push_back(phi[k]);
  FreeSurface s;
  s.phi_bulk = median(filled);
  const double threshold = fraction * s.phi_bulk;
  std::size_t j = z.size();
  for (std::size_t k = z.size(); k-- > 0;)
    if (phi[k] >= threshold) {
      j = k;
      break;
    }
  if (j + 1 >= z.size()) {
    s.z = z.back() + 0.5 * (z.size() > 1 ? z[1] - z[0] : diameter);
    return s;
  }
  const double t = (phi[j] - threshold) / (phi[j] - phi[j + 1]);
  s.z = z[j] + t * (z[j + 1] - z[j]);
  return s;
}

double filling_mass_above(std::span<const double> z, std::span<const double> phi, double z_surface,
                          double depth, double radius, double rho_grain) {
  const double dz = z.size() > 1 ? z[1] - z[0] : 1.0;
  double mass = 0.0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double top = std::min(z[k] + 0.5 * dz, z_surface);
    const double bottom = std::max(z[k] - 0.5 * dz, z_surface - depth);
    if (top > bottom) mass += phi[k] * rho_grain * (top - bottom);
  }
  return std::numbers::pi * radius * radius * mass;
}

ProfileMassCurve profile_mass_curve(std::span<const double> z, std::span<const double> phi,
                                    std::span<const double> sigma_zz, double z_surface,
                                    double radius, double gravity, double rho_grain) {
  const double area = std::numbers::pi * radius * radius / gravity;
  ProfileMassCurve c;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double h = z_surface - z[k];
    if (h < 0.0) continue;
    c.depth.push_back(h);
    c.filling_mass.push_back(filling_mass_above(z, phi, z_surface, h, radius, rho_grain));
    c.apparent_mass.push_back(area * sigma_zz[k]);
    c.slab.push_back(k);
  }
  return c;
}

namespace {

// Local form: centred differences at the slabs whose neighbours are both below the surface.
void local_balance(const ColumnProfile& c, double z_surface, MomentumBalance& mb) {
  const std::size_t n = c.sigma_zz.size();
  const double dz = n > 1 ? c.z[1] - c.z[0] : 1.0;
  double sum_sq = 0.0, bulk = 0.0;
  int count = 0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (!(c.z[k + 1] < z_surface)) continue;
    const double rho = c.phi[k] * c.grain_density;
    const double d_sigma_dz = (c.sigma_zz[k + 1] - c.sigma_zz[k - 1]) / (2.0 * dz);
    // d sigma/dh = -d sigma/dz (h is depth)
    mb.residual[k] = -d_sigma_dz - rho * c.gravity + 2.0 / c.radius * c.tau_rz[k];
    sum_sq += mb.residual[k] * mb.residual[k];
    bulk += rho * c.gravity;
    ++count;
  }
  if (count > 0) mb.rms_relative = std::sqrt(sum_sq / count) / (bulk / count);
}

// Integrated form: the stress the balance predicts, summed down from the top slab.
void integrated_balance(const ColumnProfile& c, double z_surface, MomentumBalance& mb) {
  const std::size_t slabs = c.sigma_zz.size();
  const double dz = slabs > 1 ? c.z[1] - c.z[0] : 1.0;
  std::vector<double> balance(slabs, 0.0);
  auto source = [&](std::size_t k) {
    return c.phi[k] * c.grain_density * c.gravity - 2.0 / c.radius * c.tau_rz[k];
  };
  balance[slabs - 1] = 0.5 * dz * source(slabs - 1);
  for (std::size_t k = slabs - 1; k-- > 0;)
    balance[k] = balance[k + 1] + 0.5 * dz * (source(k) + source(k + 1));
  double ss = 0.0, mean = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < slabs; ++k)
    if (c.z[k] < z_surface) {
      ss += std::pow(balance[k] - c.sigma_zz[k], 2);
      mean += c.sigma_zz[k];
      ++count;
    }
  mb.integrated_rms = count && mean > 0.0 ? std::sqrt(ss / count) / (mean / count) : 0.0;
}

}  // namespace

MomentumBalance momentum_balance(const ColumnProfile& c, double z_surface, double floor_force) {
  const std::size_t n = c.sigma_zz.size();
  if (c.z.size() != n || c.phi.size() != n || c.tau_rz.size() != n)
    throw std::invalid_argument("momentum balance: z, phi, sigma_zz and tau_rz of unequal length");
  MomentumBalance mb;
  mb.residual.assign(n, std::numeric_limits<double>::quiet_NaN());
  mb.floor_stress_force = floor_force / (std::numbers::pi * c.radius * c.radius);
  if (n == 0) return mb;
  if (n >= 2) mb.floor_stress_profile = 1.5 * c.sigma_zz[0] - 0.5 * c.sigma_zz[1];
  local_balance(c, z_surface, mb);
  integrated_balance(c, z_surface, mb);
  const double dz = n > 1 ? c.z[1] - c.z[0] : 1.0;
  double mass_per_area = 0.0, friction_per_length = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    mass_per_area += c.phi[k] * c.grain_density * dz;
    friction_per_length += c.tau_rz[k] * dz;
  }
  mb.weight = c.gravity * std::numbers::pi * c.radius * c.radius * mass_per_area;
  mb.wall_friction_force = 2.0 * std::numbers::pi * c.radius * friction_per_length;
  if (mb.weight > 0.0)
    mb.force_residual = (floor_force + mb.wall_friction_force - mb.weight) / mb.weight;
  return mb;
}

}  // namespace siloscope::dem

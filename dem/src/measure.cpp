// Slab stress profiles, wall stresses and Coulomb statistics (see measure.hpp).
#include "siloscope/dem/measure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace siloscope::dem {

std::vector<double> SlabGrid::edges() const {
  std::vector<double> e(static_cast<std::size_t>(count) + 1);
  for (int k = 0; k <= count; ++k) e[k] = z0 + k * dz;
  return e;
}

double sphere_fraction_below(double z, double zc, double a) {
  const double t = std::clamp(z - (zc - a), 0.0, 2.0 * a);  // height of the cap below z
  return t * t * (3.0 * a - t) / (4.0 * a * a * a);        // cap volume over sphere volume
}

namespace {

// Adds `value` to the slabs overlapping the sphere, weighted by the volume inside each.
void share_among_slabs(const SlabGrid& g, double zc, double a, double value,
                       std::vector<double>& out) {
  const int first = std::max(0, static_cast<int>(std::floor((zc - a - g.z0) / g.dz)));
  const int last = std::min(g.count - 1, static_cast<int>(std::floor((zc + a - g.z0) / g.dz)));
  for (int k = first; k <= last; ++k) {
    const double lo = g.z0 + k * g.dz;
    const double w = sphere_fraction_below(lo + g.dz, zc, a) - sphere_fraction_below(lo, zc, a);
    out[k] += w * value;
  }
}

int slab_of(const SlabGrid& g, double z) {
  const int k = static_cast<int>(std::floor((z - g.z0) / g.dz));
  return (k >= 0 && k < g.count) ? k : -1;
}

}  // namespace

SlabProfiles measure_slabs(const Simulation& sim, const SlabGrid& grid) {
  const std::size_t slabs = static_cast<std::size_t>(grid.count);
  const Particles& p = sim.particles();
  const std::size_t n = p.size();
  const double radius = sim.wall(WallKind::kCylinder).position;
  const double area = M_PI * radius * radius;

  // Per bead: - sum_c b_z F_z (contact part of its zz virial, compressive positive).
  std::vector<double> virial_zz(n, 0.0);
  sim.for_each_pair_contact([&](const PairContactView& c) {
    // Contact point in the middle of the overlap; the two branches add up to r_ij.
    const double bi = lever_arm(p.radius[c.i], c.overlap);
    const double bj = lever_arm(p.radius[c.j], c.overlap);
    virial_zz[c.i] += bi * c.normal.z() * c.force.z();  // b_i = -bi n, force F on i
    virial_zz[c.j] += bj * c.normal.z() * c.force.z();  // b_j = +bj n, force -F on j
  });
  SlabProfiles out;
  out.sigma_rr_wall.assign(slabs, 0.0);
  out.tau_rz_wall.assign(slabs, 0.0);
  out.wall_mobilisation.assign(slabs, 0.0);
  out.wall_contacts.assign(slabs, 0.0);
  for (std::size_t k = 0; k < kWallCount; ++k) {
    const auto kind = static_cast<WallKind>(k);
    const Wall& wall = sim.wall(kind);
    sim.for_each_wall_force(kind, [&](std::size_t i, const Vec3& f) {
      const auto [gap, normal] = wall.surface(p.position[i]);
      virial_zz[i] += gap * normal.z() * f.z();  // b = -gap n
      if (kind != WallKind::kCylinder) return;
      const int s = slab_of(grid, p.position[i].z());
      if (s < 0) return;
      const double fn = f.dot(normal);
      const Vec3 ft = f - fn * normal;
      out.sigma_rr_wall[s] += fn;
      out.tau_rz_wall[s] += f.z();
      out.wall_mobilisation[s] += wall.mu > 0 && fn != 0 ? ft.norm() / (wall.mu * std::abs(fn)) : 0.0;
      out.wall_contacts[s] += 1.0;
    });
  }

  out.sigma_zz.assign(slabs, 0.0);
  out.sigma_zz_kinetic.assign(slabs, 0.0);
  out.volume_fraction.assign(slabs, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double zc = p.position[i].z(), a = p.radius[i];
    const double kinetic = p.mass[i] * p.velocity[i].z() * p.velocity[i].z();
    share_among_slabs(grid, zc, a, virial_zz[i] + kinetic, out.sigma_zz);
    share_among_slabs(grid, zc, a, kinetic, out.sigma_zz_kinetic);
    share_among_slabs(grid, zc, a, 4.0 / 3.0 * M_PI * a * a * a, out.volume_fraction);
  }
  const double slab_volume = area * grid.dz;
  const double wall_area = 2.0 * M_PI * radius * grid.dz;
  for (std::size_t s = 0; s < slabs; ++s) {
    out.sigma_zz[s] /= slab_volume;
    out.sigma_zz_kinetic[s] /= slab_volume;
    out.volume_fraction[s] /= slab_volume;
    if (out.wall_contacts[s] > 0) out.wall_mobilisation[s] /= out.wall_contacts[s];
    out.sigma_rr_wall[s] /= wall_area;
    out.tau_rz_wall[s] /= wall_area;
  }
  return out;
}

ContactStatistics contact_statistics(const Simulation& sim, double epsilon, int bins) {
  ContactStatistics st;
  st.epsilon = epsilon;
  st.pair_histogram.assign(bins, 0.0);
  st.wall_histogram.assign(bins, 0.0);
  auto bin_of = [&](double ratio) { return std::clamp(static_cast<int>(ratio * bins), 0, bins - 1); };
  const double mu = sim.settings().contact.mu;
  sim.for_each_pair_contact([&](const PairContactView& c) {
    const double fn = c.force.dot(c.normal);
    const double ft = (c.force - fn * c.normal).norm();
    const double ratio = mu > 0 && fn != 0 ? ft / (mu * std::abs(fn)) : 0.0;
    ++st.pair_contacts;
    if (ratio >= 1.0 - epsilon) ++st.pair_at_limit;
    st.pair_histogram[bin_of(ratio)] += 1.0;
  });
  const Particles& p = sim.particles();
  for (WallKind kind : {WallKind::kCylinder, WallKind::kFloor}) {
    const Wall& wall = sim.wall(kind);
    sim.for_each_wall_force(kind, [&](std::size_t i, const Vec3& f) {
      const auto [gap, normal] = wall.surface(p.position[i]);
      const double fn = f.dot(normal);
      const double ft = (f - fn * normal).norm();
      const double ratio = wall.mu > 0 && fn != 0 ? ft / (wall.mu * std::abs(fn)) : 0.0;
      const bool at_limit = ratio >= 1.0 - epsilon;
      if (kind == WallKind::kCylinder) {
        ++st.wall_contacts;
        st.wall_at_limit += at_limit;
        st.wall_histogram[bin_of(ratio)] += 1.0;
      } else {
        ++st.floor_contacts;
        st.floor_at_limit += at_limit;
      }
    });
  }
  st.coordination = p.size() ? 2.0 * st.pair_contacts / p.size() : 0.0;
  return st;
}

double apparent_mass(const Simulation& sim) {
  const double g = -sim.settings().gravity.z();
  return g > 0 ? -sim.wall_load(WallKind::kFloor).force.z() / g : 0.0;
}

double gaussian_kernel(double x, double width) {
  return std::exp(-0.5 * x * x / (width * width)) / (std::sqrt(2.0 * M_PI) * width);
}

double gaussian_segment_mean(double x, double length, double width) {
  if (std::abs(length) < 1e-9 * width) return gaussian_kernel(x, width);
  // (1/L) int_0^L W(x - s) ds = [Phi(x/w) - Phi((x - L)/w)] / L with Phi the normal CDF.
  const double c = 1.0 / (std::sqrt(2.0) * width);
  return 0.5 * (std::erf(x * c) - std::erf((x - length) * c)) / length;
}

CoarseGrainedProfile coarse_grain(const Simulation& sim, const std::vector<double>& z, double width) {
  if (!(width > 0)) throw std::invalid_argument("coarse-graining width must be positive");
  if (!std::is_sorted(z.begin(), z.end())) throw std::invalid_argument("coarse-graining heights must be sorted");
  CoarseGrainedProfile out;
  out.z = z;
  out.width = width;
  const std::size_t nz = z.size();
  out.sigma_zz.assign(nz, 0.0);
  out.volume_fraction.assign(nz, 0.0);
  out.mass_density.assign(nz, 0.0);
  const Particles& p = sim.particles();
  const double radius = sim.wall(WallKind::kCylinder).position;
  const double area = M_PI * radius * radius;
  // A contact's stress lies along its branch, from the point z_from over a height dz_branch:
  // sigma_zz += F_z dz_branch mean(W along the branch).
  // Heights are sorted: only those within 6 widths of a branch or bead get its weight (the
  // Gaussian's tail beyond is below 1e-8 of its peak).
  const double reach = 6.0 * width;
  auto window = [&](double lo, double hi) {
    const auto first = std::lower_bound(z.begin(), z.end(), lo - reach) - z.begin();
    const auto last = std::upper_bound(z.begin(), z.end(), hi + reach) - z.begin();
    return std::pair<std::size_t, std::size_t>(first, last);
  };
  auto add_branch = [&](double z_from, double dz_branch, double weight) {
    const auto [first, last] = window(std::min(z_from, z_from + dz_branch), std::max(z_from, z_from + dz_branch));
    for (std::size_t k = first; k < last; ++k)
      out.sigma_zz[k] += weight * gaussian_segment_mean(z[k] - z_from, dz_branch, width);
  };
  sim.for_each_pair_contact([&](const PairContactView& c) {
    const double zi = p.position[c.i].z(), zj = p.position[c.j].z();
    add_branch(zj, zi - zj, c.force.z() * (zi - zj));  // force on i from j, branch j -> i
  });
  for (std::size_t w = 0; w < kWallCount; ++w) {
    const auto kind = static_cast<WallKind>(w);
    sim.for_each_wall_force(kind, [&](std::size_t i, const Vec3& f) {
      const auto [gap, normal] = sim.wall(kind).surface(p.position[i]);
      const double z_contact = p.position[i].z() - gap * normal.z();
      add_branch(z_contact, p.position[i].z() - z_contact, f.z() * (p.position[i].z() - z_contact));
    });
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double volume = 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
    const double kinetic = p.mass[i] * p.velocity[i].z() * p.velocity[i].z();
    const auto [first, last] = window(p.position[i].z(), p.position[i].z());
    for (std::size_t k = first; k < last; ++k) {
      const double wk = gaussian_kernel(z[k] - p.position[i].z(), width);
      out.sigma_zz[k] += kinetic * wk;
      out.volume_fraction[k] += volume * wk;
      out.mass_density[k] += p.mass[i] * wk;
    }
  }
  for (std::size_t k = 0; k < nz; ++k) {
    out.sigma_zz[k] /= area;
    out.volume_fraction[k] /= area;
    out.mass_density[k] /= area;
  }
  return out;
}

MomentumBalance momentum_balance(const SlabProfiles& profile, const SlabGrid& grid, double radius,
                                 double gravity, double diameter, double bead_mass,
                                 double floor_force) {
  std::vector<double> z(static_cast<std::size_t>(grid.count));
  for (int k = 0; k < grid.count; ++k) z[k] = grid.z0 + (k + 0.5) * grid.dz;
  const ColumnProfile column{z, profile.volume_fraction, profile.sigma_zz, profile.tau_rz_wall,
                             radius, gravity, grain_density(bead_mass, diameter)};
  const auto& phi = profile.volume_fraction;
  // Before the first bead is in, there is no surface; the balance then has nothing to check.
  const bool empty = phi.empty() || !(*std::max_element(phi.begin(), phi.end()) > 0.0);
  return momentum_balance(column, empty ? grid.z0 : free_surface(z, phi, kSurfaceFraction, diameter).z,
                          floor_force);
}

}  // namespace siloscope::dem

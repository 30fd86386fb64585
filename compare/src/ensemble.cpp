// Seed ensembles of run files (see ensemble.hpp).
#include "siloscope/compare/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "siloscope/compare/sweep.hpp"

namespace siloscope::compare {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Sample indices of the stage's last `average_time` (at least its last sample).
std::vector<std::size_t> stage_samples(const dem::RunData& run, const std::string& path,
                                       const std::string& stage, double average_time) {
  std::size_t last = 0;
  try {
    last = run.last_sample_of(stage);
  } catch (const std::exception& e) {
    std::string stages;
    for (const std::string& s : run.stage_names) stages += (stages.empty() ? "" : ", ") + s;
    throw std::invalid_argument(path + ": no stage '" + stage + "' (the run has: " + stages +
                                "); use --before-motion for runs without wall motion");
  }
  std::vector<std::size_t> out{last};
  const double t_end = run.sample_time.at(last);
  for (std::size_t j = last; j-- > 0;) {
    if (run.sample_stage[j] != run.sample_stage[last] || run.sample_time[j] < t_end - average_time - 1e-9)
      break;
    out.push_back(j);
  }
  return out;
}

void check_finite(const std::vector<double>& v, const std::string& path, const std::string& what,
                  std::size_t sample) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw std::invalid_argument(path + ": " + what + " of sample " + std::to_string(sample) +
                                  ", slab " + std::to_string(k) + " is " + std::to_string(v[k]) +
                                  " (a failed or corrupt run): delete its case directory and rerun");
}

}  // namespace

Surface find_surface(const std::vector<double>& z, const std::vector<double>& phi, double fraction,
                     double diameter) {
  if (z.empty() || z.size() != phi.size())
    throw std::invalid_argument("volume-fraction profile: no slabs, or z and phi of unequal length");
  const double top = *std::max_element(phi.begin(), phi.end());
  if (!(top > 0.0)) throw std::invalid_argument("volume-fraction profile: the column is empty");
  // Bulk: the slabs at least half as full as the fullest, without the first 2 d above the floor
  // (layering against the flat floor) when the column is tall enough to spare them.
  std::vector<double> filled;
  for (std::size_t k = 0; k < z.size(); ++k)
    if (phi[k] >= 0.5 * top && z[k] >= 2.0 * diameter) filled.push_back(phi[k]);
  if (filled.size() < 2)
    for (std::size_t k = 0; k < z.size(); ++k)
      if (phi[k] >= 0.5 * top) filled.push_back(phi[k]);
  Surface s;
  s.phi_bulk = median(filled);
  const double threshold = fraction * s.phi_bulk;
  std::size_t j = z.size();
  for (std::size_t k = z.size(); k-- > 0;)
    if (phi[k] >= threshold) {
      j = k;
      break;
    }
  if (j + 1 >= z.size()) {
    // Filled to the top slab: the surface is at its upper edge at the latest.
    s.z = z.back() + 0.5 * (z.size() > 1 ? z[1] - z[0] : diameter);
    return s;
  }
  const double t = (phi[j] - threshold) / (phi[j] - phi[j + 1]);
  s.z = z[j] + t * (z[j + 1] - z[j]);
  return s;
}

Ensemble make_ensemble(const std::vector<dem::RunData>& runs, const std::vector<std::string>& paths,
                       const EnsembleOptions& options) {
  if (runs.empty()) throw std::invalid_argument("an ensemble needs at least one run file");
  if (options.stage.empty()) throw std::invalid_argument("make_ensemble: no stage given");
  const dem::RunData& first = runs.front();
  Ensemble e;
  e.seeds = runs.size();
  e.sources = paths;
  e.stage = options.stage;
  e.radius = first.silo_radius;
  e.mu_w = first.mu_cylinder;
  e.gravity = first.gravity;
  e.diameter = first.diameter;
  e.bead_mass = first.bead_mass;
  e.mu_pp = scenario_number(first.scenario_toml, "contact", "mu");
  const std::size_t slabs = first.slab_edges.size() - 1;
  if (first.slab_edges.size() < 2) throw std::invalid_argument(paths.at(0) + ": no slabs");
  for (std::size_t k = 0; k < slabs; ++k)
    e.z.push_back(0.5 * (first.slab_edges[k] + first.slab_edges[k + 1]));

  std::vector<std::vector<double>> sigma_seeds;
  std::vector<double> m_app_seeds, wall_share_seeds, pair_share_seeds;
  e.sigma_zz.assign(slabs, 0.0);
  e.phi.assign(slabs, 0.0);
  e.sigma_rr.assign(slabs, 0.0);
  e.tau_rz.assign(slabs, 0.0);
  bool mobilisation = true;
  for (const dem::RunData& run : runs)
    mobilisation = mobilisation && run.wall_mobilisation.size() == run.sigma_zz.size();
  if (mobilisation) e.wall_mobilisation.assign(slabs, 0.0);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const dem::RunData& run = runs[r];
    const std::string& path = paths.at(r);
    if (run.slab_edges != first.slab_edges || run.silo_radius != first.silo_radius ||
        run.mu_cylinder != first.mu_cylinder)
      throw std::invalid_argument(path + ": slab grid, silo radius or mu_w differs from " +
                                  paths.at(0) + "; an ensemble holds seeds of one case only");
    const std::vector<std::size_t> samples = stage_samples(run, path, options.stage, options.average_time);
    std::vector<double> sigma(slabs, 0.0), phi(slabs, 0.0), rr(slabs, 0.0), tz(slabs, 0.0);
    double m_app = 0.0, m_fill = 0.0, wall_share = 0.0, pair_share = 0.0;
    const double w = 1.0 / static_cast<double>(samples.size());
    for (std::size_t j : samples) {
      for (const auto* profile : {&run.sigma_zz, &run.volume_fraction, &run.sigma_rr_wall, &run.tau_rz_wall})
        if ((*profile).at(j).size() != slabs)
          throw std::invalid_argument(path + ": profile of sample " + std::to_string(j) +
                                      " has the wrong number of slabs (corrupt run file)");
      check_finite(run.sigma_zz[j], path, "sigma_zz", j);
      check_finite(run.volume_fraction[j], path, "volume_fraction", j);
      check_finite(run.sigma_rr_wall[j], path, "wall sigma_rr", j);
      check_finite(run.tau_rz_wall[j], path, "wall tau_rz", j);
      for (std::size_t k = 0; k < slabs; ++k) {
        sigma[k] += w * run.sigma_zz[j][k];
        phi[k] += w * run.volume_fraction[j][k];
        e.sigma_rr[k] += w * run.sigma_rr_wall[j][k] / static_cast<double>(runs.size());
        e.tau_rz[k] += w * run.tau_rz_wall[j][k] / static_cast<double>(runs.size());
        rr[k] += w * run.sigma_rr_wall[j][k];
        tz[k] += w * run.tau_rz_wall[j][k];
        if (mobilisation && run.wall_mobilisation[j].size() == slabs &&
            std::isfinite(run.wall_mobilisation[j][k]))
          e.wall_mobilisation[k] += w * run.wall_mobilisation[j][k] / static_cast<double>(runs.size());
      }
      if (!std::isfinite(run.apparent_mass.at(j)))
        throw std::invalid_argument(path + ": apparent mass of sample " + std::to_string(j) + " is not finite");
      m_app += w * run.apparent_mass[j];
      m_fill += w * run.filling_mass.at(j);
      wall_share += w * run.wall_coulomb_share.at(j);
      pair_share += w * run.pair_coulomb_share.at(j);
    }
    const Surface surface = find_surface(e.z, phi, options.surface_fraction, e.diameter);
    e.z_surface_seeds.push_back(surface.z);
    for (std::size_t k = 0; k < slabs; ++k) {
      e.sigma_zz[k] += sigma[k] / static_cast<double>(runs.size());
      e.phi[k] += phi[k] / static_cast<double>(runs.size());
    }
    e.sigma_zz_seeds.push_back(sigma);
    e.sigma_rr_seeds.push_back(std::move(rr));
    e.tau_rz_seeds.push_back(std::move(tz));
    sigma_seeds.push_back(std::move(sigma));
    m_app_seeds.push_back(m_app);
    e.m_fill += m_fill / static_cast<double>(runs.size());
    e.wall_coulomb_share += wall_share / static_cast<double>(runs.size());
    e.pair_coulomb_share += pair_share / static_cast<double>(runs.size());
    wall_share_seeds.push_back(wall_share);
    pair_share_seeds.push_back(pair_share);
  }
  const double n = static_cast<double>(runs.size());
  auto standard_error = [&](auto value, double mean) {
    if (runs.size() < 2) return 0.0;
    double ss = 0.0;
    for (std::size_t r = 0; r < runs.size(); ++r) ss += std::pow(value(r) - mean, 2);
    return std::sqrt(ss / (n - 1.0) / n);
  };
  e.sigma_zz_se.resize(slabs);
  for (std::size_t k = 0; k < slabs; ++k)
    e.sigma_zz_se[k] = standard_error([&](std::size_t r) { return sigma_seeds[r][k]; }, e.sigma_zz[k]);
  for (double m : m_app_seeds) e.m_app += m / n;
  e.m_app_se = standard_error([&](std::size_t r) { return m_app_seeds[r]; }, e.m_app);
  e.wall_coulomb_share_se =
      standard_error([&](std::size_t r) { return wall_share_seeds[r]; }, e.wall_coulomb_share);
  e.pair_coulomb_share_se =
      standard_error([&](std::size_t r) { return pair_share_seeds[r]; }, e.pair_coulomb_share);
  for (double zs : e.z_surface_seeds) e.z_surface += zs / n;
  // Batch filling curves, when every seed has one of the same length.
  bool batches = !first.batch_filling_mass.empty();
  for (const dem::RunData& run : runs)
    batches = batches && run.batch_filling_mass.size() == first.batch_filling_mass.size() &&
              run.batch_apparent_mass.size() == run.batch_filling_mass.size();
  if (batches) {
    const std::size_t nb = first.batch_filling_mass.size();
    e.batch_m_fill.assign(nb, 0.0);
    e.batch_m_app.assign(nb, 0.0);
    e.batch_m_app_se.assign(nb, 0.0);
    for (std::size_t b = 0; b < nb; ++b) {
      for (const dem::RunData& run : runs) {
        e.batch_m_fill[b] += run.batch_filling_mass[b] / n;
        e.batch_m_app[b] += run.batch_apparent_mass[b] / n;
      }
      e.batch_m_app_se[b] = standard_error(
          [&](std::size_t r) { return runs[r].batch_apparent_mass[b]; }, e.batch_m_app[b]);
    }
  }
  e.phi_bulk = find_surface(e.z, e.phi, options.surface_fraction, e.diameter).phi_bulk;
  e.rho = e.phi_bulk * e.bead_mass / (std::numbers::pi * std::pow(e.diameter, 3) / 6.0);

  // Momentum balance, integrated down from the top slab (trapezoids between slab centres).
  const double dz = e.z.size() > 1 ? e.z[1] - e.z[0] : 1.0;
  const double rho_grain = e.bead_mass / (std::numbers::pi * std::pow(e.diameter, 3) / 6.0);
  std::vector<double> balance(slabs, 0.0);
  auto source = [&](std::size_t k) {
    return e.phi[k] * rho_grain * e.gravity - 2.0 / e.radius * e.tau_rz[k];
  };
  balance[slabs - 1] = 0.5 * dz * source(slabs - 1);
  for (std::size_t k = slabs - 1; k-- > 0;)
    balance[k] = balance[k + 1] + 0.5 * dz * (source(k) + source(k + 1));
  double ss = 0.0, mean = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < slabs; ++k)
    if (e.z[k] < e.z_surface) {
      ss += std::pow(balance[k] - e.sigma_zz[k], 2);
      mean += e.sigma_zz[k];
      ++count;
    }
  e.balance_rms = count && mean > 0.0 ? std::sqrt(ss / count) / (mean / count) : 0.0;
  return e;
}

void reduce_seeds(Ensemble& e) {
  const std::size_t n = e.sigma_zz_seeds.size();
  if (n == 0) throw std::invalid_argument("reduce_seeds: no seed profile");
  const std::size_t slabs = e.z.size();
  if (e.z_surface_seeds.size() != n || e.sigma_rr_seeds.size() != n || e.tau_rz_seeds.size() != n)
    throw std::invalid_argument("reduce_seeds: surfaces and wall profiles must be given per seed");
  for (std::size_t r = 0; r < n; ++r)
    if (e.sigma_zz_seeds[r].size() != slabs || e.sigma_rr_seeds[r].size() != slabs ||
        e.tau_rz_seeds[r].size() != slabs)
      throw std::invalid_argument("reduce_seeds: seed " + std::to_string(r) +
                                  "'s profiles do not have one value per slab");
  const double nd = static_cast<double>(n);
  e.seeds = n;
  e.sigma_zz.assign(slabs, 0.0);
  e.sigma_zz_se.assign(slabs, 0.0);
  e.sigma_rr.assign(slabs, 0.0);
  e.tau_rz.assign(slabs, 0.0);
  e.z_surface = 0.0;
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t k = 0; k < slabs; ++k) {
      e.sigma_zz[k] += e.sigma_zz_seeds[r][k] / nd;
      e.sigma_rr[k] += e.sigma_rr_seeds[r][k] / nd;
      e.tau_rz[k] += e.tau_rz_seeds[r][k] / nd;
    }
    e.z_surface += e.z_surface_seeds[r] / nd;
  }
  if (n < 2) return;
  for (std::size_t k = 0; k < slabs; ++k) {
    double ss = 0.0;
    for (std::size_t r = 0; r < n; ++r) ss += std::pow(e.sigma_zz_seeds[r][k] - e.sigma_zz[k], 2);
    e.sigma_zz_se[k] = std::sqrt(ss / (nd - 1.0) / nd);
  }
}

ProfileData Ensemble::profile_of(const std::vector<std::size_t>& picks) const {
  if (picks.empty()) throw std::invalid_argument("profile_of: no seed picked");
  const double n = static_cast<double>(picks.size());
  double surface = 0.0;
  for (std::size_t r : picks) surface += z_surface_seeds.at(r) / n;
  ProfileData data;
  for (std::size_t k = 0; k < z.size(); ++k) {
    if (z_surface - z[k] < 0.0) continue;  // the slabs of profile()
    double mean = 0.0;
    for (std::size_t r : picks) mean += sigma_zz_seeds.at(r).at(k) / n;
    data.depth.push_back(std::max(0.0, surface - z[k]));
    data.sigma_zz.push_back(mean);
  }
  return data;
}

ProfileData Ensemble::profile() const {
  ProfileData data;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double h = z_surface - z[k];
    if (h < 0.0) continue;
    data.depth.push_back(h);
    data.sigma_zz.push_back(sigma_zz[k]);
    if (seeds >= 2) data.sigma.push_back(sigma_zz_se[k]);
  }
  return data;
}

double Ensemble::filling_mass_at(double h) const {
  // Integrate phi rho_grain from the surface down to depth h (slabs as piecewise constant).
  const double rho_grain = bead_mass / (std::numbers::pi * std::pow(diameter, 3) / 6.0);
  const double dz = z.size() > 1 ? z[1] - z[0] : 1.0;
  double mass = 0.0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double top = std::min(z[k] + 0.5 * dz, z_surface);
    const double bottom = std::max(z[k] - 0.5 * dz, z_surface - h);
    if (top > bottom) mass += phi[k] * rho_grain * (top - bottom);
  }
  return std::numbers::pi * radius * radius * mass;
}

ProfileData Ensemble::apparent_mass_curve() const {
  const ProfileData p = profile();
  const double area = std::numbers::pi * radius * radius / gravity;
  ProfileData curve;
  for (std::size_t i = 0; i < p.depth.size(); ++i) {
    curve.depth.push_back(filling_mass_at(p.depth[i]));
    curve.sigma_zz.push_back(area * p.sigma_zz[i]);
    if (!p.sigma.empty()) curve.sigma.push_back(area * p.sigma[i]);
  }
  return curve;
}

}  // namespace siloscope::compare

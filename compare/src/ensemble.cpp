// Seed ensembles of run files (see ensemble.hpp).
#include "siloscope/compare/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "siloscope/compare/sweep.hpp"
#include "siloscope/dem/column_analysis.hpp"

namespace siloscope::compare {
namespace {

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

// Sample j of a run: every profile one value per slab, all finite.
void check_sample(const dem::RunData& run, const std::string& path, std::size_t j, std::size_t slabs) {
  for (const auto* profile : {&run.sigma_zz, &run.volume_fraction, &run.sigma_rr_wall, &run.tau_rz_wall})
    if ((*profile).at(j).size() != slabs)
      throw std::invalid_argument(path + ": profile of sample " + std::to_string(j) +
                                  " has the wrong number of slabs (corrupt run file)");
  check_finite(run.sigma_zz[j], path, "sigma_zz", j);
  check_finite(run.volume_fraction[j], path, "volume_fraction", j);
  check_finite(run.sigma_rr_wall[j], path, "wall sigma_rr", j);
  check_finite(run.tau_rz_wall[j], path, "wall tau_rz", j);
  if (!std::isfinite(run.apparent_mass.at(j)))
    throw std::invalid_argument(path + ": apparent mass of sample " + std::to_string(j) + " is not finite");
}

// The case as the first run records it, and its slab centres.
Ensemble case_of(const std::vector<dem::RunData>& runs, const std::vector<std::string>& paths,
                 const EnsembleOptions& options) {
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
  e.mu_pp = scenario_number(first.scenario_toml, dem::scenario_keys::contact_mu);
  if (first.slab_edges.size() < 2) throw std::invalid_argument(paths.at(0) + ": no slabs");
  for (std::size_t k = 0; k + 1 < first.slab_edges.size(); ++k)
    e.z.push_back(0.5 * (first.slab_edges[k] + first.slab_edges[k + 1]));
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (runs[r].slab_edges != first.slab_edges || runs[r].silo_radius != first.silo_radius ||
        runs[r].mu_cylinder != first.mu_cylinder)
      throw std::invalid_argument(paths.at(r) + ": slab grid, silo radius or mu_w differs from " +
                                  paths.at(0) + "; an ensemble holds seeds of one case only");
  return e;
}

// One seed over its samples: profiles and scalars averaged with equal weights.
struct SeedAverage {
  std::vector<double> sigma, phi, rr, tz;
  double m_app = 0.0, m_fill = 0.0, wall_share = 0.0, pair_share = 0.0;
};

// Averages run's samples; also adds their share to the ensemble's wall means (sigma_rr, tau_rz,
// wall_mobilisation), summed sample by sample.
SeedAverage average_seed(const dem::RunData& run, const std::string& path,
                         const std::vector<std::size_t>& samples, std::size_t runs, Ensemble& e) {
  const std::size_t slabs = e.z.size();
  const bool mobilisation = !e.wall_mobilisation.empty();
  const double n = static_cast<double>(runs);
  SeedAverage a;
  a.sigma.assign(slabs, 0.0);
  a.phi.assign(slabs, 0.0);
  a.rr.assign(slabs, 0.0);
  a.tz.assign(slabs, 0.0);
  const double w = 1.0 / static_cast<double>(samples.size());
  for (std::size_t j : samples) {
    check_sample(run, path, j, slabs);
    for (std::size_t k = 0; k < slabs; ++k) {
      a.sigma[k] += w * run.sigma_zz[j][k];
      a.phi[k] += w * run.volume_fraction[j][k];
      e.sigma_rr[k] += w * run.sigma_rr_wall[j][k] / n;
      e.tau_rz[k] += w * run.tau_rz_wall[j][k] / n;
      a.rr[k] += w * run.sigma_rr_wall[j][k];
      a.tz[k] += w * run.tau_rz_wall[j][k];
      if (mobilisation && run.wall_mobilisation[j].size() == slabs &&
          std::isfinite(run.wall_mobilisation[j][k]))
        e.wall_mobilisation[k] += w * run.wall_mobilisation[j][k] / n;
    }
    a.m_app += w * run.apparent_mass[j];
    a.m_fill += w * run.filling_mass.at(j);
    a.wall_share += w * run.wall_coulomb_share.at(j);
    a.pair_share += w * run.pair_coulomb_share.at(j);
  }
  return a;
}

// Standard error of the mean over seeds of value(r), 0 for one seed (the form the seed statistics
// of column_analysis.hpp take, with the ensemble's mean).
template <class Value>
double standard_error(std::size_t seeds, Value value, double mean) {
  if (seeds < 2) return 0.0;
  const double n = static_cast<double>(seeds);
  double ss = 0.0;
  for (std::size_t r = 0; r < seeds; ++r) ss += std::pow(value(r) - mean, 2);
  return std::sqrt(ss / (n - 1.0) / n);
}

// The means over seeds, their standard errors, and the seeds' profiles kept for the bootstrap.
void reduce_averages(std::vector<SeedAverage>& seeds, const EnsembleOptions& options, Ensemble& e) {
  const std::size_t slabs = e.z.size();
  const double n = static_cast<double>(seeds.size());
  for (SeedAverage& a : seeds) {
    e.z_surface_seeds.push_back(dem::free_surface(e.z, a.phi, options.surface_fraction, e.diameter).z);
    for (std::size_t k = 0; k < slabs; ++k) {
      e.sigma_zz[k] += a.sigma[k] / n;
      e.phi[k] += a.phi[k] / n;
    }
    e.sigma_zz_seeds.push_back(a.sigma);
    e.sigma_rr_seeds.push_back(std::move(a.rr));
    e.tau_rz_seeds.push_back(std::move(a.tz));
    e.m_fill += a.m_fill / n;
    e.wall_coulomb_share += a.wall_share / n;
    e.pair_coulomb_share += a.pair_share / n;
  }
  const std::size_t count = seeds.size();
  e.sigma_zz_se.resize(slabs);
  for (std::size_t k = 0; k < slabs; ++k)
    e.sigma_zz_se[k] = standard_error(count, [&](std::size_t r) { return seeds[r].sigma[k]; }, e.sigma_zz[k]);
  for (const SeedAverage& a : seeds) e.m_app += a.m_app / n;
  e.m_app_se = standard_error(count, [&](std::size_t r) { return seeds[r].m_app; }, e.m_app);
  e.wall_coulomb_share_se =
      standard_error(count, [&](std::size_t r) { return seeds[r].wall_share; }, e.wall_coulomb_share);
  e.pair_coulomb_share_se =
      standard_error(count, [&](std::size_t r) { return seeds[r].pair_share; }, e.pair_coulomb_share);
  for (double zs : e.z_surface_seeds) e.z_surface += zs / n;
}

// Batch filling curves, when every seed has one of the same length.
void reduce_batches(const std::vector<dem::RunData>& runs, Ensemble& e) {
  const dem::RunData& first = runs.front();
  bool batches = !first.batch_filling_mass.empty();
  for (const dem::RunData& run : runs)
    batches = batches && run.batch_filling_mass.size() == first.batch_filling_mass.size() &&
              run.batch_apparent_mass.size() == run.batch_filling_mass.size();
  if (!batches) return;
  const double n = static_cast<double>(runs.size());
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
        runs.size(), [&](std::size_t r) { return runs[r].batch_apparent_mass[b]; }, e.batch_m_app[b]);
  }
}

}  // namespace

Ensemble make_ensemble(const std::vector<dem::RunData>& runs, const std::vector<std::string>& paths,
                       const EnsembleOptions& options) {
  if (runs.empty()) throw std::invalid_argument("an ensemble needs at least one run file");
  if (options.stage.empty()) throw std::invalid_argument("make_ensemble: no stage given");
  Ensemble e = case_of(runs, paths, options);
  const std::size_t slabs = e.z.size();
  e.sigma_zz.assign(slabs, 0.0);
  e.phi.assign(slabs, 0.0);
  e.sigma_rr.assign(slabs, 0.0);
  e.tau_rz.assign(slabs, 0.0);
  bool mobilisation = true;
  for (const dem::RunData& run : runs)
    mobilisation = mobilisation && run.wall_mobilisation.size() == run.sigma_zz.size();
  if (mobilisation) e.wall_mobilisation.assign(slabs, 0.0);
  std::vector<SeedAverage> seeds;
  for (std::size_t r = 0; r < runs.size(); ++r)
    seeds.push_back(average_seed(runs[r], paths.at(r),
                                 stage_samples(runs[r], paths.at(r), options.stage, options.average_time),
                                 runs.size(), e));
  reduce_averages(seeds, options, e);
  reduce_batches(runs, e);
  e.phi_bulk = dem::free_surface(e.z, e.phi, options.surface_fraction, e.diameter).phi_bulk;
  e.rho = e.phi_bulk * e.bead_mass / dem::bead_volume(e.diameter);
  const dem::ColumnProfile column{e.z, e.phi, e.sigma_zz, e.tau_rz, e.radius, e.gravity,
                                  dem::grain_density(e.bead_mass, e.diameter)};
  e.balance_rms = dem::momentum_balance(column, e.z_surface, 0.0).integrated_rms;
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
  return dem::filling_mass_above(z, phi, z_surface, h, radius, dem::grain_density(bead_mass, diameter));
}

ProfileData Ensemble::apparent_mass_curve() const {
  const dem::ProfileMassCurve c = dem::profile_mass_curve(
      z, phi, sigma_zz, z_surface, radius, gravity, dem::grain_density(bead_mass, diameter));
  const double area = std::numbers::pi * radius * radius / gravity;
  ProfileData curve{c.filling_mass, c.apparent_mass, {}};
  if (seeds >= 2)
    for (std::size_t k : c.slab) curve.sigma.push_back(area * sigma_zz_se[k]);
  return curve;
}

}  // namespace siloscope::compare

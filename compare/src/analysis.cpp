// Fits, predictions and wall measures of one sweep point (see analysis.hpp); its verdict is in
// verdict.cpp.
#include "siloscope/compare/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "siloscope/continuum/janssen_model.hpp"
#include "siloscope/continuum/k_models.hpp"
#include "verdict.hpp"

namespace siloscope::compare {
namespace detail {

const FittedParameter& parameter(const FitResult& r, const std::string& name) {
  for (const FittedParameter& p : r.parameters)
    if (p.name == name) return p;
  throw std::logic_error("fit has no parameter " + name);
}


std::string number(double v, int precision) {
  std::ostringstream out;
  out.precision(precision);
  out << v;
  return out.str();
}


WallRatios wall_ratios(const Ensemble& e, const DepthWindow& window, const std::vector<double>& zz,
                       const std::vector<double>& rr, const std::vector<double>& tz) {
  std::vector<double> f, k;
  for (std::size_t i = 0; i < e.z.size(); ++i) {
    const double h = e.z_surface - e.z[i];
    if (h < window.h_min || h > window.h_max) continue;
    if (zz[i] > 0.0 && rr[i] > 0.0) k.push_back(rr[i] / zz[i]);  // rr = 0: no wall data
    if (rr[i] > 0.0 && e.mu_w > 0.0) f.push_back(std::abs(tz[i]) / (e.mu_w * rr[i]));
  }
  return {dem::median(f), dem::median(k)};
}


}  // namespace detail

namespace {

namespace cn = continuum;
using detail::kNaN;
using detail::number;
using detail::parameter;

// The measured density as the models take it: the constant bulk rho, or rho(h) from the mean
// phi profile (slab centres below the surface, extended to the floor with the last value).
struct Density {
  std::optional<cn::DensityProfile> profile;
  double rho = 0.0;
};

Density density_of(const Ensemble& e, bool profile) {
  Density d;
  d.rho = e.rho;
  if (!profile) return d;
  std::vector<double> depth, phi;
  for (std::size_t k = e.z.size(); k-- > 0;) {
    const double h = e.z_surface - e.z[k];
    if (h < 0.0 || !(e.phi[k] > 0.0)) continue;
    if (!depth.empty() && h <= depth.back()) continue;
    depth.push_back(h);
    phi.push_back(e.phi[k]);
  }
  if (depth.empty()) throw std::invalid_argument("no slab with phi > 0 below the free surface");
  if (e.z_surface > depth.back()) {
    depth.push_back(e.z_surface + 1e-9);
    phi.push_back(phi.back());
  }
  const double grain = dem::grain_density(e.bead_mass, e.diameter);
  d.profile = cn::DensityProfile::from_volume_fraction(depth, phi, grain);
  return d;
}

void set_density(cn::ColumnOptions& options, const Density& density) {
  if (density.profile) options.density = density.profile;
}

// The screening-length column model of the case: R and the density measured, l free.
std::unique_ptr<cn::JanssenModel> column(const char* name, const Ensemble& e, const Density& density,
                                         double l_start) {
  cn::ColumnOptions options;
  options.screening_length = true;
  set_density(options, density);
  auto model = cn::make_column_model(name, options);
  model->set("radius", e.radius);
  if (!density.profile) model->set("rho", density.rho);
  model->set("g", e.gravity);
  model->set_bounds("l", 1e-3 * e.radius, 1e4 * e.radius);
  model->set("l", std::clamp(l_start, 2e-3 * e.radius, 5e3 * e.radius));
  model->set_free("l");
  return model;
}

// Janssen with k from a friction model (no free parameter).
cn::JanssenModel predicted_column(cn::KModel km, const Ensemble& e, const Density& density) {
  cn::ColumnOptions options;
  options.k_model = km;
  set_density(options, density);
  cn::JanssenModel model(options);
  model.set("radius", e.radius);
  if (!density.profile) model.set("rho", density.rho);
  model.set("g", e.gravity);
  model.set("mu", e.mu_pp);
  model.set("mu_w", e.mu_w);
  return model;
}

// The profile with its standard errors raised: a standard error from two or three seeds is itself
// uncertain by 50-70 %, and seeds can agree by chance in one slab; keep such a slab from
// dominating chi2: each error is raised to at least se_floor_fraction |sigma_zz| and, with fewer
// than 5 seeds, to the profile's median relative error (the upper middle one) times |sigma_zz|.
ProfileData weighted_profile(const Ensemble& ensemble, const AnalysisOptions& options) {
  ProfileData data = ensemble.profile();
  if (data.depth.empty())
    throw std::invalid_argument(ensemble.sources.at(0) + ": no slab below the free surface");
  if (data.sigma.empty()) return data;
  std::vector<double> relative;
  for (std::size_t i = 0; i < data.sigma.size(); ++i)
    if (std::abs(data.sigma_zz[i]) > 0.0) relative.push_back(data.sigma[i] / std::abs(data.sigma_zz[i]));
  std::sort(relative.begin(), relative.end());
  const double floor = std::max(options.se_floor_fraction,
                                ensemble.seeds < 5 && !relative.empty() ? relative[relative.size() / 2] : 0.0);
  double top = 0.0;
  for (double s : data.sigma_zz) top = std::max(top, std::abs(s));
  for (std::size_t i = 0; i < data.sigma.size(); ++i)
    data.sigma[i] = std::max({data.sigma[i], floor * std::abs(data.sigma_zz[i]), 1e-6 * top, 1e-12});
  return data;
}

// The depth window of the fits, checked to hold the three slabs Vanel-Clement needs.
DepthWindow fit_window(const Ensemble& ensemble, const AnalysisOptions& options, const ProfileData& data) {
  const double column_height = ensemble.z_surface;  // the floor is at z = 0
  DepthWindow window;
  window.h_min = options.window.exclude_top * ensemble.diameter;
  window.h_max = column_height - options.window.exclude_bottom * ensemble.diameter;
  std::size_t inside = 0;
  for (double h : data.depth) inside += h >= window.h_min && h <= window.h_max;
  if (inside < 3)
    throw std::invalid_argument(
        "the depth window [" + number(window.h_min) + ", " + number(window.h_max) +
        "] d of a column " + number(column_height) + " d tall holds " + std::to_string(inside) +
        " slabs, Vanel-Clement needs 3: lower --window-top/--window-bottom, thin the slabs "
        "(--dem-set output.slab_thickness=0.5) or pour more beads (" + ensemble.sources.at(0) + ")");
  return window;
}

// Janssen's l and Vanel-Clement's a and l from their fits.
void read_fitted_parameters(CaseAnalysis& c, const Ensemble& ensemble) {
  const double R = ensemble.radius, mu_w = ensemble.mu_w;
  const FittedParameter& lj = parameter(c.janssen, "l");
  c.l = lj.value;
  c.l_error = lj.uncertainty;
  c.k = mu_w > 0.0 ? R / (2.0 * mu_w * c.l) : kNaN;
  c.k_error = c.k * c.l_error / c.l;
  c.a = parameter(c.vanel_clement, "a").value;
  c.a_error = parameter(c.vanel_clement, "a").uncertainty;
  c.l_vc = parameter(c.vanel_clement, "l").value;
  c.l_vc_error = parameter(c.vanel_clement, "l").uncertainty;
  c.delta_aic = c.janssen.goodness.aic - c.vanel_clement.goodness.aic;
}

// k(mu) predictions, phi = atan(mu_pp): no free parameter.
void predict(CaseAnalysis& c, const Ensemble& ensemble, const Density& density) {
  for (cn::KModel km : {cn::KModel::jaky, cn::KModel::rankine_active, cn::KModel::walker}) {
    Prediction p;
    p.model = std::string(cn::to_string(km));
    if (km == cn::KModel::walker && ensemble.mu_w > ensemble.mu_pp) {
      p.note = "Walker needs mu_w <= mu = " + number(ensemble.mu_pp);
      c.predictions.push_back(std::move(p));
      continue;
    }
    cn::JanssenModel model = predicted_column(km, ensemble, density);
    p.defined = true;
    p.k = model.k();
    p.l = model.screening_length();
    p.score = score(model, c.data, c.window);
    c.predictions.push_back(std::move(p));
  }
}

// M_app(M_fill): the batch-filling curve if there is one, else the column's own profile with the
// window mapped to filling masses; absent when there are too few points.
void fit_apparent_mass(CaseAnalysis& c, const Ensemble& ensemble, const AnalysisOptions& options,
                       const Density& density, double l_start) {
  auto m = column("janssen", ensemble, density, l_start);
  FitOptions fo;
  fo.observable = Observable::m_app;
  try {
    if (ensemble.batch_m_fill.size() >= 3) {
      ProfileData batches{ensemble.batch_m_fill, ensemble.batch_m_app, {}};
      if (ensemble.seeds >= 2) {
        batches.sigma = ensemble.batch_m_app_se;
        for (std::size_t i = 0; i < batches.sigma.size(); ++i)
          batches.sigma[i] = std::max(batches.sigma[i], options.se_floor_fraction *
                                                            std::abs(batches.sigma_zz[i]) + 1e-12);
      }
      c.apparent_mass = fit(*m, batches, {}, fo);
      c.apparent_mass_source = "batch filling";
    } else {
      ProfileData curve = ensemble.apparent_mass_curve();
      if (!c.data.sigma.empty()) {
        const double area = std::numbers::pi * ensemble.radius * ensemble.radius / ensemble.gravity;
        curve.sigma.clear();
        for (double s : c.data.sigma) curve.sigma.push_back(area * s);
      }
      const DepthWindow mass_window{ensemble.filling_mass_at(c.window.h_min),
                                    ensemble.filling_mass_at(c.window.h_max)};
      c.apparent_mass = fit(*m, curve, mass_window, fo);
      c.apparent_mass_source = "column profile";
    }
  } catch (const std::invalid_argument&) {
    c.apparent_mass.reset();
    c.apparent_mass_source.clear();
  }
}

// Curves for plots, at the fitted values.
void plot_curves(CaseAnalysis& c, const Ensemble& ensemble, const Density& density, double l_start,
                 cn::JanssenModel& janssen, cn::JanssenModel& vc) {
  const double h_floor = ensemble.z_surface;
  for (int i = 0; i <= 200; ++i) c.curve_h.push_back(h_floor * i / 200.0);
  apply(c.janssen, janssen);
  apply(c.vanel_clement, vc);
  c.curve_names = {"janssen", "vanel-clement"};
  c.curves = {janssen.sigma_zz(c.curve_h), vc.sigma_zz(c.curve_h)};
  for (const Prediction& p : c.predictions) {
    if (!p.defined) continue;
    cn::JanssenModel model = predicted_column(cn::parse_k_model(p.model), ensemble, density);
    c.curve_names.push_back(p.model);
    c.curves.push_back(model.sigma_zz(c.curve_h));
  }
  if (c.apparent_mass) {
    auto m = column("janssen", ensemble, density, l_start);
    apply(*c.apparent_mass, *m);
    const double top = std::max(ensemble.filling_mass_at(h_floor),
                                ensemble.batch_m_fill.empty() ? 0.0 : ensemble.batch_m_fill.back());
    for (int i = 0; i <= 200; ++i) c.curve_m_fill.push_back(top * i / 200.0);
    c.curve_m_app = m->m_app(c.curve_m_fill);
  }
}

// The wall over the window: mobilisation (dem's per-contact mean, else |tau_rz|/(mu_w sigma_rr)
// of the means), k_meas and f.
void measure_wall(CaseAnalysis& c, const Ensemble& ensemble) {
  const double mu_w = ensemble.mu_w;
  std::vector<double> mobilisation;
  for (std::size_t k = 0; k < ensemble.z.size(); ++k) {
    const double h = ensemble.z_surface - ensemble.z[k];
    if (h < c.window.h_min || h > c.window.h_max) continue;
    if (!ensemble.wall_mobilisation.empty()) {
      if (ensemble.wall_mobilisation[k] > 0.0) mobilisation.push_back(ensemble.wall_mobilisation[k]);
    } else if (ensemble.sigma_rr[k] > 0.0 && mu_w > 0.0) {
      mobilisation.push_back(std::abs(ensemble.tau_rz[k]) / (mu_w * ensemble.sigma_rr[k]));
    }
  }
  const detail::WallRatios wall =
      detail::wall_ratios(ensemble, c.window, ensemble.sigma_zz, ensemble.sigma_rr, ensemble.tau_rz);
  c.k_measured = wall.k_measured;
  c.wall_mobilisation = dem::median(mobilisation);
  c.wall_friction_ratio = wall.friction;
}

}  // namespace

CaseAnalysis analyze(const Ensemble& ensemble, const AnalysisOptions& options) {
  CaseAnalysis c;
  c.ensemble = ensemble;
  c.data = weighted_profile(ensemble, options);
  c.window = fit_window(ensemble, options, c.data);
  const double R = ensemble.radius, mu_w = ensemble.mu_w;
  // Start l where the deepest point would saturate: sigma = rho g l (1 - e^{-h/l}).
  const double l_start = mu_w > 0.0 ? R / (2.0 * mu_w * 0.5) : 100.0 * R;

  if (options.free_rho && options.density_profile)
    throw std::invalid_argument("--free-rho and --density profile exclude each other");
  const Density density = density_of(ensemble, options.density_profile);
  auto janssen = column("janssen", ensemble, density, l_start);
  if (options.free_rho) {
    janssen->set_bounds("rho", 0.1 * ensemble.rho, 3.0 * ensemble.rho);
    janssen->set_free("rho");
  }
  c.janssen = fit(*janssen, c.data, c.window);
  auto vc = column("vanel-clement", ensemble, density, l_start);
  vc->set_bounds("a", 0.0, std::max(c.window.h_max, 1.0));
  vc->set("a", std::min(0.2 * c.window.h_max, c.window.h_max));
  vc->set_free("a");
  c.vanel_clement = fit(*vc, c.data, c.window);
  read_fitted_parameters(c, ensemble);
  predict(c, ensemble, density);
  fit_apparent_mass(c, ensemble, options, density, l_start);
  plot_curves(c, ensemble, density, l_start, *janssen, *vc);
  measure_wall(c, ensemble);
  detail::assess(c, ensemble, *janssen, *vc, options.verdict);
  c.verdict = c.assessment.verdict;
  c.verdict_reason = c.assessment.reason;
  return c;
}

}  // namespace siloscope::compare

// Fits, predictions and verdict of one sweep point (see analysis.hpp).
#include "siloscope/compare/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <gsl/gsl_rng.h>

#include <cstdio>
#include <memory>
#include <new>

#include "siloscope/continuum/janssen_model.hpp"
#include "siloscope/continuum/k_models.hpp"

namespace siloscope::compare {
namespace {

namespace cn = continuum;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

const FittedParameter& parameter(const FitResult& r, const std::string& name) {
  for (const FittedParameter& p : r.parameters)
    if (p.name == name) return p;
  throw std::logic_error("fit has no parameter " + name);
}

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
  const double grain = e.bead_mass / (std::numbers::pi * std::pow(e.diameter, 3) / 6.0);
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

std::string number(double v, int precision = 3) {
  std::ostringstream out;
  out.precision(precision);
  out << v;
  return out.str();
}

std::string percent(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f%%", 100.0 * v);
  return buffer;
}

// Median over the window's slabs of |tau_rz| / (mu_w sigma_rr) (f) and sigma_rr / sigma_zz
// (k_meas) at the wall, from the given mean profiles.
struct WallRatios {
  double friction = kNaN, k_measured = kNaN;
};
WallRatios wall_ratios(const Ensemble& e, const DepthWindow& window, const std::vector<double>& zz,
                       const std::vector<double>& rr, const std::vector<double>& tz) {
  std::vector<double> f, k;
  for (std::size_t i = 0; i < e.z.size(); ++i) {
    const double h = e.z_surface - e.z[i];
    if (h < window.h_min || h > window.h_max) continue;
    if (zz[i] > 0.0 && rr[i] > 0.0) k.push_back(rr[i] / zz[i]);  // rr = 0: no wall data
    if (rr[i] > 0.0 && e.mu_w > 0.0) f.push_back(std::abs(tz[i]) / (e.mu_w * rr[i]));
  }
  return {median(f), median(k)};
}

// One bootstrap resample's estimates.
struct Resample {
  double rms2 = kNaN, max = kNaN, vc_rms2 = kNaN, a = kNaN, friction = kNaN, k_ratio = kNaN;
};

// The verdict a set of (plausible) values gives; tol2 = tolerance^2.
std::string point_verdict(double rms2, double vc_rms2, double a, const DepthWindow& window,
                          const VerdictRule& rule, double diameter) {
  const double tol2 = rule.tolerance * rule.tolerance;
  if (a - window.h_min >= rule.zone_min_depth * diameter && vc_rms2 <= tol2)
    return "hydrostatic zone";
  return rms2 <= tol2 ? "Janssen holds" : "breaks down";
}

Interval root(Interval squared) {
  auto r = [](double v) { return std::isnan(v) ? v : std::sqrt(std::max(0.0, v)); };
  return {r(squared.value), r(squared.low), r(squared.high)};
}

// Seeds at which the interval, shrinking as 1/sqrt(seeds), would clear the tolerance on the side
// of the estimate.
std::size_t seeds_to_decide(const Interval& d, double tolerance, std::size_t seeds) {
  const double gap = std::abs(d.value - tolerance);
  const double half = d.value <= tolerance ? d.high - d.value : d.value - d.low;
  if (!(gap > 0.0) || !(half > 0.0)) return 0;
  const double n = std::ceil(static_cast<double>(seeds) * std::pow(half / gap, 2));
  return static_cast<std::size_t>(std::clamp(n, static_cast<double>(seeds + 1), 1e6));
}

// The mechanism in words: how much of the wall friction works, how the fitted k compares with
// the measured one, whether the residuals have a shape, the zone, chi2 and AIC.
std::string mechanism(const CaseAnalysis& c, const VerdictRule& rule, double diameter) {
  const Assessment& s = c.assessment;
  std::vector<std::string> parts;
  if (std::isfinite(s.friction.value))
    parts.push_back(s.friction.value >= 0.9 ? "wall friction fully mobilised (" +
                                                  percent(s.friction.value) + ")"
                                            : "wall friction " + percent(s.friction.value) +
                                                  " mobilised");
  if (std::isfinite(s.k_ratio.value) && std::abs(s.k_ratio.value - 1.0) > 0.2)
    parts.push_back("k_fit = " + number(s.k_ratio.value, 2) + " k_meas");
  if (std::isfinite(s.residual_lag1))
    parts.push_back(s.residuals_structured ? "residuals structured (r1 " +
                                                 number(s.residual_lag1, 2) + ")"
                                           : "residuals random");
  const double reach = s.zone_a.value - c.window.h_min;
  if (std::isfinite(reach) && reach >= rule.zone_min_depth * diameter)
    parts.push_back("zone to a = " + number(s.zone_a.value, 2) + " d");
  if (c.janssen.weights == Weights::stderr_given && c.janssen.goodness.chi2_per_dof > rule.chi2_max)
    parts.push_back("misfit beyond the seeds' errors (chi2/dof " +
                    number(c.janssen.goodness.chi2_per_dof, 2) + ")");
  if (s.verdict == "undecided") {
    if (c.ensemble.seeds < 2)
      parts.push_back("one seed, no interval: run >= 3 seeds");
    else if (s.seeds_to_decide > 0)
      parts.push_back("~" + std::to_string(s.seeds_to_decide) + " seeds would likely decide");
    if (!s.leaning.empty()) parts.push_back("leans " + s.leaning);
  }
  if (c.ensemble.seeds < 2 && s.verdict != "undecided") parts.push_back("one seed, no interval");
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}


// The effect-size verdict (docs/physics.md, Verdict): with >= 2 seeds, `rule.resamples` bootstrap
// resamples of the seeds (GSL mt19937, seeded), each averaged and refitted (Janssen and
// Vanel-Clement, the full fit's weights, started from its values); with one seed the fit's own
// deviation against the widened one-seed thresholds.
void assess(CaseAnalysis& c, const Ensemble& e, const cn::JanssenModel& janssen,
            const cn::JanssenModel& vc, const VerdictRule& rule) {
  Assessment& s = c.assessment;
  s.tolerance = rule.tolerance;
  const std::size_t n = e.seeds;
  const ProfileData selected = select(c.data, c.window);
  // Janssen's residuals in depth order, normalised by the weights (relative with one seed).
  {
    std::vector<double> r;
    for (std::size_t i = 0; i < c.janssen.data.size(); ++i) {
      const double scale = selected.sigma.empty() ? std::abs(c.janssen.data[i]) : selected.sigma[i];
      if (scale > 0.0) r.push_back((c.janssen.prediction[i] - c.janssen.data[i]) / scale);
    }
    s.residual_lag1 = lag1_autocorrelation(r);
    s.residuals_structured = s.residual_lag1 > lag1_threshold(r.size());
  }
  const double rms = c.janssen.goodness.rms_relative_deviation;
  const double vc_rms = c.vanel_clement.goodness.rms_relative_deviation;
  const double k_ratio = c.k / c.k_measured;
  const bool seeds_kept = e.sigma_zz_seeds.size() == n && e.sigma_rr_seeds.size() == n &&
                          e.tau_rz_seeds.size() == n && e.z_surface_seeds.size() == n;
  if (n < 2 || !seeds_kept || rule.resamples == 0) {
    s.deviation_rms = {rms, kNaN, kNaN};
    s.deviation_max = {c.janssen.goodness.max_relative_deviation, kNaN, kNaN};
    s.vc_deviation_rms = {vc_rms, kNaN, kNaN};
    s.zone_a = {c.a, kNaN, kNaN};
    s.friction = {c.wall_friction_ratio, kNaN, kNaN};
    s.k_ratio = {k_ratio, kNaN, kNaN};
    // The fit's own 2-sigma error on a stands in for the interval's lower bound.
    const double a_low = std::isfinite(c.a_error) ? c.a - 2.0 * c.a_error : c.a;
    const double f = rule.one_seed_factor;
    if (a_low - c.window.h_min >= rule.zone_min_depth * e.diameter && vc_rms <= rule.tolerance / f)
      s.verdict = "hydrostatic zone";
    else if (rms <= rule.tolerance / f)
      s.verdict = "Janssen holds";
    else if (rms >= rule.tolerance * f)
      s.verdict = "breaks down";
    else
      s.verdict = "undecided";
    s.reason = mechanism(c, rule, e.diameter);
    return;
  }

  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  if (!rng) throw std::bad_alloc();
  gsl_rng_set(rng.get(), static_cast<unsigned long>(rule.bootstrap_seed));
  // Each resample starts at the full fit's values and moves little: CVODE at rtol 1e-7 with a
  // difference step of 1e-3 (error ratio 1e-4, as fit.hpp's rule) resolves a deviation to ~1e-5,
  // far below any tolerance, at a fraction of the full fit's cost.
  FitOptions quick;
  quick.max_iterations = 50;
  quick.xtol = quick.gtol = 1e-7;
  quick.ftol = 1e-10;
  quick.fd_step = 1e-3;
  continuum::SolverOptions solver = janssen.solver_options();
  solver.rtol = 1e-7;
  solver.atol = 1e-10;
  quick.solver = solver;
  std::vector<Resample> resamples;
  std::vector<std::size_t> picks(n);
  const std::size_t slabs = e.z.size();
  for (std::size_t b = 0; b < rule.resamples; ++b) {
    for (std::size_t& p : picks) p = gsl_rng_uniform_int(rng.get(), n);
    ProfileData data = e.profile_of(picks);
    data.sigma = c.data.sigma;  // the full ensemble's weights: the resample varies the mean only
    std::vector<double> zz(slabs, 0.0), rr(slabs, 0.0), tz(slabs, 0.0);
    for (std::size_t p : picks)
      for (std::size_t k = 0; k < slabs; ++k) {
        zz[k] += e.sigma_zz_seeds[p][k] / static_cast<double>(n);
        rr[k] += e.sigma_rr_seeds[p][k] / static_cast<double>(n);
        tz[k] += e.tau_rz_seeds[p][k] / static_cast<double>(n);
      }
    try {
      const FitResult j = fit(janssen, data, c.window, quick);
      const FitResult v = fit(vc, data, c.window, quick);
      const WallRatios wall = wall_ratios(e, c.window, zz, rr, tz);
      Resample r;
      r.rms2 = std::pow(j.goodness.rms_relative_deviation, 2);
      r.max = j.goodness.max_relative_deviation;
      r.vc_rms2 = std::pow(v.goodness.rms_relative_deviation, 2);
      r.a = parameter(v, "a").value;
      r.friction = wall.friction;
      const double l = parameter(j, "l").value;
      r.k_ratio = e.mu_w > 0.0 ? e.radius / (2.0 * e.mu_w * l) / wall.k_measured : kNaN;
      if (std::isfinite(r.rms2) && std::isfinite(r.vc_rms2) && std::isfinite(r.a))
        resamples.push_back(r);
      else
        ++s.failed_resamples;
    } catch (const std::invalid_argument&) {
      ++s.failed_resamples;  // a resample the model cannot take (counted, left out)
    }
  }
  if (resamples.size() < rule.resamples / 2)
    throw std::invalid_argument("the bootstrap over seeds failed for " +
                                std::to_string(s.failed_resamples) + " of " +
                                std::to_string(rule.resamples) + " resamples (" + e.sources.at(0) +
                                "): the seeds' profiles are too different to refit");
  s.resamples = resamples.size();
  auto column = [&](double Resample::*field) {
    std::vector<double> v;
    for (const Resample& r : resamples) v.push_back(r.*field);
    return v;
  };
  const double q = rule.confidence;
  const BootstrapInterval dev =
      bootstrap_interval(rms * rms, column(&Resample::rms2), n, q, true);
  const BootstrapInterval vc_dev =
      bootstrap_interval(vc_rms * vc_rms, column(&Resample::vc_rms2), n, q, true);
  const BootstrapInterval zone = bootstrap_interval(c.a, column(&Resample::a), n, q, true);
  s.deviation_rms = root(dev.interval);
  s.vc_deviation_rms = root(vc_dev.interval);
  s.zone_a = zone.interval;
  s.zone_a.value = std::max(0.0, s.zone_a.value);
  s.zone_a.low = std::max(0.0, s.zone_a.low);
  s.zone_a.high = std::max(0.0, s.zone_a.high);
  {
    std::vector<double> m = column(&Resample::max);
    std::sort(m.begin(), m.end());
    const auto at = [&](double p) { return m[static_cast<std::size_t>(p * (m.size() - 1))]; };
    s.deviation_max = {c.janssen.goodness.max_relative_deviation, at(0.5 * (1 - q)), at(0.5 * (1 + q))};
  }
  std::vector<double> f = column(&Resample::friction), kr = column(&Resample::k_ratio);
  if (std::all_of(f.begin(), f.end(), [](double x) { return std::isfinite(x); }))
    s.friction = bootstrap_interval(c.wall_friction_ratio, f, n, q, false).interval;
  else
    s.friction = {c.wall_friction_ratio, kNaN, kNaN};
  if (std::all_of(kr.begin(), kr.end(), [](double x) { return std::isfinite(x); }))
    s.k_ratio = bootstrap_interval(k_ratio, kr, n, q, false).interval;
  else
    s.k_ratio = {k_ratio, kNaN, kNaN};

  // The verdict from the interval's bounds.
  const double tol = rule.tolerance;
  const bool zone_seen = s.zone_a.low - c.window.h_min >= rule.zone_min_depth * e.diameter;
  if (zone_seen && s.vc_deviation_rms.high <= tol)
    s.verdict = "hydrostatic zone";
  else if (s.deviation_rms.high <= tol)
    s.verdict = "Janssen holds";
  else if (s.deviation_rms.low > tol)
    s.verdict = "breaks down";
  else
    s.verdict = "undecided";
  // Confidence: each resample's plausible values judged by the point rule.
  std::size_t same = 0, holds = 0, zone_count = 0;
  for (std::size_t b = 0; b < resamples.size(); ++b) {
    const std::string v = point_verdict(dev.plausible[b], vc_dev.plausible[b], zone.plausible[b],
                                        c.window, rule, e.diameter);
    same += v == s.verdict;
    holds += v == "Janssen holds";
    zone_count += v == "hydrostatic zone";
  }
  const double total = static_cast<double>(resamples.size());
  if (s.verdict == "undecided") {
    const std::size_t breaks = resamples.size() - holds - zone_count;
    const std::size_t top = std::max({holds, zone_count, breaks});
    s.leaning = top == holds ? "Janssen holds" : top == breaks ? "breaks down" : "hydrostatic zone";
    s.confidence = static_cast<double>(top) / total;
    s.seeds_to_decide = seeds_to_decide(s.deviation_rms, tol, n);
  } else {
    s.confidence = static_cast<double>(same) / total;
  }
  s.reason = mechanism(c, rule, e.diameter);
}

}  // namespace

CaseAnalysis analyze(const Ensemble& ensemble, const AnalysisOptions& options) {
  CaseAnalysis c;
  c.ensemble = ensemble;
  c.data = ensemble.profile();
  if (c.data.depth.empty())
    throw std::invalid_argument(ensemble.sources.at(0) + ": no slab below the free surface");
  if (!c.data.sigma.empty()) {
    // A standard error from two or three seeds is itself uncertain by 50-70 %, and seeds can
    // agree by chance in one slab; keep such a slab from dominating chi2: each error is raised to
    // at least se_floor_fraction |sigma_zz| and, with fewer than 5 seeds, to the profile's median
    // relative error times |sigma_zz|.
    std::vector<double> relative;
    for (std::size_t i = 0; i < c.data.sigma.size(); ++i)
      if (std::abs(c.data.sigma_zz[i]) > 0.0) relative.push_back(c.data.sigma[i] / std::abs(c.data.sigma_zz[i]));
    std::sort(relative.begin(), relative.end());
    const double floor = std::max(options.se_floor_fraction,
                                  ensemble.seeds < 5 && !relative.empty() ? relative[relative.size() / 2] : 0.0);
    double top = 0.0;
    for (double s : c.data.sigma_zz) top = std::max(top, std::abs(s));
    for (std::size_t i = 0; i < c.data.sigma.size(); ++i)
      c.data.sigma[i] = std::max({c.data.sigma[i], floor * std::abs(c.data.sigma_zz[i]), 1e-6 * top, 1e-12});
  }
  const double column_height = ensemble.z_surface;  // the floor is at z = 0
  c.window.h_min = options.window.exclude_top * ensemble.diameter;
  c.window.h_max = column_height - options.window.exclude_bottom * ensemble.diameter;
  std::size_t inside = 0;
  for (double h : c.data.depth) inside += h >= c.window.h_min && h <= c.window.h_max;
  if (inside < 3)
    throw std::invalid_argument(
        "the depth window [" + number(c.window.h_min) + ", " + number(c.window.h_max) +
        "] d of a column " + number(column_height) + " d tall holds " + std::to_string(inside) +
        " slabs, Vanel-Clement needs 3: lower --window-top/--window-bottom, thin the slabs "
        "(--dem-set output.slab_thickness=0.5) or pour more beads (" + ensemble.sources.at(0) + ")");

  const double g = ensemble.gravity, R = ensemble.radius, mu_w = ensemble.mu_w;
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

  // k(mu) predictions, phi = atan(mu_pp): no free parameter.
  for (cn::KModel km : {cn::KModel::jaky, cn::KModel::rankine_active, cn::KModel::walker}) {
    Prediction p;
    p.model = std::string(cn::to_string(km));
    if (km == cn::KModel::walker && mu_w > ensemble.mu_pp) {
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

  // M_app(M_fill): the batch-filling curve if there is one, else the column's own profile with
  // the window mapped to filling masses.
  {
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
          const double area = std::numbers::pi * R * R / g;
          curve.sigma.clear();
          for (double s : c.data.sigma) curve.sigma.push_back(area * s);
        }
        const DepthWindow mass_window{ensemble.filling_mass_at(c.window.h_min),
                                      ensemble.filling_mass_at(c.window.h_max)};
        c.apparent_mass = fit(*m, curve, mass_window, fo);
        c.apparent_mass_source = "column profile";
      }
    } catch (const std::invalid_argument&) {
      c.apparent_mass.reset();  // too few points: reported as absent
      c.apparent_mass_source.clear();
    }
  }

  // Curves for plots, at the fitted values.
  const double h_floor = ensemble.z_surface;
  for (int i = 0; i <= 200; ++i) c.curve_h.push_back(h_floor * i / 200.0);
  apply(c.janssen, *janssen);
  apply(c.vanel_clement, *vc);
  c.curve_names = {"janssen", "vanel-clement"};
  c.curves = {janssen->sigma_zz(c.curve_h), vc->sigma_zz(c.curve_h)};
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
  const WallRatios wall =
      wall_ratios(ensemble, c.window, ensemble.sigma_zz, ensemble.sigma_rr, ensemble.tau_rz);
  c.k_measured = wall.k_measured;
  c.wall_mobilisation = median(mobilisation);
  c.wall_friction_ratio = wall.friction;
  assess(c, ensemble, *janssen, *vc, options.verdict);
  c.verdict = c.assessment.verdict;
  c.verdict_reason = c.assessment.reason;
  return c;
}

}  // namespace siloscope::compare

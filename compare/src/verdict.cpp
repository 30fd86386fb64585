// The verdict of one sweep point: the bootstrap over seeds, the intervals, the verdict and its
// reasons (see verdict.hpp).
#include "verdict.hpp"

#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <new>
#include <stdexcept>

namespace siloscope::compare::detail {
namespace {

namespace cn = continuum;

std::string percent(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f%%", 100.0 * v);
  return buffer;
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
    parts.push_back(s.friction.value >= 0.9
                        ? "wall friction fully mobilised (" + percent(s.friction.value) + ")"
                        : "wall friction " + percent(s.friction.value) + " mobilised");
  if (std::isfinite(s.k_ratio.value) && std::abs(s.k_ratio.value - 1.0) > 0.2)
    parts.push_back("k_fit = " + number(s.k_ratio.value, 2) + " k_meas");
  if (std::isfinite(s.residual_lag1))
    parts.push_back(s.residuals_structured
                        ? "residuals structured (r1 " + number(s.residual_lag1, 2) + ")"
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

// Janssen's residuals in depth order, normalised by the weights (relative with one seed): their
// lag-1 autocorrelation and whether it shows a shape.
void residual_shape(CaseAnalysis& c) {
  Assessment& s = c.assessment;
  const ProfileData selected = select(c.data, c.window);
  std::vector<double> r;
  for (std::size_t i = 0; i < c.janssen.data.size(); ++i) {
    const double scale = selected.sigma.empty() ? std::abs(c.janssen.data[i]) : selected.sigma[i];
    if (scale > 0.0) r.push_back((c.janssen.prediction[i] - c.janssen.data[i]) / scale);
  }
  s.residual_lag1 = lag1_autocorrelation(r);
  s.residuals_structured = s.residual_lag1 > lag1_threshold(r.size());
}

// One seed (or no resampling): the fit's own values against the widened thresholds.
void one_seed_verdict(CaseAnalysis& c, const Ensemble& e, const VerdictRule& rule, double k_ratio) {
  Assessment& s = c.assessment;
  const double rms = c.janssen.goodness.rms_relative_deviation;
  const double vc_rms = c.vanel_clement.goodness.rms_relative_deviation;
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
}

// The resamples' refits, each from a seeded draw of n seeds with repeats; those the models cannot
// take are counted in s.failed_resamples and left out.
std::vector<Resample> resample_fits(CaseAnalysis& c, const Ensemble& e,
                                    const cn::JanssenModel& janssen, const cn::JanssenModel& vc,
                                    const VerdictRule& rule) {
  Assessment& s = c.assessment;
  const std::size_t n = e.seeds;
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
  return resamples;
}

// The intervals from the resamples, and the plausible values of the deviations and of a.
struct Plausible {
  std::vector<double> rms2, vc_rms2, a;
};
Plausible bootstrap_intervals(CaseAnalysis& c, std::size_t n,
                              const std::vector<Resample>& resamples, double q, double k_ratio) {
  Assessment& s = c.assessment;
  auto column = [&](double Resample::*field) {
    std::vector<double> v;
    for (const Resample& r : resamples) v.push_back(r.*field);
    return v;
  };
  const double rms = c.janssen.goodness.rms_relative_deviation;
  const double vc_rms = c.vanel_clement.goodness.rms_relative_deviation;
  const BootstrapInterval dev = bootstrap_interval(rms * rms, column(&Resample::rms2), n, q, true);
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
    s.deviation_max = {c.janssen.goodness.max_relative_deviation, at(0.5 * (1 - q)),
                       at(0.5 * (1 + q))};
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
  return {dev.plausible, vc_dev.plausible, zone.plausible};
}

// The verdict from the interval's bounds; its confidence: each resample's plausible values judged
// by the point rule.
void interval_verdict(CaseAnalysis& c, const Ensemble& e, const VerdictRule& rule,
                      const Plausible& plausible) {
  Assessment& s = c.assessment;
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
  std::size_t same = 0, holds = 0, zone_count = 0;
  const std::size_t resamples = plausible.rms2.size();
  for (std::size_t b = 0; b < resamples; ++b) {
    const std::string v = point_verdict(plausible.rms2[b], plausible.vc_rms2[b], plausible.a[b],
                                        c.window, rule, e.diameter);
    same += v == s.verdict;
    holds += v == "Janssen holds";
    zone_count += v == "hydrostatic zone";
  }
  const double total = static_cast<double>(resamples);
  if (s.verdict == "undecided") {
    const std::size_t breaks = resamples - holds - zone_count;
    const std::size_t top = std::max({holds, zone_count, breaks});
    s.leaning = top == holds ? "Janssen holds" : top == breaks ? "breaks down" : "hydrostatic zone";
    s.confidence = static_cast<double>(top) / total;
    s.seeds_to_decide = seeds_to_decide(s.deviation_rms, tol, e.seeds);
  } else {
    s.confidence = static_cast<double>(same) / total;
  }
}

}  // namespace

void assess(CaseAnalysis& c, const Ensemble& e, const cn::JanssenModel& janssen,
            const cn::JanssenModel& vc, const VerdictRule& rule) {
  Assessment& s = c.assessment;
  s.tolerance = rule.tolerance;
  const std::size_t n = e.seeds;
  residual_shape(c);
  const double k_ratio = c.k / c.k_measured;
  const bool seeds_kept = e.sigma_zz_seeds.size() == n && e.sigma_rr_seeds.size() == n &&
                          e.tau_rz_seeds.size() == n && e.z_surface_seeds.size() == n;
  if (n < 2 || !seeds_kept || rule.resamples == 0) return one_seed_verdict(c, e, rule, k_ratio);
  const std::vector<Resample> resamples = resample_fits(c, e, janssen, vc, rule);
  s.resamples = resamples.size();
  interval_verdict(c, e, rule, bootstrap_intervals(c, n, resamples, rule.confidence, k_ratio));
  s.reason = mechanism(c, rule, e.diameter);
}

}  // namespace siloscope::compare::detail

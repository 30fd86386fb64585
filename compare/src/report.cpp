// Fit-quality table and HDF5 summary (see report.hpp).
#include "siloscope/compare/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "siloscope/dem/hdf5_file.hpp"

namespace siloscope::compare {
namespace {

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string general(double v, int digits = 3) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

std::string with_error(double v, double e, int decimals) {
  return fixed(v, decimals) + " ± " + (std::isfinite(e) ? fixed(e, decimals) : "?");
}

// A fitted parameter with the fit's error; an error beyond the value itself says that the fit
// does not determine it (a flat direction of chi2, whose covariance is not an error bar).
std::string fitted_with_error(double v, double e, int decimals) {
  if (std::isfinite(e) && std::isfinite(v) && e > std::abs(v))
    return fixed(v, decimals) + " (not determined)";
  return with_error(v, e, decimals);
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The row's numbers in the fixed length unit.
struct Row {
  double mu_w, d, r_over_d, seeds, l_over_r, l_over_r_err, k, k_err, a, a_err, chi2_j, chi2_vc,
      delta_aic, rms_j, rms_vc, max_j, k_jaky, k_rankine, k_walker, k_meas, mobilisation, friction_ratio,
      m_app, m_app_err, m_fill, m_sat, m_sat_err, sigma_sat, sigma_sat_err, wall_share,
      wall_share_err, pair_share, pair_share_err, balance;
  bool sat_extrapolated = false;  // l beyond the fitted depth: sigma_sat is an extrapolation
  std::string weights, verdict, leaning, reason;
  // The assessment, lengths in the fixed unit.
  double confidence, seeds_to_decide, resamples;
  Interval dev, dev_max, vc_dev, zone_a, friction, k_ratio;
  double lag1;
};

Row row_of(const PointResult& p) {
  const CaseAnalysis& c = p.analysis;
  const Ensemble& e = c.ensemble;
  const double d = p.diameter, d3 = d * d * d;
  Row r{};
  r.mu_w = p.mu_w;
  r.d = d;
  r.r_over_d = e.radius;
  r.seeds = static_cast<double>(e.seeds);
  r.l_over_r = c.l / e.radius;
  r.l_over_r_err = c.l_error / e.radius;
  r.k = c.k;
  r.k_err = c.k_error;
  r.a = c.a * d;
  r.a_err = c.a_error * d;
  r.chi2_j = c.janssen.goodness.chi2_per_dof;
  r.chi2_vc = c.vanel_clement.goodness.chi2_per_dof;
  r.delta_aic = c.delta_aic;
  r.rms_j = c.janssen.goodness.rms_relative_deviation;
  r.rms_vc = c.vanel_clement.goodness.rms_relative_deviation;
  r.max_j = c.janssen.goodness.max_relative_deviation;
  r.k_jaky = r.k_rankine = r.k_walker = std::nan("");
  for (const Prediction& q : c.predictions) {
    if (!q.defined) continue;
    if (q.model == "jaky") r.k_jaky = q.k;
    if (q.model == "rankine-active") r.k_rankine = q.k;
    if (q.model == "walker") r.k_walker = q.k;
  }
  r.k_meas = c.k_measured;
  r.mobilisation = c.wall_mobilisation;
  r.friction_ratio = c.wall_friction_ratio;
  r.m_app = e.m_app * d3;
  r.m_app_err = e.m_app_se * d3;
  r.m_fill = e.m_fill * d3;
  r.m_sat = r.m_sat_err = r.sigma_sat = r.sigma_sat_err = std::nan("");
  if (c.apparent_mass) {
    for (const FittedParameter& q : c.apparent_mass->parameters)
      if (q.name == "l") {
        const double area_rho = e.rho * M_PI * e.radius * e.radius;
        r.m_sat = area_rho * q.value * d3;
        r.m_sat_err = area_rho * q.uncertainty * d3;
        // Saturation stress rho g l (g = 1) in the fixed unit: stress scales as d.
        r.sigma_sat = e.rho * q.value * p.diameter;
        r.sigma_sat_err = e.rho * q.uncertainty * p.diameter;
        r.sat_extrapolated = q.value > c.window.h_max;
      }
  }
  r.wall_share = e.wall_coulomb_share;
  r.wall_share_err = e.wall_coulomb_share_se;
  r.pair_share = e.pair_coulomb_share;
  r.pair_share_err = e.pair_coulomb_share_se;
  r.balance = e.balance_rms;
  r.weights = std::string(to_string(c.janssen.weights));
  const Assessment& s = c.assessment;
  r.verdict = s.verdict;
  r.leaning = s.leaning;
  r.reason = s.reason;
  r.confidence = s.confidence;
  r.seeds_to_decide = static_cast<double>(s.seeds_to_decide);
  r.resamples = static_cast<double>(s.resamples);
  r.dev = s.deviation_rms;
  r.dev_max = s.deviation_max;
  r.vc_dev = s.vc_deviation_rms;
  r.zone_a = {s.zone_a.value * d, s.zone_a.low * d, s.zone_a.high * d};
  r.friction = s.friction;
  r.k_ratio = s.k_ratio;
  r.lag1 = s.residual_lag1;
  return r;
}

std::string interval_text(const Interval& v, double scale, int decimals, const char* unit = "") {
  std::string out = fixed(scale * v.value, decimals) + unit;
  if (v.has_interval())
    out += " [" + fixed(scale * v.low, decimals) + ", " + fixed(scale * v.high, decimals) + "]";
  return out;
}

std::string verdict_text(const Row& r) {
  return r.verdict == "undecided" && !r.leaning.empty() ? r.verdict + " (leans " + r.leaning + ")"
                                                        : r.verdict;
}

std::string csv_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::vector<std::string> context_lines(const std::vector<PointResult>& rows,
                                       const ReportContext& x) {
  std::vector<std::string> lines;
  std::size_t seeds = rows.empty() ? 0 : rows.front().analysis.ensemble.seeds;
  const bool stderr_weights =
      !rows.empty() && rows.front().analysis.janssen.weights == Weights::stderr_given;
  lines.push_back("profiles at the end of stage '" + x.stage + "'" +
                  (x.average_time > 0 ? " (averaged over its last " + general(x.average_time) + " tau)"
                                      : " (its last sample)") +
                  "; " + x.packing_note + "; scaling: " + x.scaling);
  lines.push_back("depth window: from " + general(x.window.exclude_top) +
                  " d below the free surface to " + general(x.window.exclude_bottom) +
                  " d above the floor (--window-top, --window-bottom); free surface where phi falls to " +
                  general(x.surface_fraction) + " of its bulk value; " +
                  (x.density_profile ? std::string("rho(h) = phi(h) 6/pi m/d^3 measured (--density profile)")
                                     : "rho = phi_bulk 6/pi m/d^3" +
                                           std::string(x.free_rho ? " (start; free in Janssen)" : " (fixed)")));
  lines.push_back(
      stderr_weights
          ? "weights: standard errors of the " + std::to_string(seeds) +
                "-seed ensemble, raised to at least " + general(100 * x.se_floor_fraction) +
                "% of sigma_zz" + (seeds < 5 ? " and to the profile's median relative error times sigma_zz (< 5 seeds)" : "")
          : "weights: residual-scaled (one seed: chi2/dof is in (m g/d^2)^2, not a chi-square)");
  const std::size_t resamples = rows.empty() ? 0 : rows.front().analysis.assessment.resamples;
  lines.push_back(
      "verdict (docs/physics.md): RMS relative deviation of the Janssen fit over the window, " +
      (seeds >= 2 ? "bias-corrected for the seeds' noise, with a " + general(100 * x.rule.confidence) +
                        "% interval from " + std::to_string(resamples) +
                        " bootstrap resamples of the seeds (seed " +
                        std::to_string(x.rule.bootstrap_seed) + ")"
                  : std::string("one seed: no interval")) +
      ", against the tolerance " + general(100 * x.rule.tolerance) + "% (--tolerance): " +
      (seeds >= 2 ? "'Janssen holds' if the upper bound is within it, 'breaks down' if the lower "
                    "bound is beyond it, else 'undecided'"
                  : "'Janssen holds' at <= " + general(100 * x.rule.tolerance / x.rule.one_seed_factor) +
                        "%, 'breaks down' at >= " +
                        general(100 * x.rule.tolerance * x.rule.one_seed_factor) +
                        "%, else 'undecided'") +
      "; 'hydrostatic zone' if the lower bound of Vanel-Clement's a reaches " +
      general(x.rule.zone_min_depth) +
      " d into the window (--zone-min) and its deviation is within the tolerance; confidence = "
      "share of resamples giving the same verdict (for 'undecided': the share of its leaning); "
      "chi2/dof and dAIC are reported, not decisive");
  lines.push_back("units: d is the bead diameter in the fixed length unit; a in that unit; "
                  "k = R/(2 mu_w l); k meas = median sigma_rr/sigma_zz at the wall; f wall = median "
                  "|tau_rz|/(mu_w sigma_rr) at the wall (Janssen: 1; fitted k ~ f k meas); "
                  "M in units of the d = 1 bead mass; sigma_sat = rho g l (m g/d^2 of the d = 1 bead), from "
                  "the apparent-mass fit ('(l > column)': not saturated, l beyond the fitted depth); "
                  "a '(not determined)': the Vanel-Clement fit's error on a exceeds a (the fit hardly "
                  "depends on it; 'a (d)' gives the seeds' bootstrap interval); Coulomb wall/pair = share of cylinder / particle-particle "
                  "contacts with |F_t| >= (1 - 1e-3) mu |F_n|; errors are standard errors over seeds; [low, high] are bootstrap intervals; r1 = lag-1 "
                  "autocorrelation of Janssen's normalised residuals (structured above -1/n + "
                  "1.645/sqrt(n))");
  lines.insert(lines.end(), x.notes.begin(), x.notes.end());
  return lines;
}

Format parse_format(std::string_view name) {
  if (name == "markdown" || name == "md") return Format::markdown;
  if (name == "csv") return Format::csv;
  if (name == "json") return Format::json;
  throw std::invalid_argument("--format '" + std::string(name) + "': use markdown, csv or json");
}

std::string_view extension(Format format) {
  switch (format) {
    case Format::csv:
      return "csv";
    case Format::json:
      return "json";
    default:
      return "md";
  }
}

// Every number of a table row by name, as the JSON rows and the HDF5 summary's attributes give
// them.
std::vector<std::pair<const char*, double>> row_numbers(const Row& r, const PointResult& p) {
  const CaseAnalysis& c = p.analysis;
  return {
      {"mu_w", r.mu_w},
      {"d", r.d},
      {"R_over_d", r.r_over_d},
      {"seeds", r.seeds},
      {"l_over_R", r.l_over_r},
      {"l_over_R_err", r.l_over_r_err},
      {"k", r.k},
      {"k_err", r.k_err},
      {"a", r.a},
      {"a_err", r.a_err},
      {"chi2dof_janssen", r.chi2_j},
      {"chi2dof_vc", r.chi2_vc},
      {"delta_aic", r.delta_aic},
      {"rms_janssen", r.rms_j},
      {"rms_vc", r.rms_vc},
      {"max_rel_janssen", r.max_j},
      {"k_jaky", r.k_jaky},
      {"k_rankine_active", r.k_rankine},
      {"k_walker", r.k_walker},
      {"k_measured", r.k_meas},
      {"wall_mobilisation", r.mobilisation},
      {"wall_friction_ratio", r.friction_ratio},
      {"m_app", r.m_app},
      {"m_app_err", r.m_app_err},
      {"m_fill", r.m_fill},
      {"m_sat", r.m_sat},
      {"m_sat_err", r.m_sat_err},
      {"sigma_sat", r.sigma_sat},
      {"sigma_sat_err", r.sigma_sat_err},
      {"wall_coulomb_share", r.wall_share},
      {"wall_coulomb_share_err", r.wall_share_err},
      {"pair_coulomb_share", r.pair_share},
      {"pair_coulomb_share_err", r.pair_share_err},
      {"balance_rms", r.balance},
      {"verdict_confidence", r.confidence},
      {"deviation_rms", r.dev.value},
      {"deviation_rms_low", r.dev.low},
      {"deviation_rms_high", r.dev.high},
      {"deviation_max", r.dev_max.value},
      {"deviation_max_low", r.dev_max.low},
      {"deviation_max_high", r.dev_max.high},
      {"vc_deviation_rms", r.vc_dev.value},
      {"vc_deviation_rms_low", r.vc_dev.low},
      {"vc_deviation_rms_high", r.vc_dev.high},
      {"zone_a", r.zone_a.value},
      {"zone_a_low", r.zone_a.low},
      {"zone_a_high", r.zone_a.high},
      {"wall_friction_low", r.friction.low},
      {"wall_friction_high", r.friction.high},
      {"k_ratio", r.k_ratio.value},
      {"k_ratio_low", r.k_ratio.low},
      {"k_ratio_high", r.k_ratio.high},
      {"residual_lag1", r.lag1},
      {"seeds_to_decide", r.seeds_to_decide},
      {"resamples", r.resamples},
      {"z_surface", c.ensemble.z_surface * p.diameter},
      {"phi_bulk", c.ensemble.phi_bulk},
      {"h_min", c.window.h_min * p.diameter},
      {"h_max", c.window.h_max * p.diameter}};
}

std::vector<TextTable> table_cells(const std::vector<PointResult>& points) {
  TextTable verdicts{{"mu_w", "d", "seeds", "verdict", "confidence", "RMS deviation", "max deviation",
                      "f wall", "k_fit/k_meas", "a (d)", "r1", "chi2/dof J", "dAIC", "reason"},
                     {true, true, true, false, true, false, false, false, false, false, true, true,
                      true, false},
                     {}};
  TextTable values{{"mu_w", "d", "R/d", "l/R", "k", "a", "chi2/dof VC", "RMS VC", "k Jaky",
                    "k Rankine", "k Walker", "k meas", "M_app/M_fill", "sigma_sat", "Coulomb wall",
                    "Coulomb pair"},
                   {true, true, true, false, false, false, true, true, true, true, true, true,
                    false, false, false, false},
                   {}};
  for (const PointResult& p : points) {
    const Row r = row_of(p);
    verdicts.rows.push_back(
        {general(r.mu_w), general(r.d), general(r.seeds), verdict_text(r),
         std::isfinite(r.confidence) ? fixed(100 * r.confidence, 0) + "%" : std::string("n/a"),
         interval_text(r.dev, 100, 1, "%"), interval_text(r.dev_max, 100, 1, "%"),
         interval_text(r.friction, 1, 2), interval_text(r.k_ratio, 1, 2),
         interval_text(r.zone_a, 1, 1), fixed(r.lag1, 2), general(r.chi2_j), fixed(r.delta_aic, 1),
         r.reason});
    values.rows.push_back(
        {general(r.mu_w), general(r.d), general(r.r_over_d),
         with_error(r.l_over_r, r.l_over_r_err, 2), with_error(r.k, r.k_err, 2),
         fitted_with_error(r.a, r.a_err, 1), general(r.chi2_vc), interval_text(r.vc_dev, 100, 1, "%"),
         fixed(r.k_jaky, 2), fixed(r.k_rankine, 2),
         std::isnan(r.k_walker) ? "n/a" : fixed(r.k_walker, 2), fixed(r.k_meas, 2),
         with_error(r.m_app / r.m_fill, r.m_app_err / r.m_fill, 3),
         r.sat_extrapolated ? std::string("(l > column)")
                            : with_error(r.sigma_sat, r.sigma_sat_err, 2),
         with_error(r.wall_share, r.wall_share_err, 3),
         with_error(r.pair_share, r.pair_share_err, 4)});
  }
  return {verdicts, values};
}

std::string format_table(const std::vector<PointResult>& points, const ReportContext& context,
                         Format format) {
  std::vector<Row> rows;
  for (const PointResult& p : points) rows.push_back(row_of(p));
  const std::vector<std::string> lines = context_lines(points, context);
  std::ostringstream out;
  if (format == Format::markdown) {
    for (const std::string& l : lines) out << "> " << l << "\n";
    for (const TextTable& t : table_cells(points)) {
      out << "\n|";
      for (const std::string& h : t.header) out << " " << h << " |";
      out << "\n|";
      for (bool right : t.right_aligned) out << (right ? "---:|" : "---|");
      out << "\n";
      for (const auto& cells : t.rows) {
        out << "|";
        for (const std::string& c : cells) out << " " << c << " |";
        out << "\n";
      }
    }
    return out.str();
  }
  if (format == Format::csv) {
    for (const std::string& l : lines) out << "# " << l << "\n";
    out << "mu_w,d,R_over_d,seeds,l_over_R,l_over_R_err,k,k_err,a,a_err,chi2dof_janssen,"
           "chi2dof_vc,delta_aic,rms_janssen,rms_vc,max_rel_janssen,k_jaky,k_rankine_active,"
           "k_walker,k_measured,wall_mobilisation,wall_friction_ratio,m_app,m_app_err,m_fill,m_sat,m_sat_err,"
           "sigma_sat,sigma_sat_err,wall_coulomb_share,wall_coulomb_share_err,pair_coulomb_share,"
           "pair_coulomb_share_err,balance_rms,weights,verdict,verdict_confidence,deviation_rms,"
           "deviation_rms_low,deviation_rms_high,deviation_max,deviation_max_low,"
           "deviation_max_high,vc_deviation_rms,vc_deviation_rms_low,vc_deviation_rms_high,"
           "zone_a,zone_a_low,zone_a_high,wall_friction_low,wall_friction_high,k_ratio,"
           "k_ratio_low,k_ratio_high,residual_lag1,seeds_to_decide,resamples,leaning,reason\n";
    for (const Row& r : rows) {
      for (double v : {r.mu_w, r.d, r.r_over_d, r.seeds, r.l_over_r, r.l_over_r_err, r.k, r.k_err,
                       r.a, r.a_err, r.chi2_j, r.chi2_vc, r.delta_aic, r.rms_j, r.rms_vc, r.max_j,
                       r.k_jaky, r.k_rankine, r.k_walker, r.k_meas, r.mobilisation,
                       r.friction_ratio, r.m_app,
                       r.m_app_err, r.m_fill, r.m_sat, r.m_sat_err, r.sigma_sat, r.sigma_sat_err,
                       r.wall_share, r.wall_share_err, r.pair_share, r.pair_share_err, r.balance})
        out << general(v, 6) << ",";
      out << r.weights << "," << r.verdict;
      for (double v : {r.confidence, r.dev.value, r.dev.low, r.dev.high, r.dev_max.value,
                       r.dev_max.low, r.dev_max.high, r.vc_dev.value, r.vc_dev.low, r.vc_dev.high,
                       r.zone_a.value, r.zone_a.low, r.zone_a.high, r.friction.low,
                       r.friction.high, r.k_ratio.value, r.k_ratio.low, r.k_ratio.high, r.lag1,
                       r.seeds_to_decide, r.resamples})
        out << "," << general(v, 6);
      out << "," << r.leaning << "," << csv_string(r.reason) << "\n";
    }
    return out.str();
  }
  out << "{\n  \"context\": [";
  for (std::size_t i = 0; i < lines.size(); ++i) out << (i ? ", " : "") << json_string(lines[i]);
  out << "],\n  \"rows\": [";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const PointResult& p = points[i];
    out << (i ? "," : "") << "\n    {";
    const auto fields = row_numbers(r, p);
    for (const auto& [name, value] : fields) out << "\"" << name << "\": " << json_number(value) << ", ";
    const CaseAnalysis& c = p.analysis;
    out << "\"janssen_status\": " << json_string(c.janssen.status)
        << ", \"janssen_iterations\": " << c.janssen.iterations
        << ", \"vc_status\": " << json_string(c.vanel_clement.status)
        << ", \"vc_iterations\": " << c.vanel_clement.iterations
        << ", \"aic_janssen\": " << json_number(c.janssen.goodness.aic)
        << ", \"bic_janssen\": " << json_number(c.janssen.goodness.bic)
        << ", \"aic_vc\": " << json_number(c.vanel_clement.goodness.aic)
        << ", \"bic_vc\": " << json_number(c.vanel_clement.goodness.bic)
        << ", \"m_sat_source\": " << json_string(c.apparent_mass_source)
        << ", \"weights\": " << json_string(r.weights) << ", \"verdict\": " << json_string(r.verdict)
        << ", \"leaning\": " << json_string(r.leaning)
        << ", \"reason\": " << json_string(r.reason) << ", \"cases\": [";
    for (std::size_t k = 0; k < p.case_keys.size(); ++k)
      out << (k ? ", " : "") << json_string(p.case_keys[k]);
    out << "]}";
  }
  out << "\n  ]\n}\n";
  return out.str();
}

void write_summary(const std::filesystem::path& path, const std::vector<PointResult>& points,
                   const ReportContext& context) {
  namespace h5 = dem::h5;
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    h5::File f = h5::File::create(temporary.string());
    f.make_group("/context");
    f.attribute("/context", "description", context_lines(points, context));
    f.write_string("/table_markdown", format_table(points, context, Format::markdown));
    f.write_string("/table_csv", format_table(points, context, Format::csv));
    f.make_group("/points");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const PointResult& p = points[i];
      const CaseAnalysis& c = p.analysis;
      const Row r = row_of(p);
      char name[32];
      std::snprintf(name, sizeof name, "/points/%03zu", i);
      const std::string g = name;
      f.make_group(g);
      f.attribute(g, "verdict", r.verdict);
      f.attribute(g, "verdict_reason", r.reason);
      f.attribute(g, "leaning", r.leaning.empty() ? std::string("-") : r.leaning);
      f.attribute(g, "weights", r.weights);
      f.attribute(g, "cases", p.case_keys.empty() ? std::vector<std::string>{""} : p.case_keys);
      f.attribute(g, "sources", c.ensemble.sources);
      const auto attrs = row_numbers(r, p);
      for (const auto& [key, value] : attrs) f.attribute(g, key, value);
      // Profiles in the fixed unit: h x d, stress x d.
      auto scaled = [](std::vector<double> v, double s) {
        for (double& x : v) x *= s;
        return v;
      };
      const hsize_t n = c.data.depth.size();
      f.write(g + "/h", scaled(c.data.depth, p.diameter), {n});
      f.write(g + "/sigma_zz", scaled(c.data.sigma_zz, p.diameter), {n});
      if (!c.data.sigma.empty()) f.write(g + "/sigma_zz_se", scaled(c.data.sigma, p.diameter), {n});
      f.write(g + "/curve_h", scaled(c.curve_h, p.diameter), {c.curve_h.size()});
      for (std::size_t m = 0; m < c.curves.size(); ++m)
        f.write(g + "/curve_" + c.curve_names[m], scaled(c.curves[m], p.diameter), {c.curve_h.size()});
      auto fit_group = [&](const std::string& where, const FitResult& fr) {
        f.make_group(where);
        f.attribute(where, "model", fr.model);
        f.attribute(where, "status", fr.status);
        f.attribute(where, "weights", std::string(to_string(fr.weights)));
        f.attribute(where, "iterations", static_cast<double>(fr.iterations));
        f.attribute(where, "converged", fr.converged ? 1.0 : 0.0);
        const std::pair<const char*, double> g2[] = {
            {"chi2", fr.goodness.chi2}, {"dof", static_cast<double>(fr.goodness.dof)},
            {"chi2_per_dof", fr.goodness.chi2_per_dof},
            {"rms_relative_deviation", fr.goodness.rms_relative_deviation},
            {"max_relative_deviation", fr.goodness.max_relative_deviation},
            {"aic", fr.goodness.aic}, {"bic", fr.goodness.bic}};
        for (const auto& [key, value] : g2) f.attribute(where, key, value);
        for (const FittedParameter& q : fr.parameters) {
          f.attribute(where, q.name + "_own_units", q.value);
          f.attribute(where, q.name + "_err_own_units", q.uncertainty);
        }
      };
      fit_group(g + "/janssen", c.janssen);
      fit_group(g + "/vanel_clement", c.vanel_clement);
      if (c.apparent_mass) {
        fit_group(g + "/apparent_mass", *c.apparent_mass);
        f.attribute(g + "/apparent_mass", "source", c.apparent_mass_source);
      }
      for (const Prediction& q : c.predictions)
        if (q.defined) fit_group(g + "/prediction_" + q.model, q.score);
    }
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace siloscope::compare

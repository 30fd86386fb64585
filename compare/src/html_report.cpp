// The HTML report (see html_report.hpp).
#include "siloscope/compare/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "number_text.hpp"
#include "siloscope/compare/plots.hpp"
#include "siloscope/dem/version.hpp"

namespace siloscope::compare {
namespace fs = std::filesystem;
namespace {

std::string g3(double v) { return number_text(v, 3, "n/a"); }

std::string percent(double v) { return number_text(100 * v, 3, nullptr) + " %"; }

std::string shell_quote(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789-_./=:,+@%") == std::string::npos)
    return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The colours and dashes of plots.cpp's gnuplot figures, so the two read alike.
struct Look {
  const char* colour;
  const char* dash;
};
constexpr Look kData{"#000000", ""}, kHydrostatic{"#7f7f7f", ""};
constexpr Look kModels[] = {{"#d62728", ""},
                            {"#1f77b4", "7 4"},
                            {"#2ca02c", "2 3"},
                            {"#9467bd", "8 3 2 3"},
                            {"#ff7f0e", "10 4"}};

std::string point_heading(std::size_t index, const PointResult& p) {
  return "Point " + std::to_string(index + 1) + ": mu_w = " + g3(p.mu_w) +
         ", d = " + g3(p.diameter) + ", R/d = " + g3(p.analysis.ensemble.radius);
}

// The verdict with the number it rests on, e.g. "breaks down: RMS deviation 10.7 % [9.4, 11.2]".
std::string verdict_line(const PointResult& p) {
  const Assessment& s = p.analysis.assessment;
  std::string out = p.analysis.verdict;
  if (out == "undecided" && !s.leaning.empty()) out += " (leans " + s.leaning + ")";
  char deviation[96];
  if (s.deviation_rms.has_interval())
    std::snprintf(deviation, sizeof deviation, ": RMS deviation from Janssen %.1f %% [%.1f, %.1f]",
                  100 * s.deviation_rms.value, 100 * s.deviation_rms.low,
                  100 * s.deviation_rms.high);
  else
    std::snprintf(deviation, sizeof deviation, ": RMS deviation from Janssen %.1f %% (one seed)",
                  100 * s.deviation_rms.value);
  return out + deviation;
}

std::string verdict_rule_in_words(const ReportContext& x, std::size_t seeds) {
  const VerdictRule& r = x.rule;
  std::ostringstream out;
  out << "<p>Each point's verdict rests on one number: how far the measured stress profile "
         "departs, on average over the fit window, from the best Janssen curve (the RMS relative "
         "deviation, with the seeds' own noise taken out). ";
  if (seeds >= 2)
    out << "The seeds are resampled " << r.resamples
        << " times (a bootstrap) to give that number a " << g3(100 * r.confidence)
        << " % interval. <b>Janssen holds</b> when the whole interval lies "
        << "within the tolerance of " << percent(r.tolerance) << "; it <b>breaks down</b> when the "
        << "whole interval lies beyond it; otherwise the point is <b>undecided</b>, and the table "
        << "says which way most resamples lean and how many seeds would likely decide it. ";
  else
    out << "With one seed there is no interval: <b>Janssen holds</b> at a deviation of at most "
        << percent(r.tolerance / r.one_seed_factor) << ", it <b>breaks down</b> at "
        << percent(r.tolerance * r.one_seed_factor) << " or more, and in between the point is "
        << "<b>undecided</b>. ";
  out << "A <b>hydrostatic zone</b> (Vanel-Clement: the top of the column weighs on the floor as a "
         "fluid would, down to a depth a) is reported when a reaches at least "
      << g3(r.zone_min_depth) << " d into the window with that confidence and Vanel-Clement fits "
      << "within the tolerance. The chi2/dof and AIC differences are shown and named in the "
         "reason, but never decide alone.</p>\n";
  return out.str();
}

std::string table_html(const TextTable& t, const char* caption) {
  std::ostringstream out;
  out << "<table>\n<caption>" << caption << "</caption>\n<thead><tr>";
  for (const std::string& h : t.header) out << "<th>" << xml_escape(h) << "</th>";
  out << "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    out << "<tr>";
    for (std::size_t k = 0; k < row.size(); ++k)
      out << (k < t.right_aligned.size() && t.right_aligned[k] ? "<td class=\"num\">" : "<td>")
          << xml_escape(row[k]) << "</td>";
    out << "</tr>\n";
  }
  out << "</tbody>\n</table>\n";
  return out.str();
}

constexpr const char* kStyle =
    R"(body { font-family: sans-serif; max-width: 64rem; margin: 1.5rem auto; padding: 0 1rem; color: #222; line-height: 1.4; }
h1 { font-size: 1.5rem; } h2 { font-size: 1.2rem; margin-top: 2rem; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.05rem; }
pre { background: #f4f4f4; padding: 0.6rem; overflow-x: auto; white-space: pre-wrap; }
table { border-collapse: collapse; font-size: 0.8rem; margin: 0.8rem 0; display: block; overflow-x: auto; }
caption { text-align: left; font-weight: bold; padding: 0.3rem 0; }
th, td { border: 1px solid #ccc; padding: 0.2rem 0.4rem; vertical-align: top; }
th { background: #eee; } td.num { text-align: right; white-space: nowrap; }
dl { display: grid; grid-template-columns: max-content auto; gap: 0.2rem 1rem; } dt { font-weight: bold; } dd { margin: 0; }
figure { margin: 0.5rem 0 1.5rem; } figcaption { font-size: 0.85rem; color: #444; max-width: 760px; }
svg { display: block; font-family: sans-serif; font-size: 12px; }
svg .grid { stroke: #e4e4e4; } svg .axis-label { font-size: 13px; } svg .title { font-size: 13px; font-weight: bold; }
.context { font-size: 0.85rem; color: #444; }
)";

// Sets the number of figures and of those laid out with a non-zero size on <body>
// (data-figures, data-figures-sized): the page's own account that it rendered.
constexpr const char* kScript = R"(<script>
(function () {
  var figures = document.querySelectorAll('svg'), sized = 0;
  for (var i = 0; i < figures.length; ++i) {
    var box = figures[i].getBoundingClientRect();
    if (box.width > 0 && box.height > 0) ++sized;
  }
  document.body.setAttribute('data-figures', String(figures.length));
  document.body.setAttribute('data-figures-sized', String(sized));
})();
</script>
)";

// The claims' section: one row per claim, every cell escaped.
std::string claims_html(const std::vector<ClaimRow>& claims) {
  std::ostringstream out;
  out << "<h2 id=\"claims\">The paper's claims</h2>\n<table class=\"claims\">\n"
      << "<caption>Each claim, what was measured (mean ± standard error over seeds [95 % "
      << "interval]) and the verdict</caption>\n<thead><tr><th>#</th><th>claim</th><th>numbers</th>"
      << "<th>verdict</th><th>why</th></tr></thead>\n<tbody>\n";
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const ClaimRow& c = claims[i];
    out << "<tr><td class=\"num\">" << i + 1 << "</td><td>" << xml_escape(c.claim) << "</td><td>"
        << xml_escape(c.numbers) << "</td><td><b>" << xml_escape(c.verdict) << "</b></td><td>"
        << xml_escape(c.why) << "</td></tr>\n";
  }
  out << "</tbody>\n</table>\n";
  return out.str();
}

}  // namespace

Provenance this_build(int argc, const char* const* argv) {
  Provenance p;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) p.command_line += ' ';
    p.command_line += shell_quote(argv[i]);
  }
  p.version = std::string(dem::kVersion);
  p.results_revision = dem::kResultsRevision;
#if defined(__clang__)
  p.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  p.compiler = "g++ " __VERSION__;
#else
  p.compiler = "unknown";
#endif
  return p;
}

Chart profile_chart(const PointResult& point, std::size_t index) {
  const CaseAnalysis& c = point.analysis;
  const Ensemble& e = c.ensemble;
  const double d = point.diameter;
  const ProfileData raw = e.profile();  // the seeds' own standard errors, before any floor
  Chart chart;
  chart.id = "point" + std::to_string(index);
  chart.title = verdict_line(point);

  ChartPanel profile;
  profile.height = 400;
  profile.x_label = "depth h below the free surface (d)";
  profile.y_label = "vertical stress σzz (m g/d²)";
  profile.x_max = std::max(e.z_surface * d, c.data.depth.empty() ? 1.0 : c.data.depth.back() * d);
  profile.x_marks = {c.window.h_min * d, c.window.h_max * d};
  ChartSeries data;
  data.label = e.seeds >= 2 ? "mean of " + std::to_string(e.seeds) + " seeds ± standard error"
                            : std::string("one seed (no error bar)");
  data.colour = kData.colour;
  data.line = false;
  data.markers = true;
  double top = 0;
  for (std::size_t k = 0; k < c.data.depth.size(); ++k) {
    const double se = raw.sigma.size() == c.data.depth.size() ? raw.sigma[k] : 0.0;
    data.x.push_back(c.data.depth[k] * d);
    data.y.push_back(c.data.sigma_zz[k] * d);
    data.error.push_back(se * d);
    if (std::isfinite(c.data.sigma_zz[k])) top = std::max(top, (c.data.sigma_zz[k] + se) * d);
  }
  ChartSeries hydrostatic;
  hydrostatic.label = "hydrostatic ρ g h";
  hydrostatic.colour = kHydrostatic.colour;
  for (double h : c.curve_h) {
    hydrostatic.x.push_back(h * d);
    hydrostatic.y.push_back(e.rho * e.gravity * h * d);
  }
  profile.series.push_back(hydrostatic);
  for (std::size_t m = 0; m < c.curves.size(); ++m) {
    const Look look = kModels[std::min(m, std::size(kModels) - 1)];
    std::string label =
        m == 0   ? "Janssen fit, l = " + g3(c.l * d) + " d"
        : m == 1 ? "Vanel-Clement fit, a = " + g3(c.a * d) + " d, l = " + g3(c.l_vc * d) + " d"
                 : c.curve_names[m] + " k = R/(2 mu_w l) predicted";
    ChartSeries s;
    s.label = label;
    s.colour = look.colour;
    s.dash = look.dash;
    for (std::size_t k = 0; k < c.curve_h.size(); ++k) {
      s.x.push_back(c.curve_h[k] * d);
      s.y.push_back(c.curves[m][k] * d);
    }
    profile.series.push_back(s);
  }
  profile.series.push_back(data);
  // Room above the data for the legend in the top left, where the curves (0 at h = 0) are not.
  profile.y_max = top > 0 ? 1.45 * top : 1.0;

  ChartPanel residuals;
  residuals.height = 220;
  residuals.x_label = profile.x_label;
  residuals.y_label = c.data.sigma.empty() ? "(data − fit) / data" : "(data − fit) / fit weight";
  residuals.x_min = profile.x_min;
  residuals.x_max = profile.x_max;
  residuals.x_marks = profile.x_marks;
  residuals.zero_line = true;
  const FitResiduals r = fit_residuals(c);
  const std::vector<double>* values[] = {&r.janssen, &r.vanel_clement};
  const char* names[] = {"Janssen", "Vanel-Clement"};
  double extent = 0;
  for (int m = 0; m < 2; ++m) {
    ChartSeries s;
    s.label = names[m];
    s.colour = kModels[m].colour;
    s.dash = kModels[m].dash;
    s.markers = true;
    s.y = *values[m];
    for (double h : r.h) s.x.push_back(h * d);
    for (double v : s.y)
      if (std::isfinite(v)) extent = std::max(extent, std::abs(v));
    residuals.series.push_back(s);
  }
  residuals.y_max = extent > 0 ? 1.15 * extent : 1.0;
  residuals.y_min = -residuals.y_max;
  residuals.legend = false;  // the two fits keep their colours from the panel above
  chart.panels = {profile, residuals};
  return chart;
}

std::string html_report(const std::vector<PointResult>& rows, const ReportContext& context,
                        const Provenance& provenance, const std::vector<ClaimRow>& claims) {
  const std::size_t seeds = rows.empty() ? 0 : rows.front().analysis.ensemble.seeds;
  const std::vector<std::string> lines = context_lines(rows, context);
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>Siloscope compare: " << rows.size() << (rows.size() == 1 ? " point" : " points")
      << "</title>\n<style>\n"
      << kStyle << "</style>\n</head>\n<body>\n"
      << "<h1>Silo stress profiles against Janssen-type continuum theory</h1>\n";

  out << "<h2 id=\"provenance\">What made this page</h2>\n<pre><code>"
      << xml_escape(provenance.command_line) << "</code></pre>\n<dl>\n"
      << "<dt>Siloscope</dt><dd>" << xml_escape(provenance.version) << "</dd>\n"
      << "<dt>DEM results revision</dt><dd>" << provenance.results_revision << "</dd>\n"
      << "<dt>compiler</dt><dd>" << xml_escape(provenance.compiler) << "</dd>\n</dl>\n";

  if (!claims.empty()) out << claims_html(claims);
  if (rows.empty() && !claims.empty()) {
    out << "<p>No stress profile ran, so the page has no profile table or figures.</p>\n"
        << kScript << "</body>\n</html>\n";
    return out.str();
  }

  out << "<h2 id=\"verdict-rule\">How the verdict is decided</h2>\n"
      << verdict_rule_in_words(context, seeds);

  out << "<h2 id=\"table\">The table</h2>\n";
  const std::vector<TextTable> tables = table_cells(rows);
  const char* captions[] = {"Verdicts and what they rest on", "Fitted and measured values"};
  for (std::size_t t = 0; t < tables.size(); ++t) out << table_html(tables[t], captions[t % 2]);
  out << "<p>How the numbers were made:</p>\n<ul class=\"context\">\n";
  for (const std::string& l : lines) out << "<li>" << xml_escape(l) << "</li>\n";
  out << "</ul>\n";

  out << "<h2 id=\"points\">Profiles, fits and residuals</h2>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const PointResult& p = rows[i];
    const CaseAnalysis& c = p.analysis;
    out << "<section class=\"point\" id=\"point-" << i << "\">\n<h3>"
        << xml_escape(point_heading(i, p)) << "</h3>\n<figure>\n"
        << render_svg(profile_chart(p, i)) << "<figcaption>Top: the vertical "
        << "stress against depth, "
        << (c.ensemble.seeds >= 2 ? "the mean over the seeds with its standard error" : "one seed")
        << ", the fits and the k(mu) predictions; the dashed verticals bound the fit window ("
        << g3(c.window.h_min * p.diameter) << " to " << g3(c.window.h_max * p.diameter)
        << " d). Bottom: each fit's residuals "
        << (c.data.sigma.empty()
                ? "relative to the data"
                : "in units of the fit weights (standard errors, raised to a floor)")
        << ", Janssen red, Vanel-Clement blue. Reason: " << xml_escape(c.verdict_reason)
        << ".</figcaption>\n</figure>\n</section>\n";
  }
  out << kScript << "</body>\n</html>\n";
  return out.str();
}

void check_report_path(const fs::path& path, bool overwrite) {
  if (fs::is_directory(path))
    throw std::runtime_error("report '" + path.string() +
                             "' is a directory; remove it or choose another --results");
  if (fs::exists(path) && !overwrite)
    throw std::runtime_error("report '" + path.string() + "' exists; pass --force to overwrite it");
}

void write_html_report(const fs::path& path, const std::vector<PointResult>& rows,
                       const ReportContext& context, const Provenance& provenance, bool overwrite,
                       const std::vector<ClaimRow>& claims) {
  check_report_path(path, overwrite);
  const std::string page = html_report(rows, context, provenance, claims);
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << page;
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw std::runtime_error("cannot write " + temporary.string());
    }
  }
  fs::rename(temporary, path);
}

}  // namespace siloscope::compare

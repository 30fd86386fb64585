// Gnuplot data and scripts for a sweep (see plots.hpp).
#include "siloscope/compare/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "number_text.hpp"
#include "siloscope/compare/case_cache.hpp"
#include "siloscope/compare/job_runner.hpp"

namespace siloscope::compare {
namespace fs = std::filesystem;
namespace {

std::string g(double v) { return number_text(v, 8, "NaN"); }

// The files of DIR/plots, and everything written to them in this call (so that unchanged figures
// are not rendered again).
struct PlotFiles {
  fs::path dir;
  std::string inputs;
  void write(const std::string& name, const std::string& text) {
    inputs += name + "\n" + text;
    std::ofstream out(dir / name);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
  }
};

int verdict_code(const std::string& v) {
  if (v == "Janssen holds") return 0;
  if (v == "hydrostatic zone") return 1;
  if (v == "undecided") return 3;
  return 2;
}

std::string point_title(const PointResult& p) {
  char r[32];
  std::snprintf(r, sizeof r, "%.3g", p.analysis.ensemble.radius);
  const Interval& dev = p.analysis.assessment.deviation_rms;
  char deviation[96];
  if (dev.has_interval())
    std::snprintf(deviation, sizeof deviation, " (RMS deviation %.1f%% [%.1f, %.1f])",
                  100 * dev.value, 100 * dev.low, 100 * dev.high);
  else
    std::snprintf(deviation, sizeof deviation, " (RMS deviation %.1f%%, one seed)",
                  100 * dev.value);
  // Two lines (gnuplot's "\n" in a double-quoted string), so that the panels of a multiplot do
  // not run into each other's titles.
  return "mu_w = " + g(p.mu_w) + ", d = " + g(p.diameter) + ", R/d = " + r + ":\\n" +
         p.analysis.verdict + deviation;
}

// Shared look: colours for the models, stated once.
const char* kStyle = R"(set style line 1 lc rgb '#000000' pt 7 ps 0.8
set style line 2 lc rgb '#d62728' lw 2
set style line 3 lc rgb '#1f77b4' lw 2 dt 2
set style line 4 lc rgb '#2ca02c' lw 1.5 dt 3
set style line 5 lc rgb '#9467bd' lw 1.5 dt 4
set style line 6 lc rgb '#ff7f0e' lw 1.5 dt 5
set style line 7 lc rgb '#7f7f7f' lw 1 dt 1
set grid lc rgb '#dddddd'
set key top left box opaque
)";

// Profile data (fixed units) and curves of point i; returns the plot commands for one panel.
std::string profile_panel(PlotFiles& files, std::size_t i, const PointResult& p, bool with_key) {
  const CaseAnalysis& c = p.analysis;
  const double d = p.diameter;
  char stem[32];
  std::snprintf(stem, sizeof stem, "case_%02zu", i);
  {
    std::ostringstream out;
    // The seeds' standard errors (error bars) and the fit's weights (raised where they were
    // floored) are written apart.
    const ProfileData raw = c.ensemble.profile();
    out << "# h sigma_zz se_over_seeds in_window fit_weight (fixed length unit; stress x d)\n";
    for (std::size_t k = 0; k < c.data.depth.size(); ++k) {
      const double h = c.data.depth[k];
      const bool in = h >= c.window.h_min && h <= c.window.h_max;
      const double se = raw.sigma.size() == c.data.depth.size() ? raw.sigma[k] : 0.0;
      out << g(h * d) << " " << g(c.data.sigma_zz[k] * d) << " " << g(se * d) << " " << in << " "
          << g(c.data.sigma.empty() ? 0.0 : c.data.sigma[k] * d) << "\n";
    }
    files.write(std::string(stem) + "_data.dat", out.str());
  }
  {
    std::ostringstream out;
    out << "# h";
    for (const std::string& n : c.curve_names) out << " " << n;
    out << " hydrostatic\n";
    for (std::size_t k = 0; k < c.curve_h.size(); ++k) {
      out << g(c.curve_h[k] * d);
      for (const auto& curve : c.curves) out << " " << g(curve[k] * d);
      out << " " << g(c.ensemble.rho * c.ensemble.gravity * c.curve_h[k] * d) << "\n";
    }
    files.write(std::string(stem) + "_curves.dat", out.str());
  }
  {
    std::ostringstream out;
    out << "# h (data - janssen)/s (data - vanel_clement)/s; s = the fit's weight, or |data| "
           "(relative) without one\n";
    const FitResiduals r = fit_residuals(c);
    for (std::size_t k = 0; k < r.h.size(); ++k)
      out << g(r.h[k] * d) << " " << g(r.janssen[k]) << " " << g(r.vanel_clement[k]) << "\n";
    files.write(std::string(stem) + "_resid.dat", out.str());
  }
  std::ostringstream gp;
  const std::string s = stem;
  gp << "set title \"" << point_title(p) << "\"\n";
  double top = 0.0;
  for (std::size_t k = 0; k < c.data.sigma_zz.size(); ++k)
    top = std::max(top, (c.data.sigma_zz[k] + (c.data.sigma.empty() ? 0.0 : c.data.sigma[k])) * d);
  // Room above the data for the key in the top left, where the curves (0 at the surface) are not.
  gp << "set yrange [0:" << g(1.6 * top) << "]\n";
  gp << "set xrange [0:" << g(c.ensemble.z_surface * d) << "]\n";
  gp << (with_key ? "set key top left\n" : "unset key\n");
  gp << "set arrow 1 from " << g(c.window.h_min * d) << ", graph 0 to " << g(c.window.h_min * d)
     << ", graph 1 nohead lc rgb '#aaaaaa' dt 2\n";
  gp << "set arrow 2 from " << g(c.window.h_max * d) << ", graph 0 to " << g(c.window.h_max * d)
     << ", graph 1 nohead lc rgb '#aaaaaa' dt 2\n";
  const ProfileData raw = c.ensemble.profile();
  bool inflated = false;
  for (std::size_t k = 0; k < c.data.sigma.size() && k < raw.sigma.size(); ++k)
    inflated = inflated || c.data.sigma[k] > 1.01 * raw.sigma[k];
  const std::string seeds = std::to_string(c.ensemble.seeds);
  gp << "plot '" << s << "_data.dat' u 1:2" << (c.ensemble.seeds >= 2 ? ":3 w yerrorbars" : " w p")
     << " ls 1 t '"
     << (c.ensemble.seeds >= 2 ? "DEM mean +- standard error over " + seeds + " seeds"
                               : std::string("DEM, one seed (no error bar)"))
     << "'";
  if (inflated)
    gp << ", \\\n  '" << s
       << "_data.dat' u ($1+0.25):2:5 w yerrorbars pt -1 lc rgb '#999999' t "
          "'fit weight (SE raised to a floor), shifted right'";
  gp << ", \\\n  '" << s << "_curves.dat' u 1:" << c.curves.size() + 2
     << " w l ls 7 t 'hydrostatic rho g h'";
  const char* titles[] = {"Janssen fit", "Vanel-Clement fit"};
  for (std::size_t m = 0; m < c.curves.size(); ++m)
    gp << ", \\\n  '" << s << "_curves.dat' u 1:" << m + 2 << " w l ls " << m + 2 << " t '"
       << (m < 2 ? std::string(titles[m]) : c.curve_names[m] + " k (predicted)") << "'";
  gp << "\nunset arrow 1\nunset arrow 2\nset yrange [*:*]\n";
  return gp.str();
}

using Script =
    std::function<void(const std::string& stem, const std::string& size, const std::string& body)>;
using Rows = std::vector<PointResult>;

// The terminal gnuplot will draw with (pngcairo where it has it), and whether gnuplot runs.
struct Gnuplot {
  bool available = false;
  std::string terminal;
};

Gnuplot probe_gnuplot(const std::string& gnuplot) {
  const CommandOutput terminals = [&] {
    try {
      return capture({gnuplot, "-e", "set terminal"});
    } catch (const std::exception&) {
      return CommandOutput{};
    }
  }();
  const bool cairo = (terminals.out + terminals.err).find("pngcairo") != std::string::npos;
  return {terminals.exit_code == 0,
          cairo ? "pngcairo noenhanced font 'sans,10'" : "png noenhanced"};
}

// One figure per point: profile above, residuals below.
void write_case_figures(PlotFiles& files, const Script& script, const Rows& rows) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    char stem[32];
    std::snprintf(stem, sizeof stem, "case_%02zu", i);
    const bool se = !rows[i].analysis.data.sigma.empty();
    std::ostringstream body;
    // Both panels share margins and the x range (set in the profile panel, kept below).
    body << "set multiplot layout 2,1\nset lmargin 12\nset rmargin 3\nset size 1,0.66\n"
         << "set origin 0,0.34\nset xlabel 'depth h below the free surface (d)'\n"
         << "set ylabel 'sigma_zz (m g/d^2)'\n"
         << profile_panel(files, i, rows[i], true)
         << "set size 1,0.34\nset origin 0,0\nset title ''\n"
         << "set xlabel 'depth h below the free surface (d)'\n"
         << "set ylabel '" << (se ? "(DEM - fit) / fit weight" : "(DEM - fit) / DEM") << "'\n"
         << "set key outside top center horizontal\n"
         << "plot '" << stem << "_resid.dat' u 1:2 w lp ls 2 pt 7 ps 0.6 t 'Janssen', '" << stem
         << "_resid.dat' u 1:3 w lp ls 3 pt 5 ps 0.6 t 'Vanel-Clement', 0 w l ls 7 notitle\n"
         << "unset multiplot\n";
    script(stem, "900,800", body.str());
  }
}

// All points on one sheet.
void write_profiles_sheet(PlotFiles& files, const Script& script, const Rows& rows) {
  if (!rows.empty()) {
    const std::size_t cols = rows.size() <= 3   ? rows.size()
                             : rows.size() <= 8 ? 2 + (rows.size() > 4)
                                                : 4;
    const std::size_t lines = (rows.size() + cols - 1) / cols;
    std::ostringstream body;
    body << "set multiplot layout " << lines << "," << cols << "\n"
         << "set xlabel 'depth h (d)'\nset ylabel 'sigma_zz (m g/d^2)'\nset key top left font "
            "',8'\n";
    for (std::size_t i = 0; i < rows.size(); ++i) body << profile_panel(files, i, rows[i], i == 0);
    body << "unset multiplot\n";
    script("profiles", std::to_string(420 * cols) + "," + std::to_string(340 * lines), body.str());
  }
}

// M_app(M_fill): the column's own curve, the fitted Janssen form and the floor measurement.
void write_apparent_mass_figure(PlotFiles& files, const Script& script, const Rows& rows) {
  std::ostringstream body;
  bool batches = false;
  std::size_t seeds = 0;
  for (const PointResult& r : rows) {
    batches = batches || !r.analysis.ensemble.batch_m_fill.empty();
    seeds = std::max(seeds, r.analysis.ensemble.seeds);
  }
  body << "set title 'apparent mass against filling mass: column profile (dots" +
              std::string(seeds >= 2 ? " +- SE over seeds" : "") + ")" +
              (batches ? ", batch filling (circles)" : "") +
              ", floor load (triangles), Janssen fit (lines)'\n"
       << "set xlabel 'filling mass M_fill (m, mass of a d = 1 bead)'\n"
       << "set ylabel 'apparent mass M_app (m)'\nset key top left font ',8'\n"
       << "plot x w l ls 7 t 'hydrostatic M_app = M_fill'";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const CaseAnalysis& c = rows[i].analysis;
    const double d3 = std::pow(rows[i].diameter, 3);
    const ProfileData curve = c.ensemble.apparent_mass_curve();
    std::ostringstream out;
    out << "# M_fill M_app M_app_se (profile; fixed mass unit)\n";
    for (std::size_t k = 0; k < curve.depth.size(); ++k)
      out << g(curve.depth[k] * d3) << " " << g(curve.sigma_zz[k] * d3) << " "
          << g(curve.sigma.empty() ? 0.0 : curve.sigma[k] * d3) << "\n";
    out << "\n\n# fitted Janssen M_app\n";
    for (std::size_t k = 0; k < c.curve_m_fill.size(); ++k)
      out << g(c.curve_m_fill[k] * d3) << " " << g(c.curve_m_app[k] * d3) << "\n";
    out << "\n\n# floor: M_fill M_app M_app_se\n"
        << g(c.ensemble.m_fill * d3) << " " << g(c.ensemble.m_app * d3) << " "
        << g(c.ensemble.m_app_se * d3) << "\n";
    out << "\n\n# batch filling: M_fill M_app M_app_se\n";
    for (std::size_t k = 0; k < c.ensemble.batch_m_fill.size(); ++k)
      out << g(c.ensemble.batch_m_fill[k] * d3) << " " << g(c.ensemble.batch_m_app[k] * d3) << " "
          << g(c.ensemble.batch_m_app_se[k] * d3) << "\n";
    if (c.ensemble.batch_m_fill.empty()) out << "NaN NaN NaN\n";
    char name[32];
    std::snprintf(name, sizeof name, "mapp_%02zu.dat", i);
    files.write(name, out.str());
    const std::string t = "mu_w " + g(rows[i].mu_w) + ", d " + g(rows[i].diameter);
    body << ", \\\n  '" << name << "' index 0 u 1:2"
         << (c.ensemble.seeds >= 2 ? ":3 w yerrorbars" : " w p") << " pt 7 ps 0.5 lc " << i + 1
         << " t '" << t << "', '" << name << "' index 1 u 1:2 w l lw 1.5 lc " << i + 1
         << " notitle, '" << name << "' index 2 u 1:2:3 w yerrorbars pt 9 ps 1.5 lc " << i + 1
         << " notitle";
    if (batches)
      body << ", '" << name << "' index 3 u 1:2:3 w yerrorbars pt 6 ps 1.2 lc " << i + 1
           << " notitle";
  }
  body << "\n";
  script("mapp", "900,650", body.str());
}

using PointsByValue = std::map<double, std::vector<std::size_t>>;

// Fitted k and l/R against mu_w, one block per d (index), with the predictions.
void write_k_against_mu(PlotFiles& files, const Script& script, const Rows& rows,
                        const PointsByValue& by_d) {
  std::ostringstream out;
  out << "# mu_w d k k_err l_over_R l_over_R_err k_jaky k_rankine_active k_walker k_measured "
         "a a_err verdict_code f_wall mobilisation wall_coulomb_share f_times_k_measured\n";
  for (const auto& [d, indices] : by_d) {
    out << "# d = " << g(d) << "\n";
    for (std::size_t i : indices) {
      const CaseAnalysis& c = rows[i].analysis;
      double kj = NAN, kr = NAN, kw = NAN;
      for (const Prediction& q : c.predictions) {
        if (!q.defined) continue;
        if (q.model == "jaky") kj = q.k;
        if (q.model == "rankine-active") kr = q.k;
        if (q.model == "walker") kw = q.k;
      }
      out << g(rows[i].mu_w) << " " << g(d) << " " << g(c.k) << " " << g(c.k_error) << " "
          << g(c.l / c.ensemble.radius) << " " << g(c.l_error / c.ensemble.radius) << " " << g(kj)
          << " " << g(kr) << " " << g(kw) << " " << g(c.k_measured) << " " << g(c.a * d) << " "
          << g(c.a_error * d) << " " << verdict_code(c.verdict) << " " << g(c.wall_friction_ratio)
          << " " << g(c.wall_mobilisation) << " " << g(c.ensemble.wall_coulomb_share) << " "
          << g(c.wall_friction_ratio * c.k_measured) << "\n";
    }
    out << "\n\n";
  }
  files.write("summary.dat", out.str());
  // One explicit plot clause per block, titled with its d.
  std::vector<double> ds;
  for (const auto& entry : by_d) ds.push_back(entry.first);
  auto clauses = [&](const std::string& using_spec, const std::string& style,
                     const std::string& what) {
    std::string out;
    for (std::size_t b = 0; b < ds.size(); ++b)
      out += (b ? ", \\\n  " : "") + std::string("'summary.dat' index ") + std::to_string(b) +
             " u " + using_spec + " " + style + " lc " + std::to_string(b + 1) + " t '" + what +
             (ds.size() > 1 || ds[0] != 1.0 ? ", d = " + g(ds[b]) : "") + "'";
    return out;
  };
  std::ostringstream body;
  body
      << "set multiplot layout 1,3\nset xlabel 'wall friction mu_w'\nset ylabel 'k'\n"
      << "set title 'k = R/(2 mu_w l) from the Janssen fit'\nset key below font ',8'\n"
      << "set yrange [0:*]\nset xrange [0:*]\nset offsets 0.05, 0.05, graph 0.6, 0\n"
      << "plot " << clauses("1:3:4", "w yerrorlines pt 7 lw 2", "fit") << ", \\\n  "
      << "'summary.dat' index 0 u 1:7 w lp ls 4 t 'Jaky', 'summary.dat' index 0 u 1:8 w lp ls 5 "
         "t 'Rankine active', 'summary.dat' index 0 u 1:9 w lp ls 6 t 'Walker (mu_w <= mu)', \\\n  "
      << clauses("1:10", "w p pt 4 ps 1.2", "k meas = sigma_rr/sigma_zz at the wall") << ", \\\n  "
      << clauses("1:17", "w p pt 8 ps 1.2", "f wall x k meas") << "\n"
      << "set title 'screening length from the Janssen fit'\nset ylabel 'l/R'\nset logscale y\nset "
         "yrange [*:*]\n"
      << "set offsets 0.05, 0.05, 0, 0\n"
      << "plot " << clauses("1:5:6", "w yerrorlines pt 7 lw 2", "fit") << "\n"
      << "unset logscale y\nset title 'wall friction: Janssen assumes full mobilisation'\n"
      << "set ylabel 'fraction'\nset yrange [0:1.45]\n"
      << "plot " << clauses("1:14", "w lp pt 7 lw 2", "f = |tau_rz|/(mu_w sigma_rr)") << ", \\\n  "
      << clauses("1:15", "w lp pt 6 dt 2", "mean |F_t|/(mu_w |F_n|)") << ", \\\n  "
      << clauses("1:16", "w lp pt 4 dt 3", "wall Coulomb share") << ", 1 w l ls 7 notitle\n"
      << "unset multiplot\n";
  script("k_mu", "1500,560", body.str());
}

// Fitted k and l/R against d, one block per mu_w.
void write_k_against_d(PlotFiles& files, const Script& script, const Rows& rows) {
  // Against d: one block per mu_w.
  std::map<double, std::vector<std::size_t>> by_mu;
  for (std::size_t i = 0; i < rows.size(); ++i) by_mu[rows[i].mu_w].push_back(i);
  std::ostringstream out;
  out << "# d mu_w k k_err l_over_R l_over_R_err R_over_d\n";
  for (const auto& [mu, indices] : by_mu) {
    out << "# mu_w = " << g(mu) << "\n";
    for (std::size_t i : indices) {
      const CaseAnalysis& c = rows[i].analysis;
      out << g(rows[i].diameter) << " " << g(mu) << " " << g(c.k) << " " << g(c.k_error) << " "
          << g(c.l / c.ensemble.radius) << " " << g(c.l_error / c.ensemble.radius) << " "
          << g(c.ensemble.radius) << "\n";
    }
    out << "\n\n";
  }
  files.write("summary_d.dat", out.str());
  std::string k_clauses, l_clauses;
  std::size_t b = 0;
  for (const auto& entry : by_mu) {
    const std::string head =
        (b ? ", \\\n  " : "") + std::string("'summary_d.dat' index ") + std::to_string(b) + " u ";
    const std::string tail = " w yerrorlines pt 7 lw 2 lc " + std::to_string(b + 1) +
                             " t 'mu_w = " + g(entry.first) + "'";
    k_clauses += head + "1:3:4" + tail;
    l_clauses += head + "1:5:6" + tail;
    ++b;
  }
  std::ostringstream body;
  body << "set multiplot layout 1,2\nset xlabel 'bead diameter d (fixed unit; labels: R/d)'\n"
       << "set key top left font ',8'\nset offsets graph 0.08, graph 0.08, graph 0.1, graph 0.1\n"
       << "set title 'k = R/(2 mu_w l) from the Janssen fit'\nset ylabel 'k'\nplot " << k_clauses
       << ", \\\n  'summary_d.dat' u 1:3:(sprintf('%.3g', $7)) w labels offset 0,1.2 font ',8' "
          "notitle\n"
       << "set title 'screening length'\nset ylabel 'l/R'\nplot " << l_clauses << "\n"
       << "unset multiplot\n";
  script("k_d", "1200,500", body.str());
}

// One d: the verdict with what decides it, Janssen's deviation and its interval against the
// tolerance, per mu_w. Several d: the (mu_w, d) map, each point labelled with its deviation.
void write_verdict_map(PlotFiles& files, const Script& script, const Rows& rows,
                       std::size_t diameters) {
  // One d: the verdict with what decides it, Janssen's deviation and its interval against the
  // tolerance, per mu_w. Several d: the (mu_w, d) map, each point labelled with its deviation.
  std::ostringstream out;
  out << "# mu_w d deviation_rms low high verdict_code (percent)\n";
  for (const PointResult& r : rows) {
    const Interval& dev = r.analysis.assessment.deviation_rms;
    out << g(r.mu_w) << " " << g(r.diameter) << " " << g(100 * dev.value) << " "
        << g(100 * (dev.has_interval() ? dev.low : dev.value)) << " "
        << g(100 * (dev.has_interval() ? dev.high : dev.value)) << " "
        << verdict_code(r.analysis.verdict) << "\n";
  }
  files.write("verdicts.dat", out.str());
  const double tolerance = rows.empty() ? 0.05 : rows.front().analysis.assessment.tolerance;
  const char* classes[][3] = {{"0", "#2ca02c", "Janssen holds"},
                              {"1", "#1f77b4", "hydrostatic zone"},
                              {"2", "#d62728", "breaks down"},
                              {"3", "#7f7f7f", "undecided"}};
  std::ostringstream body;
  if (diameters <= 1) {
    body << "set title 'verdict per mu_w: RMS relative deviation of the Janssen fit, bars = "
            "interval over seeds'\nset xlabel 'wall friction mu_w'\n"
         << "set ylabel 'RMS relative deviation (%)'\n"
         << "set offsets 0.08, 0.08, 0, 0\nset yrange [0:*]\nset key outside right\n"
         << "plot " << g(100 * tolerance) << " w l lc rgb '#000000' dt 2 t 'tolerance "
         << g(100 * tolerance) << "%'";
    for (const auto& c : classes)
      body << ", \\\n  'verdicts.dat' u 1:($6==" << c[0] << "?$3:NaN):4:5 w yerrorbars pt 7 "
           << "ps 2 lw 2 lc rgb '" << c[1] << "' t '" << c[2] << "'";
    body << "\n";
  } else {
    body << "set title 'verdict per (mu_w, d), labelled with the RMS deviation (%)'\n"
         << "set xlabel 'wall friction mu_w'\nset ylabel 'bead diameter d (fixed unit)'\n"
         << "set offsets 0.1, 0.1, 0.5, 0.5\nset key outside right\n"
         << "plot ";
    for (std::size_t k = 0; k < 4; ++k)
      body << (k ? ", \\\n  " : "") << "'verdicts.dat' u 1:($6==" << classes[k][0]
           << "?$2:NaN) w p pt 7 ps 4 lc rgb '" << classes[k][1] << "' t '" << classes[k][2] << "'";
    body << ", \\\n  'verdicts.dat' u 1:2:(sprintf('%.1f', $3)) w labels offset 0,-2.2 "
            "font ',8' notitle\n";
  }
  script("verdict_map", "900,500", body.str());
}

// Runs gnuplot on every script (two at once) unless the inputs and images are unchanged.
void render(const fs::path& dir, const std::string& gnuplot, const Gnuplot& plotter,
            const PlotFiles& files, PlotOutcome& outcome) {
  if (!plotter.available) {
    outcome.notice = "gnuplot not found ('" + gnuplot + "'): wrote the scripts in " + dir.string() +
                     " without rendering them";
    return;
  }
  // Unchanged inputs and every image present: nothing to render.
  const fs::path stamp = dir / "inputs.hash";
  const std::string hash = content_hash(files.inputs + plotter.terminal);
  bool current = fs::exists(stamp);
  if (current) {
    std::ifstream in(stamp);
    std::string old;
    in >> old;
    current = old == hash;
  }
  for (const fs::path& s : outcome.scripts)
    current = current && fs::exists(dir / (s.stem().string() + ".png"));
  if (current) {
    for (const fs::path& s : outcome.scripts)
      outcome.images.push_back(dir / (s.stem().string() + ".png"));
    return;
  }
  std::error_code ec;
  fs::remove(stamp, ec);
  std::vector<Job> jobs;
  for (const fs::path& s : outcome.scripts)
    jobs.push_back({s.filename().string(),
                    {gnuplot, s.filename().string()},
                    (dir / (s.stem().string() + ".log")).string(),
                    dir.string()});
  const std::vector<JobResult> results = run_jobs(jobs, {2, false, "plots"});
  std::string failed;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const fs::path png = dir / (outcome.scripts[i].stem().string() + ".png");
    if (results[i].exit_code == 0 && fs::exists(png)) {
      outcome.images.push_back(png);
      std::error_code ec;
      fs::remove(dir / (outcome.scripts[i].stem().string() + ".log"), ec);
    } else {
      failed += (failed.empty() ? "" : ", ") + outcome.scripts[i].filename().string();
    }
  }
  if (!failed.empty())
    outcome.notice = "gnuplot failed on " + failed + " (see the .log beside each)";
  else
    std::ofstream(stamp) << hash << "\n";
  return;
}

}  // namespace

FitResiduals fit_residuals(const CaseAnalysis& c) {
  FitResiduals r;
  r.relative = c.data.sigma.empty();
  for (std::size_t k = 0; k < c.janssen.depth.size() && k < c.vanel_clement.depth.size(); ++k) {
    double s = r.relative ? std::abs(c.janssen.data[k]) : 0.0;
    if (!r.relative)
      for (std::size_t q = 0; q < c.data.depth.size(); ++q)
        if (c.data.depth[q] == c.janssen.depth[k]) s = c.data.sigma[q];
    if (!(s > 0)) continue;
    r.h.push_back(c.janssen.depth[k]);
    r.janssen.push_back((c.janssen.data[k] - c.janssen.prediction[k]) / s);
    r.vanel_clement.push_back((c.vanel_clement.data[k] - c.vanel_clement.prediction[k]) / s);
  }
  return r;
}

PlotOutcome write_plots(const fs::path& dir, const std::vector<PointResult>& rows,
                        const std::string& gnuplot) {
  PlotOutcome outcome;
  fs::create_directories(dir);
  PlotFiles files{dir, {}};
  const Gnuplot plotter = probe_gnuplot(gnuplot);
  const Script script = [&](const std::string& stem, const std::string& size,
                            const std::string& body) {
    const fs::path path = dir / (stem + ".gp");
    files.write(stem + ".gp", "# " + stem + ".png: run `gnuplot " + stem +
                                  ".gp` in this directory\n" + "set terminal " + plotter.terminal +
                                  " size " + size + "\nset output '" + stem + ".png'\n" + kStyle +
                                  body);
    outcome.scripts.push_back(path);
  };
  write_case_figures(files, script, rows);
  write_profiles_sheet(files, script, rows);
  write_apparent_mass_figure(files, script, rows);
  PointsByValue by_d;
  for (std::size_t i = 0; i < rows.size(); ++i) by_d[rows[i].diameter].push_back(i);
  write_k_against_mu(files, script, rows, by_d);
  if (by_d.size() > 1) write_k_against_d(files, script, rows);
  write_verdict_map(files, script, rows, by_d.size());
  render(dir, gnuplot, plotter, files, outcome);
  return outcome;
}

}  // namespace siloscope::compare

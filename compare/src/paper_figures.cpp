// The paper's figures and claims from the run files (see paper_run.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "number_text.hpp"
#include "siloscope/compare/analysis.hpp"
#include "siloscope/compare/ensemble.hpp"
#include "siloscope/compare/job_runner.hpp"
#include "siloscope/compare/paper_claims.hpp"
#include "siloscope/compare/paper_run.hpp"
#include "siloscope/compare/pipeline.hpp"
#include "siloscope/compare/report.hpp"
#include "siloscope/dem/stage.hpp"

namespace siloscope::compare {
namespace fs = std::filesystem;
namespace {

// The stages as run files name them.
const std::string kSettle(dem::to_string(dem::Stage::settle));
const std::string kMotion(dem::to_string(dem::Stage::motion));

std::string g(double v) { return number_text(v, 6, "NaN"); }

std::string f3(double v) { return fixed_text(v, 3); }

void write_text(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::rename(temporary, path);
}

// Renders DIR/STEM.gp with gnuplot (run in DIR); a note when it cannot.
std::string render(const fs::path& dir, const std::string& stem, const std::string& gnuplot,
                   const std::string& body) {
  write_text(dir / (stem + ".gp"), "# " + stem + ".png: run `gnuplot " + stem +
                                       ".gp` in this directory\nset terminal pngcairo noenhanced "
                                       "font 'sans,10' size 900,640\nset output '" +
                                       stem + ".png'\nset grid lc rgb '#dddddd'\n" + body);
  const std::vector<JobResult> r = [&] {
    try {
      return run_jobs(
          {{stem, {gnuplot, stem + ".gp"}, (dir / (stem + ".log")).string(), dir.string()}},
          {1, false, "plots"});
    } catch (const std::exception&) {
      return std::vector<JobResult>{};
    }
  }();
  if (r.empty() || r[0].exit_code != 0 || !fs::exists(dir / (stem + ".png")))
    return "gnuplot did not render " + (dir / (stem + ".gp")).string() + "\n";
  std::error_code ec;
  fs::remove(dir / (stem + ".log"), ec);
  return "";
}

// The done cases of one figure, grouped by point (mu_w, d) in plan order.
struct Point {
  double mu_w = 0.0, d = 1.0;
  std::vector<std::size_t> cases;  // indices into plan / run cases
};

std::vector<Point> points_of(const PaperRun& run, const std::string& figure) {
  std::vector<Point> points;
  for (std::size_t i = 0; i < run.plan.cases.size(); ++i) {
    const PaperCase& c = run.plan.cases[i];
    if (c.figure != figure || run.cases[i].key.empty() || !run.cases[i].done()) continue;
    auto it = std::find_if(points.begin(), points.end(),
                           [&](const Point& p) { return p.mu_w == c.mu_w && p.d == c.diameter; });
    if (it == points.end()) {
      points.push_back({c.mu_w, c.diameter, {}});
      it = points.end() - 1;
    }
    it->cases.push_back(i);
  }
  return points;
}

std::size_t planned_of(const PaperRun& run, const std::string& figure) {
  return static_cast<std::size_t>(
      std::count_if(run.plan.cases.begin(), run.plan.cases.end(),
                    [&](const PaperCase& c) { return c.figure == figure; }));
}

std::string ran_line(const PaperRun& run, const std::string& figure, std::size_t done) {
  return "Cases run: " + std::to_string(done) + " of " + std::to_string(planned_of(run, figure)) +
         " planned (" + run.plan.scale.name + " scale, " + std::to_string(run.plan.seeds) +
         " seeds planned).\n";
}

// Figs. 2 and 3: M_app(M_fill) by batch filling, in units of the d = 1 bead's mass.
std::string batch_figure(const PaperRun& run, const std::string& figure, const fs::path& dir,
                         const std::string& gnuplot, std::vector<BatchCurve>& curves) {
  const std::vector<Point> points = points_of(run, figure);
  fs::create_directories(dir);
  std::ostringstream table, data;
  std::size_t done = 0;
  table << "# Fig. " << figure
        << ": apparent mass against filling mass, batch filling, walls at rest\n\n";
  std::ostringstream rows;
  rows << "| mu_w | d | R/d | beads | seeds | M_fill | M_app | M_app/M_fill | first batch "
          "M_app/M_fill "
          "| late dM_app/dM_fill (last quarter) | peak M_app/M_fill (batches) | batches at rest "
          "| Janssen l/R (M_app fit) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string plot;
  int block = 0;
  for (const Point& p : points) {
    const double mass = p.d * p.d * p.d;  // a bead of diameter d in d = 1 bead masses
    std::vector<std::vector<double>> fill, app;
    std::vector<double> first, last, final_ratio, peak;
    std::size_t at_rest = 0, batches = 0;
    bool steps_recorded = true;  // run files written before the batches' steps were cannot tell
    std::vector<dem::RunData> runs;
    std::vector<std::string> paths;
    for (std::size_t i : p.cases) {
      paths.push_back(run.cases[i].run_path().string());
      runs.push_back(read_run(paths.back()));
      const dem::RunData& r = runs.back();
      if (r.batch_filling_mass.size() < 2) continue;
      const BatchRest rest =
          batch_rest(r.batch_step, r.batch_filling_mass, r.batch_apparent_mass, r.sample_step,
                     r.kinetic_energy_per_bead, run.plan.scale.ke_threshold);
      peak.push_back(rest.peak_ratio);
      at_rest += rest.at_rest;
      batches += rest.batches;
      steps_recorded = steps_recorded && !r.batch_step.empty();
      fill.push_back(r.batch_filling_mass);
      app.push_back(r.batch_apparent_mass);
      const std::size_t s = r.last_sample_of(kSettle);
      // The column after its final settle counts as the last point.
      fill.back().push_back(r.filling_mass.at(s));
      app.back().push_back(r.apparent_mass.at(s));
      const std::vector<double>& F = fill.back();
      const std::vector<double>& A = app.back();
      const std::size_t n = F.size();
      first.push_back(A[0] / F[0]);
      // Late slope: over the last quarter of the fill (from the last batch at or below 3/4 of
      // it), so that a small last batch does not make it noise.
      std::size_t k = n - 1;
      while (k > 0 && F[k] > 0.75 * F[n - 1]) --k;
      last.push_back(F[n - 1] > F[k] ? (A[n - 1] - A[k]) / (F[n - 1] - F[k]) : NAN);
      final_ratio.push_back(A[n - 1] / F[n - 1]);
    }
    if (fill.empty()) continue;
    done += p.cases.size();
    std::size_t nb = fill[0].size();
    for (const auto& f : fill) nb = std::min(nb, f.size());
    data << "# mu_w = " << g(p.mu_w) << ", d = " << g(p.d)
         << ": M_fill M_app M_app_se (d = 1 bead masses)\n";
    for (std::size_t b = 0; b < nb; ++b) {
      std::vector<double> fb, ab;
      for (std::size_t s = 0; s < fill.size(); ++s) {
        fb.push_back(fill[s][b] * mass);
        ab.push_back(app[s][b] * mass);
      }
      const SeedMean mf = seed_mean(fb), ma = seed_mean(ab);
      data << g(mf.mean) << " " << g(ma.mean) << " " << g(ma.se) << "\n";
    }
    data << "\n\n";
    // The sweep's apparent-mass fit (Janssen, free l) on the batch curve.
    std::string l_text = "-";
    std::vector<double> fit_fill, fit_app;
    try {
      EnsembleOptions eo;
      eo.stage = kSettle;
      const CaseAnalysis a = analyze(make_ensemble(runs, paths, eo), AnalysisOptions{});
      if (a.apparent_mass && a.apparent_mass_source == "batch filling") {
        for (const FittedParameter& q : a.apparent_mass->parameters)
          if (q.name == "l") {
            char t[96];
            // A fit that ends on its bound (a curve that never saturates) has no error bar.
            if (q.at_bound || !std::isfinite(q.uncertainty))
              std::snprintf(t, sizeof t, "%.0f (at the fit's bound: not determined)",
                            q.value / a.ensemble.radius);
            else
              std::snprintf(t, sizeof t, "%.2f +- %.2f", q.value / a.ensemble.radius,
                            q.uncertainty / a.ensemble.radius);
            l_text = t;
          }
        fit_fill = a.curve_m_fill;
        fit_app = a.curve_m_app;
      }
    } catch (const std::exception& e) {
      l_text = std::string("no fit (") + e.what() + ")";
    }
    data << "# fit\n";
    for (std::size_t k = 0; k < fit_fill.size(); ++k)
      data << g(fit_fill[k] * mass) << " " << g(fit_app[k] * mass) << "\n";
    if (fit_fill.empty()) data << "NaN NaN\n";
    data << "\n\n";
    const std::string label = figure == "2" ? "d = " + g(p.d) : "mu_w = " + g(p.mu_w);
    const int colour = block / 2 + 1;
    plot += std::string(plot.empty() ? "plot " : ", \\\n  ") + "'curves.dat' index " +
            std::to_string(block) + " u 1:2:3 w yerrorlines lc " + std::to_string(colour) +
            " pt 7 t '" + label + "', 'curves.dat' index " + std::to_string(block + 1) +
            " u 1:2 w l lc " + std::to_string(colour) + " dt 2 notitle";
    block += 2;
    BatchCurve curve{label, seed_mean(first), seed_mean(last), seed_mean(final_ratio),
                     figure == "2" ? p.d : p.mu_w};
    curves.push_back(curve);
    const dem::RunData& r0 = runs.front();
    std::vector<double> mf_final, ma_final;
    for (std::size_t s = 0; s < fill.size(); ++s) {
      mf_final.push_back(fill[s].back() * mass);
      ma_final.push_back(app[s].back() * mass);
    }
    const SeedMean mf = seed_mean(mf_final), ma = seed_mean(ma_final);
    const SeedMean peak_ratio = seed_mean(peak);
    const std::string rest_text = steps_recorded && batches > 0
                                      ? std::to_string(at_rest) + " of " + std::to_string(batches)
                                      : "-";
    rows << "| " << g(p.mu_w) << " | " << g(p.d) << " | " << g(r0.silo_radius) << " | "
         << r0.particle_count.back() << " | " << fill.size() << " | " << g(mf.mean) << " | "
         << g(ma.mean) << " +- " << g(ma.se) << " | " << f3(curve.final_ratio.mean) << " +- "
         << f3(curve.final_ratio.se) << " | " << f3(curve.first_ratio.mean) << " +- "
         << f3(curve.first_ratio.se) << " | " << f3(curve.last_slope.mean) << " +- "
         << f3(curve.last_slope.se) << " | " << f3(peak_ratio.mean) << " +- "
         << f3(peak_ratio.se) << " | " << rest_text << " | " << l_text << " |\n";
  }
  table << ran_line(run, figure, done) << "\n"
        << "Masses in units of the d = 1 bead's mass (beads of diameter d weigh d^3 of it); "
           "errors are standard errors over seeds; the Janssen apparent-mass fit M_app = rho pi "
           "R^2 l (1 - exp(-M_fill / (rho pi R^2 l))) with l free, as compare's sweeps fit it. "
           "A batch is sampled when it has come to rest (kinetic energy per bead below "
        << g(run.plan.scale.ke_threshold)
        << " m g d) or its time budget is spent; 'batches at rest' counts the former over all "
           "seeds, the others were sampled while the column still moved. A peak M_app/M_fill above "
           "1 is an overshoot: the wall pulls the column down.\n\n"
        << rows.str();
  write_text(dir / "table.md", table.str());
  write_text(dir / "curves.dat", data.str());
  std::string note;
  if (!plot.empty())
    note = render(
        dir, "fig" + figure, gnuplot,
        "set title 'Fig. " + figure + ": apparent mass by batch filling (" + run.plan.scale.name +
            " scale); dashed: Janssen fit'\n"
            "set xlabel 'filling mass M_fill (mass of a d = 1 bead)'\n"
            "set ylabel 'apparent mass M_app (mass of a d = 1 bead)'\n"
            "set key top left box opaque\n" +
            plot + ", \\\n  x w l lc rgb '#888888' dt 3 t 'hydrostatic M_app = M_fill'\n");
  return note;
}

// One Fig. 5 row set (stage relax or settle) analysed like a sweep point.
std::vector<PointResult> profile_rows(const PaperRun& run, const std::vector<Point>& points,
                                      const std::string& stage) {
  std::vector<PointResult> rows;
  for (const Point& p : points) {
    std::vector<dem::RunData> runs;
    std::vector<std::string> paths;
    PointResult row;
    row.mu_w = p.mu_w;
    row.diameter = p.d;
    for (std::size_t i : p.cases) {
      paths.push_back(run.cases[i].run_path().string());
      runs.push_back(read_run(paths.back()));
      row.case_keys.push_back(run.cases[i].key);
    }
    EnsembleOptions eo;
    eo.stage = stage;
    try {
      row.analysis = analyze(make_ensemble(runs, paths, eo), AnalysisOptions{});
    } catch (const std::invalid_argument& e) {
      // A point the fits cannot use is left out of the figure and named, not the whole set.
      std::fprintf(stderr, "compare: Fig. 5 mu_w = %s, stage %s left out: %s\n", g(p.mu_w).c_str(),
                   stage.c_str(), e.what());
      continue;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<ProfilePoint> profile_points(const std::vector<PointResult>& rows) {
  std::vector<ProfilePoint> out;
  for (const PointResult& r : rows)
    out.push_back({r.mu_w, r.analysis.verdict, r.analysis.assessment.deviation_rms,
                   r.analysis.assessment.zone_a});
  return out;
}

ReportContext context_for(const PaperRun& run, const std::string& stage) {
  ReportContext c;
  c.stage = stage;
  c.packing_note = "all mu_w start from one poured packing per seed, poured at mu_w = " +
                   g(run.plan.scale.packing_mu_w);
  c.scaling = "similarity, R = " + g(run.plan.scale.radius) + " in the fixed unit (d = 1)";
  return c;
}

// Fig. 4: the stress profile of one column (the first seed that ran) before, during and after
// the motion, and M_app and the Coulomb shares of every seed against time.
std::string time_series_figure(const PaperRun& run, const fs::path& dir,
                               const std::string& gnuplot) {
  const std::vector<Point> points = points_of(run, "4");
  fs::create_directories(dir);
  std::ostringstream table;
  table << "# Fig. 4: one column's stress profile before, during and after the wall motion\n\n";
  if (points.empty()) {
    write_text(dir / "table.md", table.str() + ran_line(run, "4", 0));
    return "";
  }
  const Point& p = points.front();
  const dem::RunData r = read_run(run.cases[p.cases.front()].run_path().string());
  const double settle_end = r.sample_time.at(r.last_sample_of(kSettle));
  std::ostringstream profiles, series;
  std::vector<std::size_t> picks;
  for (std::size_t s = 0; s < r.sample_time.size(); ++s)
    if (r.sample_stage[s] >= 1 && (s == r.last_sample_of(kSettle) || r.sample_stage[s] >= 2))
      picks.push_back(s);
  std::vector<double> zc;
  for (std::size_t k = 0; k + 1 < r.slab_edges.size(); ++k)
    zc.push_back(0.5 * (r.slab_edges[k] + r.slab_edges[k + 1]));
  profiles << "# z (d)";
  for (std::size_t s : picks) profiles << " t=" << g(r.sample_time[s] - settle_end);
  profiles << "\n";
  for (std::size_t k = 0; k < zc.size(); ++k) {
    profiles << g(zc[k]);
    for (std::size_t s : picks) profiles << " " << g(r.sigma_zz[s][k]);
    profiles << "\n";
  }
  write_text(dir / "profiles.dat", profiles.str());
  table << ran_line(run, "4", p.cases.size()) << "\nmu_w = " << g(p.mu_w) << ", d = " << g(p.d)
        << " (R/d = " << g(r.silo_radius) << ", " << r.particle_count.back()
        << " beads), wall dragged up at " << g(run.plan.scale.velocity_fig4) << " d/tau by "
        << g(run.plan.scale.travel) << " d, then stopped for " << g(run.plan.scale.relax_time)
        << " tau. t is measured from the end of settling (own units: tau, m g/d^2 of the d = "
        << g(p.d) << " bead). The profile columns are in profiles.dat.\n\n"
        << "| t (tau) | stage | M_app/M_fill (seed " << run.plan.cases[p.cases.front()].seed
        << ") | M_app/M_fill (mean +- se, seeds) | wall Coulomb share | pair Coulomb share | "
           "sigma_zz at the floor slab |\n|---|---|---|---|---|---|---|\n";
  std::vector<dem::RunData> all;
  for (std::size_t i : p.cases) all.push_back(read_run(run.cases[i].run_path().string()));
  series << "# t (tau from the end of settle)  M_app/M_fill (seed 1), mean, se, wall share, pair "
            "share\n";
  const std::size_t s0 = r.last_sample_of(kSettle);
  for (std::size_t s : picks) {
    // Seeds settle for different times: their samples are aligned on the end of the settle.
    std::vector<double> ratios;
    for (const dem::RunData& q : all) {
      const std::size_t sq = q.last_sample_of(kSettle) + (s - s0);
      if (sq < q.apparent_mass.size()) ratios.push_back(q.apparent_mass[sq] / q.filling_mass[sq]);
    }
    const SeedMean m = seed_mean(ratios);
    const double t = r.sample_time[s] - settle_end;
    series << g(t) << " " << g(r.apparent_mass[s] / r.filling_mass[s]) << " " << g(m.mean) << " "
           << g(m.se) << " " << g(r.wall_coulomb_share[s]) << " " << g(r.pair_coulomb_share[s])
           << "\n";
    table << "| " << g(t) << " | " << r.stage_names.at(r.sample_stage[s]) << " | "
          << f3(r.apparent_mass[s] / r.filling_mass[s]) << " | " << f3(m.mean) << " +- " << f3(m.se)
          << " | " << f3(r.wall_coulomb_share[s]) << " | " << f3(r.pair_coulomb_share[s]) << " | "
          << g(r.sigma_zz[s].front()) << " |\n";
  }
  write_text(dir / "series.dat", series.str());
  write_text(dir / "table.md", table.str());
  // Drawn: before, five moments of the motion, the middle and the end of the relaxation.
  std::vector<std::size_t> drawn;
  {
    std::vector<std::size_t> moving, relaxing;
    for (std::size_t j = 0; j < picks.size(); ++j)
      (r.sample_stage[picks[j]] == 2   ? moving
       : r.sample_stage[picks[j]] == 3 ? relaxing
                                       : drawn)
          .push_back(j);
    for (int q = 1; q <= 5 && !moving.empty(); ++q) {
      const std::size_t j =
          moving[std::min(moving.size() - 1, q * moving.size() / 5 - (q ? 1 : 0))];
      if (drawn.empty() || drawn.back() != j) drawn.push_back(j);
    }
    if (!relaxing.empty()) {
      drawn.push_back(relaxing[relaxing.size() / 2]);
      if (relaxing.size() > 1) drawn.push_back(relaxing.back());
    }
  }
  std::string plot = "plot ";
  for (std::size_t n = 0; n < drawn.size(); ++n) {
    const std::size_t j = drawn[n];
    const double t = r.sample_time[picks[j]] - settle_end;
    const std::string what = t <= 0                          ? " (before)"
                             : r.sample_stage[picks[j]] == 2 ? " (moving)"
                                                             : " (after)";
    plot += std::string(n ? ", \\\n  " : "") + "'profiles.dat' u " + std::to_string(j + 2) +
            ":1 w l lw 1.5 lc palette frac " +
            g(drawn.size() > 1 ? double(n) / (drawn.size() - 1) : 0) + " t 't = " + g(t) + what +
            "'";
  }
  const double motion_time = run.plan.scale.travel / run.plan.scale.velocity_fig4;
  return render(
      dir, "fig4", gnuplot,
      "set multiplot layout 1,2\nset title 'sigma_zz(z) of one column (mu_w = " + g(p.mu_w) +
          ", d = " + g(p.d) +
          ")'\nset xlabel 'sigma_zz (m g/d^2)'\nset ylabel 'height z (d)'\n"
          "set palette defined (0 '#1f77b4', 0.5 '#d62728', 1 '#2ca02c')\nunset colorbox\n"
          "set key bottom left font ',8'\n" +
          plot +
          "\nset title 'apparent mass and Coulomb shares against time'\n"
          "set xlabel 't from the end of settling (tau)'\nset ylabel 'M_app / M_fill'\n"
          "set y2label 'share of contacts at the Coulomb limit'\nset y2tics\nset ytics nomirror\n"
          "set key top right\nset object 1 rect from 0, graph 0 to " +
          g(motion_time) +
          ", graph 1 fc rgb '#eeeeee' behind\n"
          "plot 'series.dat' u 1:3:4 w yerrorlines lc rgb '#000000' pt 7 t 'M_app/M_fill (all "
          "seeds)', "
          "'series.dat' u 1:5 axes x1y2 w lp lc rgb '#d62728' pt 5 t 'wall contacts (seed 1)', "
          "'series.dat' u 1:6 axes x1y2 w lp lc rgb '#1f77b4' pt 9 t 'pair contacts (seed 1)'\n"
          "unset multiplot\n");
}

}  // namespace

std::string write_paper_results(const PaperRun& run, const fs::path& results,
                                const std::string& gnuplot, bool claims, PaperReport* report) {
  std::ostringstream out;
  std::string notes;
  auto wants = [&](const char* f) {
    return std::find(run.plan.figures.begin(), run.plan.figures.end(), f) != run.plan.figures.end();
  };
  std::vector<BatchCurve> by_d, by_mu;
  if (wants("2")) notes += batch_figure(run, "2", results / "fig2", gnuplot, by_d);
  if (wants("3")) notes += batch_figure(run, "3", results / "fig3", gnuplot, by_mu);
  if (wants("4")) notes += time_series_figure(run, results / "fig4", gnuplot);
  std::vector<ProfilePoint> before, after;
  SeedMean wall_gain, pair_gain, wall_before, pair_before;
  if (wants("5")) {
    const std::vector<Point> points = points_of(run, "5");
    fs::create_directories(results / "fig5");
    std::size_t done = 0;
    for (const Point& p : points) done += p.cases.size();
    if (!points.empty()) {
      const std::vector<PointResult> relaxed = profile_rows(run, points, "relax");
      const std::vector<PointResult> poured = profile_rows(run, points, kSettle);
      const ReportContext context = context_for(run, "relax");
      const OutputFiles files = write_outputs(results / "fig5", relaxed, context, true, gnuplot);
      const OutputFiles files_before = write_outputs(results / "fig5" / "before-motion", poured,
                                                     context_for(run, kSettle), true, gnuplot);
      if (!files.plot_notice.empty()) notes += files.plot_notice + "\n";
      if (!files_before.plot_notice.empty()) notes += files_before.plot_notice + "\n";
      out << "# Fig. 5: stress profiles after the wall motion, with the fits\n\n"
          << ran_line(run, "5", done) << "\n"
          << format_table(relaxed, context, Format::markdown) << "\n";
      after = profile_points(relaxed);
      before = profile_points(poured);
      if (report) {
        report->fig5 = relaxed;
        report->fig5_context = context;
      }
      // Coulomb shares per seed: end of the motion minus end of the settle, averaged over mu_w.
      std::map<std::uint64_t, std::vector<double>> wall, pair, wall0, pair0;
      for (const Point& p : points)
        for (std::size_t i : p.cases) {
          const dem::RunData r = read_run(run.cases[i].run_path().string());
          const std::size_t s0 = r.last_sample_of(kSettle), s1 = r.last_sample_of(kMotion);
          const std::uint64_t seed = run.plan.cases[i].seed;
          wall[seed].push_back(r.wall_coulomb_share[s1] - r.wall_coulomb_share[s0]);
          pair[seed].push_back(r.pair_coulomb_share[s1] - r.pair_coulomb_share[s0]);
          wall0[seed].push_back(r.wall_coulomb_share[s0]);
          pair0[seed].push_back(r.pair_coulomb_share[s0]);
        }
      auto per_seed = [](const std::map<std::uint64_t, std::vector<double>>& m) {
        std::vector<double> v;
        for (const auto& [seed, values] : m) {
          double sum = 0;
          for (double x : values) sum += x;
          v.push_back(sum / values.size());
        }
        return seed_mean(v);
      };
      wall_gain = per_seed(wall);
      pair_gain = per_seed(pair);
      wall_before = per_seed(wall0);
      pair_before = per_seed(pair0);
    }
  }
  for (const char* f : {"2", "3", "4"})
    if (wants(f)) {
      std::ifstream in(results / ("fig" + std::string(f)) / "table.md");
      out << in.rdbuf() << "\n";
    }
  if (claims) {
    const double zone_min = VerdictRule{}.zone_min_depth;
    std::vector<ClaimResult> list{
        judge_saturation(by_d),
        judge_bead_size(by_d),
        judge_wall_friction(by_mu),
        judge_janssen_by_friction(after),
        judge_zone_removed(before, after, zone_min),
        judge_coulomb_shares(wall_gain, pair_gain, wall_before, pair_before)};
    const std::string header =
        "# The paper's six claims (" + run.plan.scale.name + " scale, " +
        std::to_string(run.plan.seeds) + " seeds planned)\n\n" + run.plan.scale.rationale +
        ".\n\nA verdict is decisive only when the 95% Student-t interval over seeds (mean +- "
        "t_{n-1} se) lies on one side of the claim's threshold; the thresholds are in "
        "compare/README.md ('compare paper'). Claims 4 and 5 use compare's fit verdicts (90% "
        "bootstrap intervals over seeds, tolerance 5%, zone from " +
        g(zone_min) + " d). Figures: fig2/ to fig5/ beside this file.";
    const std::string text = format_claims(list, header);
    write_text(results / "claims.md", text);
    out << text;
    if (report) report->claims = list;
  }
  if (!notes.empty()) std::fprintf(stderr, "compare: %s", notes.c_str());
  return out.str();
}

}  // namespace siloscope::compare

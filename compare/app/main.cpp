// compare: sweep DEM silo columns over wall friction and bead size, fit Janssen and Vanel-Clement
// to the stress profiles, score the k(mu) predictions, print the fit-quality table.
#include <hdf5.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "paper_command.hpp"
#include "siloscope/compare/default_scenario.hpp"
#include "siloscope/compare/reference_study.hpp"
#include "siloscope/compare/html_report.hpp"
#include "siloscope/compare/pipeline.hpp"
#include "siloscope/compare/profile_file.hpp"
#include "siloscope/compare/range.hpp"
#include "siloscope/compare/slurm_executor.hpp"
#include "siloscope/dem/stage.hpp"

namespace fs = std::filesystem;
using namespace siloscope::compare;

namespace {

// The dem next to this executable (build/bin), else the one in PATH.
std::string default_dem() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && fs::exists(self.parent_path() / "dem")) return (self.parent_path() / "dem").string();
  return "dem";
}

void status(const std::string& line) { std::fprintf(stderr, "compare: %s\n", line.c_str()); }

std::string shortest(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// A finite number in an interval; CLI::Range alone lets NaN through (every comparison with it is
// false). The check runs while the command line is parsed, so a bad value stops compare before
// any DEM run.
CLI::Validator finite_in(double lo, bool lo_open, double hi, bool hi_open) {
  std::string domain = std::string(lo_open ? "(" : "[") + (std::isinf(lo) ? "-inf" : shortest(lo)) +
                       ", " + (std::isinf(hi) ? "inf" : shortest(hi)) + (hi_open ? ")" : "]");
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(begin, &end);
        if (end == begin || *end != '\0') return "'" + text + "' is not a number";
        const bool inside =
            std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
        if (!inside) return "must be a finite number in " + domain + ", not " + text;
        return {};
      },
      "in " + domain);
}

// A whole number >= min written in decimal digits (an unsigned option would take -1 as 2^64-1).
CLI::Validator whole_at_least(unsigned long long min) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const bool digits =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        const unsigned long long v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
        if (!digits || errno == ERANGE || v < min)
          return "'" + text + "' is not a whole number >= " + std::to_string(min);
        return {};
      },
      "whole number >= " + std::to_string(min));
}

// Every option of the comparison, as given on the command line.
struct Options {
  std::string mu_text = "0.2..1.0", d_text = "1", results = "results", format_text = "markdown";
  std::string scenario, dem = default_dem(), scaling_text = "similarity", packing_text = "auto";
  std::string gnuplot = "gnuplot", cache_dir, executor_name = "local", density_text = "bulk";
  std::vector<std::string> from, dem_sets, profiles;
  std::optional<double> radius, count, wall_velocity, packing_mu;
  std::optional<std::string> preset;
  int seeds = 2;
  std::uint64_t first_seed = 1;
  std::size_t jobs = std::max(1u, std::thread::hardware_concurrency());
  bool before_motion = false, no_plots = false, report = false, force = false;
  Provenance provenance;  // the command line and build, for report.html
  ProfileFileOptions profile_options;
  std::string chunk_value_text = "sum";
  SlurmOptions slurm;
  WindowOptions window;
  EnsembleOptions ensemble;  // stage empty: the sweep's or the run files' own
  AnalysisOptions analysis;
};

// The sweep: grid, scenario and where its DEM cases run.
void define_sweep_options(CLI::App& app, Options& o) {
  app.add_option("--mu", o.mu_text, "wall friction mu_w: a..b[:step] (step 0.2) or a list 0.2,0.5")
      ->capture_default_str();
  app.add_option("--d", o.d_text,
                 "bead diameters at fixed silo radius, in the fixed length unit: list or range "
                 "(step 1); each is run in its own units with R/d = --radius / d")
      ->capture_default_str();
  app.add_option("--seeds", o.seeds, "independent packings per point (>= 2 gives error bars)")
      ->capture_default_str()
      ->check(whole_at_least(1));
  app.add_option("--first-seed", o.first_seed, "seed of the first packing")
      ->capture_default_str()
      ->check(whole_at_least(0));
  app.add_option("--radius", o.radius,
                 "silo radius in the fixed length unit (default: the scenario's silo.radius)")
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option("--count", o.count,
                 "beads at d = 1; N(d) = count / d^3 keeps the fill (default: particles.count)")
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option("--preset", o.preset, "contact preset: landry or paper (docs/physics.md)");
  app.add_option("--wall-velocity", o.wall_velocity,
                 "velocity of the dragged wall, d/tau (motion.velocity)")
      ->check(finite_in(-INFINITY, true, INFINITY, true));
  app.add_flag("--before-motion", o.before_motion,
               "analyse the poured packings at the end of settle, before any wall motion");
}

// Analysing given files instead of running a sweep.
void define_input_options(CLI::App& app, Options& o) {
  app.add_option("--from", o.from, "analyse these run files instead of running a sweep");
  app.add_option(
      "--profile", o.profiles,
      "fit and judge profiles measured elsewhere, one file per seed: CSV (h or z, sigma_zz, "
      "[sigma_zz_se], [phi]) or LAMMPS fix ave/chunk output (compare/README.md)");
  app.add_option(
      "--stress-column", o.profile_options.stress_column,
      "--profile, LAMMPS chunk files: the column with sigma_zz times volume (e.g. v_szz)");
  app.add_option("--chunk-value", o.chunk_value_text,
                 "--profile, LAMMPS chunk files: sum (norm none) or mean (per bead) of that column")
      ->capture_default_str();
  app.add_option("--profile-rho", o.profile_options.rho,
                 "--profile: bulk density rho, m/d^3 (else the file's)")
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option("--profile-mu-w", o.profile_options.mu_w,
                 "--profile: wall friction mu_w (else the file's)")
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option(
         "--profile-mu", o.profile_options.mu,
         "--profile: bead-bead friction mu, for the k(mu) predictions (else the file's, or 0.5)")
      ->check(finite_in(0.0, false, INFINITY, true));
}

// Where results go and where the DEM cases run.
void define_execution_options(CLI::App& app, Options& o) {
  app.add_option("--results", o.results, "results directory: tables, summary.h5, plots/, cases/")
      ->capture_default_str();
  app.add_option("--cache", o.cache_dir, "DEM case cache (default: RESULTS/cases); may be shared");
  app.add_option("--format", o.format_text, "stdout table: markdown, csv or json")
      ->capture_default_str();
  app.add_option("--jobs,-j", o.jobs, "dem processes at once (local executor)")
      ->capture_default_str()
      ->check(whole_at_least(1));
  app.add_option("--executor", o.executor_name,
                 "where the DEM cases run: local (here, --jobs at a time) or slurm (one job "
                 "array; see README 'On a cluster')")
      ->capture_default_str();
  app.add_option("--threads", o.slurm.threads,
                 "OpenMP threads of each dem run (Slurm: --cpus-per-task)")
      ->capture_default_str()
      ->check(whole_at_least(1));
  app.add_option(
      "--slurm-opt", o.slurm.sbatch,
      "pass an option to sbatch as it is, e.g. --slurm-opt=--partition=short (repeatable)");
  app.add_option("--retries", o.slurm.retries, "Slurm: resubmissions of a failed task")
      ->capture_default_str()
      ->check(whole_at_least(0));
  app.add_flag("--submit-only", o.slurm.submit_only,
               "Slurm: submit the missing cases and return; the same command without it collects");
  app.add_option("--slurm-poll", o.slurm.poll_seconds, "Slurm: seconds between two squeue calls")
      ->capture_default_str()
      ->check(finite_in(0.0, true, 3600.0, false));
}

// The fit window and the reduction of the seeds to one profile.
void define_window_options(CLI::App& app, Options& o) {
  app.add_option("--window-top", o.window.exclude_top,
                 "fit window: leave out this many bead diameters below the free surface")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--window-bottom", o.window.exclude_bottom,
                 "fit window: leave out this many bead diameters above the floor")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
}

// The DEM scenario every case starts from and how the cases are made from it.
void define_scenario_options(CLI::App& app, Options& o) {
  app.add_option("--scenario", o.scenario,
                 "base scenario TOML (default: compare's embedded small silo)");
  app.add_option("--dem", o.dem, "dem executable")->capture_default_str();
  app.add_option("--dem-set", o.dem_sets,
                 "pass a scenario override to every case: --dem-set key=value");
  app.add_option("--scaling", o.scaling_text,
                 "bead sizes: similarity (same contact law in each bead's units) or fixed-material")
      ->capture_default_str();
  app.add_option(
         "--packing", o.packing_text,
         "auto, shared (all mu_w from one poured packing per seed) or own (each case pours)")
      ->capture_default_str();
  app.add_option("--packing-mu", o.packing_mu,
                 "wall friction of the shared pour (default: the scenario's)")
      ->check(finite_in(0.0, false, INFINITY, true));
}

// The profile reduction, the models' density and the verdict rule.
void define_analysis_options(CLI::App& app, Options& o) {
  app.add_option("--average", o.ensemble.average_time,
                 "average the profile over this many tau before the stage end (0: last sample)")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--surface-fraction", o.ensemble.surface_fraction,
                 "free surface where phi falls to this fraction of the bulk")
      ->capture_default_str()
      ->check(finite_in(0.0, true, 1.0, true));
  app.add_flag("--free-rho", o.analysis.free_rho,
               "fit rho in Janssen too (default: measured bulk rho)");
  app.add_option("--density", o.density_text,
                 "rho in the models: bulk (phi_bulk 6/pi, constant) or profile (measured phi(h))")
      ->capture_default_str();
  VerdictRule& verdict = o.analysis.verdict;
  app.add_option(
         "--chi2-max", verdict.chi2_max,
         "reason: a misfit beyond the seeds' errors is named above this chi2/dof (not decisive)")
      ->capture_default_str()
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option("--delta-aic", verdict.delta_aic,
                 "verdict: Vanel-Clement must lower AIC by more than this")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--zone-min", verdict.zone_min_depth,
                 "verdict: a hydrostatic zone must reach this many d into the fit window")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option(
         "--tolerance", verdict.tolerance,
         "verdict: Janssen holds when its RMS relative deviation's upper bound is within this")
      ->capture_default_str()
      ->check(finite_in(0.0, true, 1.0, false));
  app.add_option("--resamples", verdict.resamples,
                 "verdict: bootstrap resamples of the seeds (>= 200)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{200}, std::size_t{100000}));
  app.add_option("--bootstrap-seed", verdict.bootstrap_seed,
                 "verdict: seed of the bootstrap's random numbers (same seed, same table)")
      ->capture_default_str();
}

void define_output_options(CLI::App& app, Options& o) {
  app.add_flag("--no-plots", o.no_plots, "skip the gnuplot figures");
  app.add_flag(
      "--report", o.report,
      "also write RESULTS/report.html: one self-contained page with the table and figures");
  app.add_flag("--force", o.force, "overwrite an existing RESULTS/report.html");
  app.add_option("--gnuplot", o.gnuplot, "gnuplot executable")->capture_default_str();
}

// The comparison's options, in the order --help lists them.
void define_options(CLI::App& app, Options& o) {
  define_sweep_options(app, o);
  define_input_options(app, o);
  define_execution_options(app, o);
  define_window_options(app, o);
  define_scenario_options(app, o);
  define_analysis_options(app, o);
  define_output_options(app, o);
}

// Checks what the parser cannot (names of choices, option combinations) and completes the
// analysis settings; throws std::invalid_argument naming the option.
void validate(Options& o) {
  if (o.density_text != "bulk" && o.density_text != "profile")
    throw std::invalid_argument("--density '" + o.density_text + "': use bulk or profile");
  o.analysis.density_profile = o.density_text == "profile";
  o.analysis.window = o.window;
  if (o.executor_name != "local" && o.executor_name != "slurm")
    throw std::invalid_argument("--executor '" + o.executor_name + "': use local or slurm");
  if (o.executor_name == "local" && (o.slurm.submit_only || !o.slurm.sbatch.empty()))
    throw std::invalid_argument("--submit-only and --slurm-opt need --executor slurm");
}

// The report's settings shared by every source of rows.
ReportContext report_context(const Options& o) {
  ReportContext context;
  context.window = o.window;
  context.rule = o.analysis.verdict;
  context.se_floor_fraction = o.analysis.se_floor_fraction;
  context.average_time = o.ensemble.average_time;
  context.surface_fraction = o.ensemble.surface_fraction;
  context.free_rho = o.analysis.free_rho;
  context.density_profile = o.analysis.density_profile;
  return context;
}

// The table's rows and what the report says about where they come from.
struct Rows {
  std::vector<PointResult> rows;
  ReportContext context;
};

// --profile: one point from profiles measured elsewhere.
Rows analyze_profiles(Options& o) {
  Rows out{{}, report_context(o)};
  o.profile_options.radius = o.radius;
  o.profile_options.chunk_value = parse_chunk_value(o.chunk_value_text);
  std::vector<ExternalProfile> seeds;
  for (const std::string& path : o.profiles)
    seeds.push_back(read_profile_file(path, o.profile_options));
  PointResult point;
  point.mu_w = seeds.front().mu_w;
  point.analysis = analyze(make_profile_ensemble(seeds, o.ensemble), o.analysis);
  out.rows.push_back(std::move(point));
  out.context.stage = "profile";
  out.context.packing_note = "profiles given with --profile (" + seeds.front().format + ")";
  out.context.scaling = "the profiles' own units (d = 1)";
  return out;
}

// --from: the points of given run files.
Rows analyze_run_files(const Options& o) {
  Rows out{{}, report_context(o)};
  out.rows = analyze_files(o.from, o.ensemble, o.before_motion, o.analysis, &out.context.stage);
  out.context.packing_note = "run files given with --from";
  out.context.scaling = "own units of the runs (d = 1)";
  return out;
}

SweepOptions sweep_options(const Options& o) {
  SweepOptions sweep;
  sweep.mu_w = parse_range(o.mu_text, 0.2, "--mu");
  sweep.diameters = parse_range(o.d_text, 1.0, "--d");
  sweep.seeds = o.seeds;
  sweep.first_seed = o.first_seed;
  sweep.radius_fixed = o.radius;
  sweep.count_fixed = o.count;
  sweep.preset = o.preset;
  sweep.wall_velocity = o.wall_velocity;
  sweep.before_motion = o.before_motion;
  sweep.scaling = parse_scaling(o.scaling_text);
  sweep.packing = parse_packing_mode(o.packing_text);
  sweep.packing_mu_w = o.packing_mu;
  sweep.dem_sets = o.dem_sets;
  return sweep;
}

// The base scenario file: --scenario, or compare's embedded one written into the results.
fs::path base_scenario(const Options& o) {
  if (!o.scenario.empty()) {
    if (!fs::is_regular_file(o.scenario))
      throw std::invalid_argument("--scenario " + o.scenario + ": no such file");
    return o.scenario;
  }
  const fs::path base = fs::path(o.results) / "base-scenario.toml";
  std::ofstream(base) << default_base_scenario();
  return base;
}

std::unique_ptr<Executor> make_executor(const Options& o, const CaseCache& cache) {
  if (o.executor_name == "slurm")
    return std::make_unique<SlurmExecutor>(cache.cache_dir(), o.slurm);
  return std::make_unique<LocalExecutor>(o.slurm.threads);
}

// The sweep: runs (or finds cached) its DEM cases and analyses them; nothing while cases are
// still queued in Slurm (--submit-only).
std::optional<Rows> run_and_analyze_sweep(const Options& o) {
  const SweepOptions sweep = sweep_options(o);
  fs::create_directories(o.results);
  const fs::path results = o.results;
  const CaseCache cache(o.cache_dir.empty() ? results / "cases" : fs::path(o.cache_dir), o.dem,
                        base_scenario(o));
  RunnerOptions runner;
  runner.parallel = o.jobs;
  runner.progress = progress_wanted();
  const std::unique_ptr<Executor> executor = make_executor(o, cache);
  const SweepRun run = run_sweep(cache, sweep, *executor, runner);
  if (run.pending > 0) {
    status(std::to_string(run.pending) + " DEM case(s) queued or running in Slurm (cache " +
           cache.cache_dir().string() +
           "); run the same command without --submit-only to wait for them and write the "
           "tables");
    return std::nullopt;
  }
  status(std::to_string(run.total) + " DEM cases (" + std::to_string(run.plan.points.size()) +
         " points x " + std::to_string(o.seeds) + " seeds" +
         (run.packings.empty() ? "" : " + " + std::to_string(run.packings.size()) + " packings") +
         "): " + std::to_string(run.started) + " run now, " +
         std::to_string(run.total - run.started) + " from the cache " + cache.cache_dir().string());
  Rows out{analyze_sweep(run, o.ensemble, o.analysis), report_context(o)};
  out.context.stage = o.ensemble.stage.empty()
                          ? std::string(siloscope::dem::to_string(run.plan.stage))
                          : o.ensemble.stage;
  out.context.packing_note = run.plan.packing_note;
  out.context.scaling = std::string(to_string(sweep.scaling)) +
                        ", R = " + shortest(run.plan.radius_fixed) + " in the fixed unit (d = 1)";
  // On the embedded default, say where its fast shortcuts give other verdicts than the paper's
  // protocol at the reduced scale, and how the set-ups differ.
  if (o.scenario.empty())
    out.context.notes = reference_lines(out.rows, reduced_scale_verdicts(),
                                        embedded_default_against_reduced_scale());
  return out;
}

// The table on stdout, then its files, the HDF5 summary and the plots in the results directory.
void write_results(const Options& o, const Rows& rows, Format format,
                   std::chrono::steady_clock::time_point start) {
  const fs::path dir = o.results;
  std::cout << format_table(rows.rows, rows.context, format);
  std::cout.flush();
  const OutputFiles files = write_outputs(dir, rows.rows, rows.context, !o.no_plots, o.gnuplot);
  if (!files.plot_notice.empty()) status(files.plot_notice);
  if (o.report)
    write_html_report(dir / "report.html", rows.rows, rows.context, o.provenance, o.force);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char line[64];
  std::snprintf(line, sizeof line, "%.1f s", wall);
  status("wrote " + (dir / "table.{md,csv,json}").string() + ", " + (dir / "summary.h5").string() +
         (o.no_plots ? "" : ", " + (dir / "plots").string() + "/*.png") +
         (o.report ? ", " + (dir / "report.html").string() : "") + " in " + line);
}

// The comparison: rows from --profile, --from or a sweep, then the outputs.
int run_comparison(Options& o) {
  const auto start = std::chrono::steady_clock::now();
  const Format format = parse_format(o.format_text);
  validate(o);
  if (o.report) check_report_path(fs::path(o.results) / "report.html", o.force);
  std::optional<Rows> rows;
  if (!o.profiles.empty())
    rows = analyze_profiles(o);
  else if (!o.from.empty())
    rows = analyze_run_files(o);
  else
    rows = run_and_analyze_sweep(o);
  if (rows) write_results(o, *rows, format, start);
  return 0;
}

// Runs a command's work; its errors end here as one line and an exit status.
int guarded(const std::function<int()>& work) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors arrive as exceptions with their own text
  try {
    return work();
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "compare: %s\n", e.what());
    return 128 + e.signal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]) == "paper")
    return guarded([&] { return paper_command(argc - 1, argv + 1, default_dem()); });
  CLI::App app{
      "Siloscope compare: DEM silo columns against Janssen-type continuum theory.\n"
      "Runs (or finds in its cache) one DEM case per (mu_w, d, seed), averages the seeds, fits\n"
      "Janssen (free l) and Vanel-Clement (free a, l), scores the k(mu) predictions, and prints\n"
      "one row per (mu_w, d). See compare/README.md."};
  Options options;
  define_options(app, options);
  options.provenance = this_build(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "compare: error: %s (see compare --help)\n", e.what());
    return 1;
  }
  return guarded([&] { return run_comparison(options); });
}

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
#include <iostream>
#include <memory>
#include <thread>

#include "paper_command.hpp"
#include "siloscope/compare/default_scenario.hpp"
#include "siloscope/compare/pipeline.hpp"
#include "siloscope/compare/profile_file.hpp"
#include "siloscope/compare/range.hpp"
#include "siloscope/compare/slurm_executor.hpp"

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

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]) == "paper")
    return paper_command(argc - 1, argv + 1, default_dem());
  CLI::App app{
      "Siloscope compare: DEM silo columns against Janssen-type continuum theory.\n"
      "Runs (or finds in its cache) one DEM case per (mu_w, d, seed), averages the seeds, fits\n"
      "Janssen (free l) and Vanel-Clement (free a, l), scores the Jaky, Rankine-active and Walker\n"
      "k(mu) predictions, and prints one row per (mu_w, d). See compare/README.md."};
  std::string mu_text = "0.2..1.0", d_text = "1", results = "results", format_text = "markdown";
  std::string scenario, dem = default_dem(), scaling_text = "similarity", packing_text = "auto";
  std::string gnuplot = "gnuplot", cache_dir;
  std::vector<std::string> from, dem_sets;
  std::optional<double> radius, count, wall_velocity, packing_mu;
  std::optional<std::string> preset;
  int seeds = 2;
  std::uint64_t first_seed = 1;
  std::size_t jobs = std::max(1u, std::thread::hardware_concurrency());
  bool before_motion = false, no_plots = false;
  WindowOptions window;
  EnsembleOptions ensemble;
  ensemble.stage.clear();
  AnalysisOptions analysis;

  app.add_option("--mu", mu_text, "wall friction mu_w: a..b[:step] (step 0.2) or a list 0.2,0.5")
      ->capture_default_str();
  app.add_option("--d", d_text,
                 "bead diameters at fixed silo radius, in the fixed length unit: list or range "
                 "(step 1); each is run in its own units with R/d = --radius / d")
      ->capture_default_str();
  app.add_option("--seeds", seeds, "independent packings per point (>= 2 gives error bars)")
      ->capture_default_str()
      ->check(whole_at_least(1));
  app.add_option("--first-seed", first_seed, "seed of the first packing")
      ->capture_default_str()
      ->check(whole_at_least(0));
  app.add_option("--radius", radius,
                 "silo radius in the fixed length unit (default: the scenario's silo.radius)")
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option("--count", count,
                 "beads at d = 1; N(d) = count / d^3 keeps the fill (default: particles.count)")
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option("--preset", preset, "contact preset: landry or paper (docs/physics.md)");
  app.add_option("--wall-velocity", wall_velocity,
                 "velocity of the dragged wall, d/tau (motion.velocity)")
      ->check(finite_in(-INFINITY, true, INFINITY, true));
  app.add_flag("--before-motion", before_motion,
               "analyse the poured packings at the end of settle, before any wall motion");
  app.add_option("--from", from, "analyse these run files instead of running a sweep");
  std::vector<std::string> profiles;
  ProfileFileOptions profile_options;
  std::string chunk_value_text = "sum";
  app.add_option("--profile", profiles,
                 "fit and judge profiles measured elsewhere, one file per seed: CSV (h or z, sigma_zz, "
                 "[sigma_zz_se], [phi]) or LAMMPS fix ave/chunk output (compare/README.md)");
  app.add_option("--stress-column", profile_options.stress_column,
                 "--profile, LAMMPS chunk files: the column with sigma_zz times volume (e.g. v_szz)");
  app.add_option("--chunk-value", chunk_value_text,
                 "--profile, LAMMPS chunk files: sum (norm none) or mean (per bead) of that column")
      ->capture_default_str();
  app.add_option("--profile-rho", profile_options.rho, "--profile: bulk density rho, m/d^3 (else the file's)")
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option("--profile-mu-w", profile_options.mu_w, "--profile: wall friction mu_w (else the file's)")
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option("--profile-mu", profile_options.mu,
                 "--profile: bead-bead friction mu, for the k(mu) predictions (else the file's, or 0.5)")
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--results", results, "results directory: tables, summary.h5, plots/, cases/")
      ->capture_default_str();
  app.add_option("--cache", cache_dir, "DEM case cache (default: RESULTS/cases); may be shared");
  app.add_option("--format", format_text, "stdout table: markdown, csv or json")->capture_default_str();
  app.add_option("--jobs,-j", jobs, "dem processes at once (local executor)")
      ->capture_default_str()
      ->check(whole_at_least(1));
  std::string executor_name = "local";
  SlurmOptions slurm;
  app.add_option("--executor", executor_name,
                 "where the DEM cases run: local (here, --jobs at a time) or slurm (one job "
                 "array; see README 'On a cluster')")
      ->capture_default_str();
  app.add_option("--threads", slurm.threads,
                 "OpenMP threads of each dem run (Slurm: --cpus-per-task)")
      ->capture_default_str()
      ->check(whole_at_least(1));
  app.add_option(
      "--slurm-opt", slurm.sbatch,
      "pass an option to sbatch as it is, e.g. --slurm-opt=--partition=short (repeatable)");
  app.add_option("--retries", slurm.retries, "Slurm: resubmissions of a failed task")
      ->capture_default_str()
      ->check(whole_at_least(0));
  app.add_flag("--submit-only", slurm.submit_only,
               "Slurm: submit the missing cases and return; the same command without it collects");
  app.add_option("--slurm-poll", slurm.poll_seconds, "Slurm: seconds between two squeue calls")
      ->capture_default_str()
      ->check(finite_in(0.0, true, 3600.0, false));
  app.add_option("--window-top", window.exclude_top,
                 "fit window: leave out this many bead diameters below the free surface")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--window-bottom", window.exclude_bottom,
                 "fit window: leave out this many bead diameters above the floor")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--scenario", scenario, "base scenario TOML (default: compare's embedded small silo)");
  app.add_option("--dem", dem, "dem executable")->capture_default_str();
  app.add_option("--dem-set", dem_sets, "pass a scenario override to every case: --dem-set key=value");
  app.add_option("--scaling", scaling_text,
                 "bead sizes: similarity (same contact law in each bead's units) or fixed-material")
      ->capture_default_str();
  app.add_option("--packing", packing_text,
                 "auto, shared (all mu_w from one poured packing per seed) or own (each case pours)")
      ->capture_default_str();
  app.add_option("--packing-mu", packing_mu,
                 "wall friction of the shared pour (default: the scenario's)")
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--average", ensemble.average_time,
                 "average the profile over this many tau before the stage end (0: last sample)")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--surface-fraction", ensemble.surface_fraction,
                 "free surface where phi falls to this fraction of the bulk")
      ->capture_default_str()
      ->check(finite_in(0.0, true, 1.0, true));
  app.add_flag("--free-rho", analysis.free_rho, "fit rho in Janssen too (default: measured bulk rho)");
  std::string density_text = "bulk";
  app.add_option("--density", density_text,
                 "rho in the models: bulk (phi_bulk 6/pi, constant) or profile (measured phi(h))")
      ->capture_default_str();
  app.add_option("--chi2-max", analysis.verdict.chi2_max,
                 "reason: a misfit beyond the seeds' errors is named above this chi2/dof (not decisive)")
      ->capture_default_str()
      ->check(finite_in(0.0, true, INFINITY, true));
  app.add_option("--delta-aic", analysis.verdict.delta_aic,
                 "verdict: Vanel-Clement must lower AIC by more than this")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--zone-min", analysis.verdict.zone_min_depth,
                 "verdict: a hydrostatic zone must reach this many d into the fit window")
      ->capture_default_str()
      ->check(finite_in(0.0, false, INFINITY, true));
  app.add_option("--tolerance", analysis.verdict.tolerance,
                 "verdict: Janssen holds when its RMS relative deviation's upper bound is within this")
      ->capture_default_str()
      ->check(finite_in(0.0, true, 1.0, false));
  app.add_option("--resamples", analysis.verdict.resamples,
                 "verdict: bootstrap resamples of the seeds (>= 200)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{200}, std::size_t{100000}));
  app.add_option("--bootstrap-seed", analysis.verdict.bootstrap_seed,
                 "verdict: seed of the bootstrap's random numbers (same seed, same table)")
      ->capture_default_str();
  app.add_flag("--no-plots", no_plots, "skip the gnuplot figures");
  app.add_option("--gnuplot", gnuplot, "gnuplot executable")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "compare: error: %s (see compare --help)\n", e.what());
    return 1;
  }
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors arrive as exceptions with their own text
  const auto start = std::chrono::steady_clock::now();
  try {
    const Format format = parse_format(format_text);
    analysis.window = window;
    if (density_text != "bulk" && density_text != "profile")
      throw std::invalid_argument("--density '" + density_text + "': use bulk or profile");
    analysis.density_profile = density_text == "profile";
    const fs::path dir = results;
    std::vector<PointResult> rows;
    ReportContext context;
    context.window = window;
    context.rule = analysis.verdict;
    context.se_floor_fraction = analysis.se_floor_fraction;
    context.average_time = ensemble.average_time;
    context.surface_fraction = ensemble.surface_fraction;
    context.free_rho = analysis.free_rho;
    context.density_profile = analysis.density_profile;

    if (!profiles.empty()) {
      profile_options.radius = radius;
      profile_options.chunk_value = parse_chunk_value(chunk_value_text);
      std::vector<ExternalProfile> seeds;
      for (const std::string& path : profiles) seeds.push_back(read_profile_file(path, profile_options));
      PointResult point;
      point.mu_w = seeds.front().mu_w;
      point.analysis = analyze(make_profile_ensemble(seeds, ensemble), analysis);
      rows.push_back(std::move(point));
      context.stage = "profile";
      context.packing_note = "profiles given with --profile (" + seeds.front().format + ")";
      context.scaling = "the profiles' own units (d = 1)";
    } else if (!from.empty()) {
      rows = analyze_files(from, ensemble, before_motion, analysis, &context.stage);
      context.packing_note = "run files given with --from";
      context.scaling = "own units of the runs (d = 1)";
    } else {
      SweepOptions sweep;
      sweep.mu_w = parse_range(mu_text, 0.2, "--mu");
      sweep.diameters = parse_range(d_text, 1.0, "--d");
      sweep.seeds = seeds;
      sweep.first_seed = first_seed;
      sweep.radius_fixed = radius;
      sweep.count_fixed = count;
      sweep.preset = preset;
      sweep.wall_velocity = wall_velocity;
      sweep.before_motion = before_motion;
      sweep.scaling = parse_scaling(scaling_text);
      sweep.packing = parse_packing_mode(packing_text);
      sweep.packing_mu_w = packing_mu;
      sweep.dem_sets = dem_sets;
      fs::create_directories(dir);
      fs::path base = scenario;
      if (!base.empty() && !fs::is_regular_file(base))
        throw std::invalid_argument("--scenario " + scenario + ": no such file");
      if (base.empty()) {
        base = dir / "base-scenario.toml";
        std::ofstream(base) << default_base_scenario();
      }
      const CaseCache cache(cache_dir.empty() ? dir / "cases" : fs::path(cache_dir), dem, base);
      RunnerOptions runner;
      runner.parallel = jobs;
      runner.progress = progress_wanted();
      std::unique_ptr<Executor> executor;
      if (executor_name == "local")
        executor = std::make_unique<LocalExecutor>(slurm.threads);
      else if (executor_name == "slurm")
        executor = std::make_unique<SlurmExecutor>(cache.cache_dir(), slurm);
      else
        throw std::invalid_argument("--executor '" + executor_name + "': use local or slurm");
      if (executor_name == "local" && (slurm.submit_only || !slurm.sbatch.empty()))
        throw std::invalid_argument("--submit-only and --slurm-opt need --executor slurm");
      const SweepRun run = run_sweep(cache, sweep, *executor, runner);
      if (run.pending > 0) {
        status(std::to_string(run.pending) + " DEM case(s) queued or running in Slurm (cache " +
               cache.cache_dir().string() +
               "); run the same command without --submit-only to wait for them and write the "
               "tables");
        return 0;
      }
      status(std::to_string(run.total) + " DEM cases (" + std::to_string(run.plan.points.size()) +
             " points x " + std::to_string(seeds) + " seeds" +
             (run.packings.empty() ? "" : " + " + std::to_string(run.packings.size()) + " packings") +
             "): " + std::to_string(run.started) + " run now, " +
             std::to_string(run.total - run.started) + " from the cache " + cache.cache_dir().string());
      rows = analyze_sweep(run, ensemble, analysis);
      context.stage = ensemble.stage.empty() ? run.plan.stage : ensemble.stage;
      context.packing_note = run.plan.packing_note;
      char radius_text[32];
      std::snprintf(radius_text, sizeof radius_text, "%g", run.plan.radius_fixed);
      context.scaling = std::string(to_string(sweep.scaling)) + ", R = " + radius_text +
                        " in the fixed unit (d = 1)";
    }
    std::cout << format_table(rows, context, format);
    std::cout.flush();
    const OutputFiles files = write_outputs(dir, rows, context, !no_plots, gnuplot);
    if (!files.plot_notice.empty()) status(files.plot_notice);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char line[64];
    std::snprintf(line, sizeof line, "%.1f s", wall);
    status("wrote " + (dir / "table.{md,csv,json}").string() + ", " + (dir / "summary.h5").string() +
           (no_plots ? "" : ", " + (dir / "plots").string() + "/*.png") + " in " + line);
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "compare: %s\n", e.what());
    return 128 + e.signal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

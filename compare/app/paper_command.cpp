// `compare paper`: the paper's Figs. 2-5 and its claims as one command (compare/README.md).
#include "paper_command.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "siloscope/compare/html_report.hpp"
#include "siloscope/compare/paper_plan.hpp"
#include "siloscope/compare/paper_run.hpp"
#include "siloscope/compare/range.hpp"

namespace fs = std::filesystem;

namespace siloscope::compare {

int paper_command(int argc, char** argv, const std::string& default_dem) {
  CLI::App app{
      "compare paper: the paper's experiments (Figs. 2-5) on the case cache, and a verdict on "
      "each\n"
      "of its six claims. --dry-run prints the cases and their estimated CPU time only."};
  app.name("compare paper");
  std::string figure = "all", scale_name = "paper", format = "markdown", results = "results/paper";
  std::string cache_dir, dem = default_dem, gnuplot = "gnuplot";
  int seeds = 5;
  std::uint64_t first_seed = 1;
  std::size_t jobs = std::max(1u, std::thread::hardware_concurrency());
  bool dry_run = false, cached_only = false, report = false, force = false;
  double rate = kParticleStepsPerCoreSecond;
  std::string d_text, mu_text;
  app.add_option("--figure", figure, "2, 3, 4, 5, claims or all")->capture_default_str();
  app.add_option("--scale", scale_name, "paper (the paper's set-up) or reduced (about an hour)")
      ->capture_default_str();
  app.add_option("--seeds", seeds, "independent packings per point")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--first-seed", first_seed, "seed of the first packing")->capture_default_str();
  app.add_option("--d", d_text,
                 "only these bead sizes of Fig. 2 (e.g. 2,3; default: the scale's all)");
  app.add_option("--mu", mu_text,
                 "only these wall frictions of Figs. 3 and 5 (e.g. 0.2,0.6; default: all)");
  app.add_flag("--dry-run", dry_run, "print the cases and their estimated CPU time, run nothing");
  app.add_option("--rate", rate,
                 "for --dry-run: particle-steps/s of one core of this machine (the rate dem "
                 "prints after a run); the default is the benchmark's")
      ->capture_default_str();
  app.add_flag("--cached-only", cached_only,
               "run no DEM case: draw the figures and claims from the cases already cached");
  app.add_option("--format", format, "markdown or json")->capture_default_str();
  app.add_option("--results", results, "results directory: figN/, claims.md")
      ->capture_default_str();
  app.add_flag("--report", report,
               "also write RESULTS/report.html: the claims and Fig. 5's profiles on one page");
  app.add_flag("--force", force, "overwrite an existing RESULTS/report.html");
  app.add_option("--cache", cache_dir, "DEM case cache (default: RESULTS/cases); may be shared");
  app.add_option("--jobs,-j", jobs, "dem processes at once")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{4096}));
  app.add_option("--dem", dem, "dem executable")->capture_default_str();
  app.add_option("--gnuplot", gnuplot, "gnuplot executable")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "compare: error: %s (see compare paper --help)\n", e.what());
    return 1;
  }
  if (format != "markdown" && format != "json")
    throw std::invalid_argument("--format '" + format + "': use markdown or json");
  const PaperScale scale =
      restrict_scale(paper_scale(scale_name),
                     d_text.empty() ? std::vector<double>{} : parse_range(d_text, 1.0, "--d"),
                     mu_text.empty() ? std::vector<double>{} : parse_range(mu_text, 0.2, "--mu"));
  PaperPlan plan = plan_paper(scale, figure, seeds, first_seed, rate);
  if (dry_run) {
    plan.cores = static_cast<int>(jobs);  // one dem per core
    std::cout << format_plan(plan, format);
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = results;
  const fs::path report_path = dir / "report.html";
  if (report) check_report_path(report_path, force);  // before any case runs
  fs::create_directories(dir);
  const CaseCache cache(cache_dir.empty() ? dir / "cases" : fs::path(cache_dir), dem, {});
  RunnerOptions runner;
  runner.parallel = jobs;
  runner.progress = progress_wanted();
  LocalExecutor executor(1);
  const PaperRun run = run_paper(cache, plan, executor, runner, cached_only);
  std::fprintf(stderr, "compare: %zu DEM cases: %zu run now, the rest from the cache %s\n",
               plan.cases.size(), run.started, cache.cache_dir().c_str());
  PaperReport page;
  std::cout << write_paper_results(run, dir, gnuplot, figure == "all" || figure == "claims", &page);
  if (report) {
    Provenance made = this_build(argc, argv);  // argv[0] is "paper"
    made.command_line = "compare " + made.command_line;
    write_html_report(report_path, page.fig5, page.fig5_context, made, force,
                      claim_rows(page.claims));
    std::fprintf(stderr, "compare: wrote %s\n", report_path.c_str());
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "compare: wrote %s in %.1f s\n", dir.c_str(), wall);
  return 0;
}

}  // namespace siloscope::compare

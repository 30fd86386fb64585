// Sweep execution, analysis of run files and output writing (see pipeline.hpp).
#include "siloscope/compare/pipeline.hpp"

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "siloscope/compare/plots.hpp"

namespace siloscope::compare {
namespace fs = std::filesystem;

dem::RunData read_run(const std::string& path) {
  if (!fs::exists(path)) throw std::invalid_argument("run file " + path + " does not exist");
  try {
    return dem::read_run_file(path);
  } catch (const std::exception& e) {
    const std::string what = e.what();
    const std::string hint =
        " (not a complete dem run file, or one written by an older dem: rerun it)";
    throw std::invalid_argument(what.find(path) != std::string::npos ? what + hint
                                                                     : path + ": " + what + hint);
  }
}

SweepRun run_sweep(const CaseCache& cache, const SweepOptions& options,
                   const RunnerOptions& runner) {
  LocalExecutor local(1);
  return run_sweep(cache, options, local, runner);
}

SweepRun run_sweep(const CaseCache& cache, const SweepOptions& options, Executor& executor,
                   const RunnerOptions& runner) {
  SweepRun run;
  run.plan = plan_sweep(cache, options);
  cache.check_dem();
  std::set<std::string> keys;
  for (const CaseSpec& spec : run.plan.packings) run.packings.push_back(cache.resolve(spec));
  for (const Case& c : run.packings) keys.insert(c.key);
  RunnerOptions r = runner;
  if (!run.packings.empty()) {
    r.noun = "packings";
    run.started += cache.ensure(run.packings, executor, r);
    for (const Case& c : run.packings) run.pending += !c.done();
    // The cases name their packing's run file: they wait for the packings (--submit-only).
    if (run.pending > 0) {
      run.total = keys.size();
      return run;
    }
    attach_packings(run.plan, run.packings);
  }
  std::vector<Case> all;
  for (const CasePoint& point : run.plan.points) {
    std::vector<Case> seeds;
    for (const CaseSpec& spec : point.seeds) seeds.push_back(cache.resolve(spec));
    for (const Case& c : seeds) keys.insert(c.key);
    all.insert(all.end(), seeds.begin(), seeds.end());
    run.cases.push_back(std::move(seeds));
  }
  r.noun = "DEM cases";
  run.started += cache.ensure(all, executor, r);
  std::set<std::string> waiting;
  for (const Case& c : all)
    if (!c.done()) waiting.insert(c.key);
  run.pending = waiting.size();
  run.total = keys.size();
  return run;
}

std::vector<PointResult> analyze_sweep(const SweepRun& run, EnsembleOptions ensemble,
                                       const AnalysisOptions& analysis) {
  if (ensemble.stage.empty()) ensemble.stage = dem::to_string(run.plan.stage);
  std::vector<PointResult> out;
  for (std::size_t i = 0; i < run.plan.points.size(); ++i) {
    std::vector<dem::RunData> runs;
    std::vector<std::string> paths;
    PointResult p;
    p.mu_w = run.plan.points[i].mu_w;
    p.diameter = run.plan.points[i].diameter;
    for (const Case& c : run.cases[i]) {
      paths.push_back(c.run_path().string());
      runs.push_back(read_run(paths.back()));
      p.case_keys.push_back(c.key);
    }
    p.analysis = analyze(make_ensemble(runs, paths, ensemble), analysis);
    out.push_back(std::move(p));
  }
  return out;
}

std::string seed_group_key(const std::string& scenario_toml) {
  namespace keys = dem::scenario_keys;
  // A key's line in the TOML dem writes: "name = ..." inside its [table].
  const auto is_key = [](const auto& k, std::string_view section, std::string_view line) {
    if (k.table() != section || line.rfind(k.name(), 0) != 0) return false;
    const std::size_t after = line.find_first_not_of(' ', k.name().size());
    return after != std::string_view::npos && line[after] == '=';
  };
  std::istringstream in(scenario_toml);
  std::string line, section, key;
  while (std::getline(in, line)) {
    if (line.size() > 1 && line.front() == '[' && line.back() == ']')
      section = line.substr(1, line.size() - 2);
    if (is_key(keys::seed, section, line) || is_key(keys::threads, section, line) ||
        is_key(keys::initial_packing, section, line))
      continue;
    key += line + "\n";
  }
  return key;
}

std::vector<PointResult> analyze_files(const std::vector<std::string>& paths,
                                       EnsembleOptions ensemble, bool before_motion,
                                       const AnalysisOptions& analysis, std::string* stage_used) {
  if (paths.empty()) throw std::invalid_argument("--from needs at least one run file");
  // Group by the resolved scenario without its seed and thread count.
  std::map<std::string, std::vector<std::size_t>> groups;
  std::vector<std::string> order;
  std::vector<dem::RunData> runs;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    runs.push_back(read_run(paths[i]));
    const std::string key = seed_group_key(runs.back().scenario_toml);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(i);
  }
  std::vector<PointResult> out;
  for (const std::string& key : order) {
    const std::vector<std::size_t>& members = groups[key];
    EnsembleOptions options = ensemble;
    if (options.stage.empty()) {
      const dem::RunData& r = runs[members.front()];
      auto has = [&](dem::Stage stage) {
        const std::string name(dem::to_string(stage));
        for (const std::string& n : r.stage_names)
          if (n == name) {
            try {
              r.last_sample_of(name);
              return true;
            } catch (const std::exception&) {
              return false;
            }
          }
        return false;
      };
      using dem::Stage;
      const Stage stage = before_motion        ? Stage::settle
                          : has(Stage::relax)  ? Stage::relax
                          : has(Stage::motion) ? Stage::motion
                                               : Stage::settle;
      options.stage = dem::to_string(stage);
    }
    if (stage_used) *stage_used = options.stage;
    std::vector<dem::RunData> group;
    std::vector<std::string> names;
    for (std::size_t i : members) {
      group.push_back(runs[i]);
      names.push_back(paths[i]);
    }
    PointResult p;
    p.mu_w = group.front().mu_cylinder;
    p.diameter = 1.0;
    p.analysis = analyze(make_ensemble(group, names, options), analysis);
    out.push_back(std::move(p));
  }
  return out;
}

OutputFiles write_outputs(const fs::path& dir, const std::vector<PointResult>& rows,
                          const ReportContext& context, bool plots, const std::string& gnuplot) {
  OutputFiles files;
  fs::create_directories(dir);
  for (Format f : {Format::markdown, Format::csv, Format::json}) {
    const fs::path path = dir / ("table." + std::string(extension(f)));
    std::ofstream out(path);
    out << format_table(rows, context, f);
    if (!out) throw std::runtime_error("cannot write " + path.string());
    files.written.push_back(path);
  }
  write_summary(dir / "summary.h5", rows, context);
  files.written.push_back(dir / "summary.h5");
  if (plots) {
    const PlotOutcome outcome = write_plots(dir / "plots", rows, gnuplot);
    files.plot_notice = outcome.notice;
    files.written.insert(files.written.end(), outcome.images.begin(), outcome.images.end());
  }
  return files;
}

}  // namespace siloscope::compare

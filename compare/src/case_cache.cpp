// Case resolution through dem's scenario library, hashing and running the missing cases (see
// case_cache.hpp).
#include "siloscope/compare/case_cache.hpp"

#include <xxhash.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/run_file_paths.hpp"
#include "siloscope/dem/run_file_reader.hpp"
#include "siloscope/dem/version.hpp"

namespace siloscope::compare {
namespace fs = std::filesystem;

std::string content_hash(std::string_view text) {
  const XXH128_hash_t hash = XXH3_128bits(text.data(), text.size());
  char buffer[33];
  std::snprintf(buffer, sizeof buffer, "%016llx%016llx",
                static_cast<unsigned long long>(hash.high64),
                static_cast<unsigned long long>(hash.low64));
  return buffer;
}

bool Case::done() const {
  std::error_code ec;
  return fs::is_regular_file(run_path(), ec);
}

CaseCache::CaseCache(fs::path cache_dir, std::string dem, fs::path base_scenario)
    : cache_dir_(fs::absolute(cache_dir).lexically_normal()), dem_(std::move(dem)),
      base_scenario_(std::move(base_scenario)) {
  if (!base_scenario_.empty()) base_scenario_ = fs::absolute(base_scenario_);
}

dem::Scenario CaseCache::scenario(const std::vector<std::string>& sets) const {
  return dem::Scenario::load(base_scenario_.string(), sets);
}

void CaseCache::check_dem() const {
  const CommandOutput out = capture({dem_, "--version"});
  std::string reported = out.out;
  while (!reported.empty() && (reported.back() == '\n' || reported.back() == '\r'))
    reported.pop_back();
  const std::string linked = dem::version_line();
  if (out.exit_code == 0 && reported == linked) return;
  throw std::runtime_error(
      "'" + dem_ + " --version' " +
      (out.exit_code == 0 ? "reports '" + reported + "'"
                          : "failed (exit " + std::to_string(out.exit_code) + ")") +
      ", but compare resolves the cases with '" + linked +
      "': build dem and compare from the same tree, or give the matching one with --dem");
}

namespace {

// The resolved scenario as it decides a case's results: without its `threads` line (the thread
// count does not change what a run computes) and with the cache directory's absolute path
// replaced by "$CACHE" (a case started from a cached packing names its run file).
// With `as_recorded`, also without comment lines (dem's header line and the case label are not
// part of the scenario a run file records) and with a packing in any cache named by its case
// folder only (a cache may have been moved since the run).
std::string canonical_scenario(const std::string& toml, const fs::path& cache_dir,
                               bool as_recorded) {
  namespace keys = dem::scenario_keys;
  std::string root = cache_dir.string();
  while (root.size() > 1 && root.back() == '/') root.pop_back();
  std::istringstream in(toml);
  std::string line, canonical;
  while (std::getline(in, line)) {
    if (line.rfind(keys::threads.name(), 0) == 0 && line.find('=') != std::string::npos) continue;
    if (as_recorded && line.rfind('#', 0) == 0) continue;
    for (auto pos = line.find(root); pos != std::string::npos; pos = line.find(root, pos))
      line.replace(pos, root.size(), "$CACHE");
    const std::string packing = std::string(keys::initial_packing.name()) + " = \"",
                      tail = "/run.h5\"";
    if (as_recorded && line.rfind(packing, 0) == 0 && line.size() > packing.size() + tail.size() &&
        line.compare(line.size() - tail.size(), tail.size(), tail) == 0) {
      const fs::path run = line.substr(packing.size(), line.size() - packing.size() - 1);
      line = packing + "$CACHE/" + run.parent_path().filename().string() + tail;
    }
    canonical += line;
    canonical += '\n';
  }
  return canonical;
}

// "table.key = value" of the first line where two canonical scenarios differ, for each of them.
std::pair<std::string, std::string> first_difference(const std::string& a, const std::string& b) {
  std::istringstream in_a(a), in_b(b);
  std::string line_a, line_b, table;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(in_a, line_a));
    const bool more_b = static_cast<bool>(std::getline(in_b, line_b));
    if (!more_a && !more_b) return {"", ""};
    if (!more_a) line_a = "(nothing)";
    if (!more_b) line_b = "(nothing)";
    if (line_a != line_b) {
      auto name = [&](const std::string& l) {
        return table.empty() || l.rfind('[', 0) == 0 || l == "(nothing)" ? l : table + "." + l;
      };
      return {name(line_a), name(line_b)};
    }
    if (line_a.rfind('[', 0) == 0) table = line_a.substr(1, line_a.find(']') - 1);
  }
}

}  // namespace

void CaseCache::check_run(const Case& c) const {
  const std::string path = c.run_path().string();
  const std::string remedy = "; remove it and run again (the case then reruns)";
  std::string recorded;
  long revision = -1;
  try {
    const dem::h5::File f = dem::h5::File::open_read(path);
    recorded = f.read_string("/parameters/scenario_toml");
    if (f.has_attribute("/h5md/creator", "results_revision"))
      revision =
          static_cast<long>(f.read_ints_attribute("/h5md/creator", "results_revision").at(0));
  } catch (const std::exception& e) {
    throw std::runtime_error(path + " (case " + c.label + ") is not a readable run file (" +
                             e.what() + ")" + remedy);
  }
  const long expected_revision = dem::kResultsRevision;
  if (revision != expected_revision)
    throw std::runtime_error(path + " is not the run of its case " + c.label +
                             ": it was written by dem results revision " +
                             std::to_string(revision) + ", the case is for revision " +
                             std::to_string(expected_revision) + remedy);
  const std::string run = canonical_scenario(recorded, cache_dir_, true);
  const std::string wanted = canonical_scenario(c.toml, cache_dir_, true);
  if (run != wanted) {
    const auto [in_run, in_case] = first_difference(run, wanted);
    throw std::runtime_error(path + " is not the run of its case " + c.label +
                             ": its scenario has " + in_run + " where the case has " + in_case +
                             remedy);
  }
}

Case CaseCache::resolve(const CaseSpec& spec) const {
  Case c;
  c.label = spec.label;
  c.toml = scenario(spec.sets).resolved_text();
  c.key = content_hash(canonical_scenario(c.toml, cache_dir_, false));
  c.dir = cache_dir_ / c.key;
  fs::create_directories(c.dir);
  if (!fs::exists(c.scenario_path())) {
    const fs::path temporary = c.dir / "scenario.toml.tmp";
    {
      std::ofstream out(temporary);
      out << "# " << spec.label << "\n" << c.toml;
      if (!out) throw std::runtime_error("cannot write " + temporary.string());
    }
    fs::rename(temporary, c.scenario_path());
  }
  return c;
}

std::size_t CaseCache::ensure(const std::vector<Case>& cases, const RunnerOptions& options) const {
  LocalExecutor local(1);
  return ensure(cases, local, options);
}

std::size_t CaseCache::ensure(const std::vector<Case>& cases, Executor& executor,
                              const RunnerOptions& options) const {
  std::vector<CaseTask> tasks;
  std::vector<const Case*> owners;
  std::set<std::string> seen;
  // Every cached run file is checked before any run starts: a wrong one stops the sweep at once.
  for (const Case& c : cases)
    if (c.done() && seen.insert(c.key).second) check_run(c);
  seen.clear();
  for (const Case& c : cases) {
    if (c.done() || !seen.insert(c.key).second) continue;
    // dem writes a run's sidecars after its run file, so sidecars without their run file are
    // left from a run file that was removed; stale, and dem would refuse to overwrite them. An
    // interrupted run (its checkpoint beside the run file) is resumed and keeps what it has.
    const std::string run = c.run_path().string();
    if (!fs::exists(dem::checkpoint_path_for(run)))
      for (const char* extension : {".xdmf", ".dump"}) fs::remove(dem::sidecar_path(run, extension));
    tasks.push_back({c.label, c.dir});
    owners.push_back(&c);
  }
  if (tasks.empty()) return 0;
  const std::vector<TaskOutcome> outcomes = executor.run(tasks, dem_, options);
  std::string failures;
  std::size_t failed = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (outcomes[i].pending) continue;
    if (owners[i]->done()) {
      check_run(*owners[i]);
      continue;
    }
    ++failed;
    if (failed <= 3) {
      const std::string last = last_line_of(owners[i]->log_path().string());
      const std::string why = outcomes[i].detail.empty()
                                  ? "exit " + std::to_string(outcomes[i].exit_code)
                                  : outcomes[i].detail;
      failures += (failures.empty() ? "" : "; ") + owners[i]->label + " (" + why + ", " +
                  owners[i]->log_path().string() + (last.empty() ? "" : ": " + last) + ")";
    }
  }
  if (failed > 0)
    throw std::runtime_error(std::to_string(failed) + " of " + std::to_string(tasks.size()) +
                             " DEM runs failed: " + failures + (failed > 3 ? "; ..." : "") +
                             "; the finished ones are cached, fix the input and run again");
  return tasks.size();
}

}  // namespace siloscope::compare

// Case resolution through `dem show`, hashing and running the missing cases (see case_cache.hpp).
#include "siloscope/compare/case_cache.hpp"

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace siloscope::compare {
namespace fs = std::filesystem;

std::uint64_t fnv1a_64(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::string hex_key(std::uint64_t hash) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(hash));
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

std::string CaseCache::show(const std::vector<std::string>& sets) const {
  std::vector<std::string> argv{dem_, "show"};
  if (!base_scenario_.empty()) argv.push_back(base_scenario_.string());
  for (const std::string& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  const CommandOutput out = capture(argv);
  if (out.exit_code != 0) {
    std::string message = out.err.empty() ? out.out : out.err;
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r')) message.pop_back();
    throw std::runtime_error("'" + dem_ + " show' refused the scenario (exit " +
                             std::to_string(out.exit_code) + "): " + message);
  }
  if (out.out.empty()) throw std::runtime_error("'" + dem_ + " show' printed nothing");
  return out.out;
}

bool CaseCache::dem_has_key(const std::string& key) const {
  const CommandOutput out = capture({dem_, "keys"});
  if (out.exit_code != 0) return false;
  std::istringstream in(out.out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    if (words >> first && first == key) return true;
  }
  return false;
}

namespace {

// What decides `dem show`'s answer for a spec: the dem executable (path, size, modification
// time), the base scenario's text and the overrides.
std::string spec_identity(const std::string& dem, const fs::path& base,
                          const std::vector<std::string>& sets) {
  std::string id = dem + "\n";
  std::error_code ec;
  fs::path exe = dem;
  if (exe.filename() == exe) exe.clear();  // looked up in PATH: identified by name only
  if (!exe.empty() && fs::exists(exe, ec)) {
    id += std::to_string(fs::file_size(exe, ec)) + " ";
    id += std::to_string(fs::last_write_time(exe, ec).time_since_epoch().count()) + "\n";
  }
  if (!base.empty()) {
    std::ifstream in(base);
    std::ostringstream text;
    text << in.rdbuf();
    id += text.str();
  }
  for (const std::string& s : sets) id += "\n--set " + s;
  return id;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Case CaseCache::resolve(const CaseSpec& spec) const {
  Case c;
  c.label = spec.label;
  // A spec resolved before by the same dem and base is looked up instead of asking `dem show`.
  const fs::path memo = cache_dir_ / "resolved" /
                        hex_key(fnv1a_64(spec_identity(dem_, base_scenario_, spec.sets)));
  if (fs::exists(memo)) {
    const std::string key = read_text(memo);
    const fs::path scenario = cache_dir_ / key / "scenario.toml";
    if (key.size() == 16 && fs::exists(scenario)) {
      c.key = key;
      c.dir = scenario.parent_path();
      c.toml = read_text(scenario);
      c.toml.erase(0, c.toml.find('\n') + 1);  // the label line written below
      return c;
    }
  }
  c.toml = show(spec.sets);
  std::istringstream in(c.toml);
  std::string line, canonical;
  std::string root = cache_dir_.string();
  while (root.size() > 1 && root.back() == '/') root.pop_back();
  while (std::getline(in, line)) {
    if (line.rfind("threads", 0) == 0 && line.find('=') != std::string::npos) continue;
    for (auto pos = line.find(root); pos != std::string::npos; pos = line.find(root, pos))
      line.replace(pos, root.size(), "$CACHE");
    canonical += line;
    canonical += '\n';
  }
  c.key = hex_key(fnv1a_64(canonical));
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
  fs::create_directories(memo.parent_path());
  const fs::path temporary = memo.string() + ".tmp";
  std::ofstream(temporary) << c.key;
  fs::rename(temporary, memo);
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
  for (const Case& c : cases) {
    if (c.done() || !seen.insert(c.key).second) continue;
    tasks.push_back({c.label, c.dir});
    owners.push_back(&c);
  }
  if (tasks.empty()) return 0;
  const std::vector<TaskOutcome> outcomes = executor.run(tasks, dem_, options);
  std::string failures;
  std::size_t failed = 0;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (owners[i]->done() || outcomes[i].pending) continue;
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

// Content-addressed cache of DEM cases: a case is a fully resolved scenario (resolved in-process
// through dem's scenario library, the text `dem show` prints), its key the XXH3 128-bit hash of
// that text, its home CACHE/<key>/{scenario.toml, run.h5, dem.log}
// (CACHE is RESULTS/cases unless given).
// A run.h5 that exists is complete (dem writes it to a temporary name and renames it), so a
// second identical sweep starts no run and an interrupted one resumes where it stopped. A run
// file records the scenario it ran (/parameters/scenario_toml); it is used only when that is
// the case's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "siloscope/compare/executor.hpp"
#include "siloscope/compare/job_runner.hpp"
#include "siloscope/dem/scenario.hpp"

namespace siloscope::compare {

// XXH3 128-bit hash (xxHash) of text as 32 hex digits: the case key, and the plots' inputs stamp.
std::string content_hash(std::string_view text);

// One DEM case before resolution: the base scenario with every override in sets ("key=value",
// from scenario_keys' set(); later ones win).
struct CaseSpec {
  std::string label;  // for progress and errors, e.g. "mu_w=0.4 d=1 seed=2"
  std::vector<std::string> sets;
};

struct Case {
  std::string label;
  std::string key;
  std::string toml;  // the resolved scenario text (dem's Scenario::resolved_text): what dem runs
  std::filesystem::path dir;
  std::filesystem::path scenario_path() const { return dir / "scenario.toml"; }
  std::filesystem::path run_path() const { return dir / "run.h5"; }
  std::filesystem::path log_path() const { return dir / "dem.log"; }
  bool done() const;  // run.h5 exists
};

class CaseCache {
 public:
  // cache_dir: where the cases live; dem: the dem executable (a path, or a name in PATH);
  // base_scenario: the TOML every case starts from (empty: dem's embedded default).
  CaseCache(std::filesystem::path cache_dir, std::string dem, std::filesystem::path base_scenario);

  const std::filesystem::path& cache_dir() const { return cache_dir_; }
  const std::string& dem() const { return dem_; }

  // The base scenario with the overrides, resolved and validated by dem's scenario library;
  // throws dem::ScenarioError naming the key.
  dem::Scenario scenario(const std::vector<std::string>& sets) const;
  // Resolves the spec and records CACHE/<key>/scenario.toml. The key hashes the resolved text
  // without its `threads` line (a run's thread count does not change what it computes) and with
  // the cache directory's absolute path replaced by "$CACHE" (a case started from a cached
  // packing names its run file; the key survives moving the cache as long as the cases are
  // re-resolved). The text's header names the results revision of the linked dem library.
  Case resolve(const CaseSpec& spec) const;
  // Throws std::runtime_error unless `DEM --version` reports the engine this compare resolves
  // scenarios with (dem::version_line()): a stale dem binary would run the cases under another
  // results revision than their keys name.
  void check_dem() const;

  // Throws std::runtime_error naming the file, the case and the first differing key unless the
  // case's run.h5 records the case's resolved scenario (apart from `threads` and where the cache
  // lies) and the linked dem library's results revision.
  void check_run(const Case& c) const;

  // Checks every existing run.h5 (check_run) before it starts any run, then runs (`dem run
  // scenario.toml --out run.h5 --threads 1`, or `dem resume` where a checkpoint is left) every
  // case whose run.h5 is missing, each case once even if listed twice, options.parallel at a
  // time; the sidecars (run.xdmf, run.dump) of a missing run file are removed first. Returns how
  // many DEM runs it started. Throws std::runtime_error naming every failed case and its log.
  std::size_t ensure(const std::vector<Case>& cases, const RunnerOptions& options) const;
  // The same through an executor (e.g. a Slurm job array); a case the executor left pending
  // (queued or running) is neither done nor failed. Returns how many cases it handed over.
  std::size_t ensure(const std::vector<Case>& cases, Executor& executor,
                     const RunnerOptions& options) const;

 private:
  std::filesystem::path cache_dir_;
  std::string dem_;
  std::filesystem::path base_scenario_;
};

}  // namespace siloscope::compare

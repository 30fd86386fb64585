// DEM cases as local processes through the job runner (see executor.hpp).
#include <stdexcept>

#include "siloscope/compare/executor.hpp"

namespace siloscope::compare {
namespace fs = std::filesystem;

std::vector<std::string> dem_argv(const std::string& dem, const fs::path& dir, int threads) {
  const fs::path run = dir / "run.h5";
  const std::string team = std::to_string(threads);
  // A case whose run was interrupted (a sweep stopped with Ctrl-C, a batch task stopped before
  // its time limit) has dem's checkpoint beside its run file: it is continued, not started again
  // (dem refuses to start afresh over a run that can still be resumed).
  if (fs::exists(run.string() + ".checkpoint"))
    return {dem, "resume", run.string(), "--threads", team};
  return {dem, "run", (dir / "scenario.toml").string(), "--out", run.string(), "--threads", team};
}

LocalExecutor::LocalExecutor(int threads) : threads_(threads) {
  if (threads < 1) throw std::invalid_argument("--threads must be at least 1");
}

std::vector<TaskOutcome> LocalExecutor::run(const std::vector<CaseTask>& tasks,
                                            const std::string& dem, const RunnerOptions& options) {
  std::vector<Job> jobs;
  for (const CaseTask& t : tasks)
    jobs.push_back(
        {t.label, dem_argv(dem, t.dir, threads_), (t.dir / "dem.log").string(), t.dir.string()});
  const std::vector<JobResult> results = run_jobs(jobs, options);
  std::vector<TaskOutcome> outcomes(tasks.size());
  for (std::size_t i = 0; i < results.size(); ++i) outcomes[i].exit_code = results[i].exit_code;
  return outcomes;
}

}  // namespace siloscope::compare

// Where a sweep's DEM cases run: an Executor takes case folders and gets their run files made,
// on this machine (LocalExecutor, the job runner) or through a batch queue (SlurmExecutor).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "siloscope/compare/job_runner.hpp"

namespace siloscope::compare {

// One DEM case: its folder holds scenario.toml; a run writes run.h5 and dem.log there, or
// continues with `dem resume` when an interrupted run left run.h5.checkpoint.
struct CaseTask {
  std::string label;  // for progress and errors, e.g. "mu_w=0.4 d=1 seed=2"
  std::filesystem::path dir;
};

struct TaskOutcome {
  bool pending = false;  // queued or running when the executor returned (Slurm --submit-only)
  int exit_code = -1;    // dem's exit status when known
  std::string detail;    // why there is no run file, when the executor knows more than the code
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Gets a run file made for every task, waiting for them unless the executor returns early
  // (then the outcome says pending). One outcome per task, in order; a task whose run.h5 is
  // missing and not pending has failed. Throws std::runtime_error when the tasks cannot be
  // started at all.
  virtual std::vector<TaskOutcome> run(const std::vector<CaseTask>& tasks, const std::string& dem,
                                       const RunnerOptions& options) = 0;
};

// The argv that runs a case folder's DEM case on this machine: `dem resume run.h5` when a
// checkpoint is there, else `dem run scenario.toml --out run.h5`, with --threads.
std::vector<std::string> dem_argv(const std::string& dem, const std::filesystem::path& dir,
                                  int threads);

// dem processes on this machine, options.parallel at a time (run_jobs), each with `threads`
// OpenMP threads.
class LocalExecutor : public Executor {
 public:
  explicit LocalExecutor(int threads = 1);
  std::vector<TaskOutcome> run(const std::vector<CaseTask>& tasks, const std::string& dem,
                               const RunnerOptions& options) override;

 private:
  int threads_;
};

}  // namespace siloscope::compare

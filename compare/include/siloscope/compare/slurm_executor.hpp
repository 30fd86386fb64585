// DEM cases as the tasks of a Slurm job array (sbatch, squeue, sacct, scontrol, run by argv,
// never through a shell). One task per case runs `dem run` (or `dem resume`) in the case folder
// with --cpus-per-task threads; the task's job id is recorded in the folder (slurm.job), so a
// later compare adopts tasks that are queued, running or finished instead of submitting again.
// A task stopped by SIGTERM before its time limit leaves dem's checkpoint and requeues itself;
// it then continues with `dem resume` (bit-identical to an uninterrupted run).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "siloscope/compare/executor.hpp"

namespace siloscope::compare {

struct SlurmOptions {
  int threads = 1;                  // --cpus-per-task and OMP_NUM_THREADS of every task
  std::vector<std::string> sbatch;  // options passed to sbatch as they are (--slurm-opt)
  int retries = 1;                  // resubmissions of a failed task
  bool submit_only = false;         // submit (or adopt) and return without waiting
  double poll_seconds = 10.0;       // between two squeue calls while waiting
  int signal_seconds = 120;         // SIGTERM this long before a task's time limit
  std::string job_name = "siloscope";
};

// Counts of one wait, for the status line and the tests.
struct SlurmTally {
  std::size_t submitted = 0, adopted = 0, resubmitted = 0;
  std::vector<std::string> arrays;  // job ids of the arrays this executor submitted
};

class SlurmExecutor : public Executor {
 public:
  // Checks at once that sbatch, squeue and scontrol are in PATH and that the controller
  // answers, and that cache_dir is a folder this user can write and no one else can (the tasks
  // run what its case folders say); throws std::runtime_error naming what is missing.
  SlurmExecutor(std::filesystem::path cache_dir, SlurmOptions options);

  std::vector<TaskOutcome> run(const std::vector<CaseTask>& tasks, const std::string& dem,
                               const RunnerOptions& options) override;

  const SlurmTally& tally() const { return tally_; }

 private:
  std::filesystem::path cache_dir_, work_dir_;  // work_dir_: CACHE/slurm (script, task logs)
  SlurmOptions options_;
  SlurmTally tally_;
};

// The job script every array task runs. Constant text: the dem path, the thread count and the
// case folders arrive as its arguments (DEM THREADS DIR...), never as shell text.
const char* slurm_task_script();

// Throws unless path is a folder (not a symlink) owned by this user and not writable by group or
// others; what names it in the message (e.g. "case folder").
void check_private_folder(const std::filesystem::path& path, const std::string& what);

}  // namespace siloscope::compare

// Runs a list of independent external jobs (e.g. dem runs), N at a time, with a progress line.
// Nothing here knows about DEM: a job is an argv, a log file and a working directory, so the
// same list can later be handed to another executor (a batch queue, other machines).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace siloscope::compare {

struct Job {
  std::string label;              // shown in progress and error messages
  std::vector<std::string> argv;  // argv[0]: the executable (a path, or a name looked up in PATH)
  std::string log_path;           // stdout and stderr of the job (truncated); empty: /dev/null
  std::string working_directory;  // empty: inherit
};

struct JobResult {
  int exit_code = -1;  // the job's exit status, or 128 + signal number when killed by a signal
  double seconds = 0.0;
};

struct RunnerOptions {
  std::size_t parallel = 1;  // jobs running at once (>= 1)
  bool progress = false;     // a "\r"-updated line on stderr: done / total, running, ETA
  std::string noun = "runs";
};

// run_jobs was stopped by SIGINT or SIGTERM; its message says how far it got. A CLI exits with
// 128 + signal.
struct Interrupted : std::runtime_error {
  Interrupted(int signal, std::size_t done, std::size_t total);
  int signal;
};

// Starts every job, never more than options.parallel at once, and waits for all of them; a
// failing job does not stop the others. Throws std::runtime_error if a job cannot be started at
// all (missing executable, unwritable log).
// The jobs end with the runner: SIGINT or SIGTERM to the process while run_jobs runs is
// forwarded to every running job, run_jobs waits for them (dem writes its checkpoint) and throws
// Interrupted; a runner killed outright (SIGKILL) takes them along, each getting SIGTERM
// (PR_SET_PDEATHSIG of the calling thread). Jobs share the caller's process group, so Ctrl-C in
// a terminal reaches them directly too.
std::vector<JobResult> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& options);

// True when a progress line is wanted: stderr is a terminal and the CI environment variable is
// unset.
bool progress_wanted();

// Output of one short command (e.g. `dem show`), run to completion.
struct CommandOutput {
  int exit_code = -1;
  std::string out, err;
};
CommandOutput capture(const std::vector<std::string>& argv);

// The last non-empty line of a text file (for "see the log" messages); empty if unreadable.
std::string last_line_of(const std::string& path);

}  // namespace siloscope::compare

// Slurm job arrays for a sweep's DEM cases (see slurm_executor.hpp).
#include "siloscope/compare/slurm_executor.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace siloscope::compare {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// Slurm's MaxArraySize defaults to 1001: larger sweeps go out as several arrays.
constexpr std::size_t max_array = 1000;
constexpr int log_tail_lines = 5;

// The job id a case folder records for its task ("ARRAY_INDEX").
fs::path job_file(const fs::path& dir) { return dir / "slurm.job"; }

std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream in(path ? path : "");
  std::string entry;
  while (std::getline(in, entry, ':')) {
    const fs::path candidate = fs::path(entry.empty() ? "." : entry) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return {};
}

std::string first_line(std::string text) {
  const auto end = text.find('\n');
  if (end != std::string::npos) text.erase(end);
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.pop_back();
  return text;
}

// Runs a Slurm command; throws with its first line of output when it fails.
std::string slurm(const std::vector<std::string>& argv) {
  const CommandOutput out = capture(argv);
  if (out.exit_code != 0)
    throw std::runtime_error("'" + argv[0] + " " + argv[1] + "' failed (exit " +
                             std::to_string(out.exit_code) +
                             "): " + first_line(out.err.empty() ? out.out : out.err));
  return out.out;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Written to a temporary name and renamed, so a reader sees the old record or the new one.
void write_atomically(const fs::path& path, const std::string& text, fs::perms perms) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + temporary.string());
  }
  fs::permissions(temporary, perms);
  fs::rename(temporary, path);
}

// The last non-empty lines of a log, progress redraws ('\r') reduced to their final state.
std::vector<std::string> last_lines(const fs::path& path, int count) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    const auto cr = line.find_last_of('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    lines.push_back(line);
    if (lines.size() > static_cast<std::size_t>(count)) lines.erase(lines.begin());
  }
  return lines;
}

// Exclusive flock on a file for the lifetime of the object: one compare at a time decides which
// tasks to adopt and which to submit.
class FileLock {
 public:
  explicit FileLock(const fs::path& path) {
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (fd_ < 0)
      throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
    while (flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) {
        close(fd_);
        throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(errno));
      }
  }
  ~FileLock() { close(fd_); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

// States after which a task runs no more (squeue's %T, sacct's State); anything else is still
// queued or running, including REQUEUED after a task put itself back before its time limit.
bool terminal(const std::string& state) {
  static const std::set<std::string> ended{"COMPLETED",     "CANCELLED", "FAILED",    "TIMEOUT",
                                           "NODE_FAIL",     "PREEMPTED", "BOOT_FAIL", "DEADLINE",
                                           "OUT_OF_MEMORY", "REVOKED"};
  return state.empty() || ended.count(state) > 0;
}

bool running(const std::string& state) {
  return state == "RUNNING" || state == "COMPLETING" || state == "CONFIGURING" ||
         state == "SIGNALING" || state == "STAGE_OUT";
}

// State of every given task: squeue knows the queued, running and recently ended ones; for the
// rest sacct is asked when the cluster keeps accounting. A task neither knows maps to "".
std::map<std::string, std::string> task_states(const std::set<std::string>& ids) {
  std::map<std::string, std::string> states;
  if (ids.empty()) return states;
  std::istringstream in(
      slurm({"squeue", "--me", "--noheader", "--array", "--states=all", "--format=%i|%T"}));
  std::string line;
  while (std::getline(in, line)) {
    const auto bar = line.find('|');
    if (bar == std::string::npos) continue;
    const std::string id = line.substr(0, bar);
    if (ids.count(id)) states[id] = first_line(line.substr(bar + 1));
  }
  std::string unknown;
  for (const std::string& id : ids)
    if (!states.count(id)) unknown += (unknown.empty() ? "" : ",") + id;
  if (!unknown.empty()) {
    const CommandOutput acct = capture({"sacct", "--noheader", "--allocations", "--parsable2",
                                        "--format=JobID,State", "--jobs=" + unknown});
    std::istringstream rows(acct.exit_code == 0 ? acct.out : "");
    while (std::getline(rows, line)) {
      const auto bar = line.find('|');
      if (bar == std::string::npos) continue;
      const std::string id = line.substr(0, bar);
      std::string state = line.substr(bar + 1);
      state = state.substr(0, state.find(' '));  // "CANCELLED by 0"
      if (ids.count(id)) states[id] = state;
    }
  }
  return states;
}

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  return buffer;
}

void say(const std::string& line) { std::fprintf(stderr, "compare: slurm: %s\n", line.c_str()); }

}  // namespace

const char* slurm_task_script() {
  return R"SCRIPT(#!/bin/bash
# Siloscope compare: one task of a job array runs one DEM case in its case folder. No path or
# value is part of this text: they arrive as arguments, DEM THREADS CASE_DIR..., one case folder
# per array index.
set -u
dem=$1
threads=$2
shift 2
cases=("$@")
dir=${cases[$SLURM_ARRAY_TASK_ID]}
# The case's scenario decides what runs: refuse a folder another user could have changed.
if [ ! -d "$dir" ] || [ -L "$dir" ] || [ ! -O "$dir" ] || [ ! -O "$dir/scenario.toml" ] ||
   [ -n "$(find "$dir" "$dir/scenario.toml" -maxdepth 0 -perm /022)" ]; then
  echo "siloscope task: $dir is not a folder of this user's that only they can write" >&2
  exit 2
fi
cd "$dir" || exit 2
export OMP_NUM_THREADS=$threads
[ -e run.h5 ] && exit 0
# Slurm's warning before the time limit (sbatch --signal=B:TERM@...) reaches this shell only:
# it is passed on to dem, which writes its checkpoint and stops (exit 3).
stop=0
pid=
trap 'stop=1; [ -n "$pid" ] && kill -TERM "$pid" 2>/dev/null' TERM
if [ -e run.h5.checkpoint ]; then
  echo "siloscope task: job $SLURM_JOB_ID on $(hostname), restart ${SLURM_RESTART_COUNT:-0}: resuming" >>dem.log
  "$dem" resume run.h5 --threads "$threads" >>dem.log 2>&1 &
else
  "$dem" run scenario.toml --out run.h5 --threads "$threads" >dem.log 2>&1 &
fi
pid=$!
[ "$stop" = 1 ] && kill -TERM "$pid" 2>/dev/null
# A trapped signal ends `wait` early; wait again until dem itself has ended.
while kill -0 "$pid" 2>/dev/null; do wait "$pid"; done
wait "$pid"
rc=$?
if [ ! -e run.h5 ] && [ -e run.h5.checkpoint ] && { [ "$rc" -eq 3 ] || [ "$stop" = 1 ]; }; then
  # Stopped with a checkpoint while the task still runs (the warning before its time limit):
  # back into the queue, to continue with `dem resume`. A cancelled task (scancel also sends
  # SIGTERM) or one past its limit is not RUNNING any more and stays ended.
  state=$(squeue --noheader --jobs="$SLURM_JOB_ID" --format=%T 2>/dev/null)
  if [ "$state" = RUNNING ]; then
    echo "siloscope task: job $SLURM_JOB_ID stopped by a signal with a checkpoint; requeueing" >>dem.log
    scontrol requeue "$SLURM_JOB_ID" >>dem.log 2>&1 && exit 0
  fi
  echo "siloscope task: job $SLURM_JOB_ID stopped ($state) with a checkpoint" >>dem.log
fi
exit "$rc"
)SCRIPT";
}

void check_private_folder(const fs::path& path, const std::string& what) {
  struct stat st {};
  if (lstat(path.c_str(), &st) != 0)
    throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(errno));
  if (!S_ISDIR(st.st_mode))
    throw std::runtime_error(what + " " + path.string() +
                             " is not a folder (a symlink?): Slurm tasks run only from a real "
                             "folder of yours");
  if (st.st_uid != geteuid())
    throw std::runtime_error(what + " " + path.string() + " belongs to uid " +
                             std::to_string(st.st_uid) +
                             ", not to you: its tasks would run what another user wrote; use a "
                             "--cache of your own");
  if (st.st_mode & (S_IWGRP | S_IWOTH))
    throw std::runtime_error(what + " " + path.string() +
                             " is writable by group or others, who could change what its tasks "
                             "run: chmod go-w it (and check its contents)");
}

SlurmExecutor::SlurmExecutor(fs::path cache_dir, SlurmOptions options)
    : cache_dir_(fs::absolute(cache_dir).lexically_normal()),
      work_dir_(cache_dir_ / "slurm"),
      options_(std::move(options)) {
  if (options_.threads < 1) throw std::invalid_argument("--threads must be at least 1");
  if (options_.retries < 0) throw std::invalid_argument("--retries must be >= 0");
  if (!(options_.poll_seconds > 0.0)) throw std::invalid_argument("--slurm-poll must be > 0");
  for (const char* tool : {"sbatch", "squeue", "scontrol"})
    if (find_in_path(tool).empty())
      throw std::runtime_error(std::string("--executor slurm: ") + tool +
                               " not found in PATH (install Slurm's client commands, Debian "
                               "package slurm-client, or use --executor local)");
  const CommandOutput probe = capture({"squeue", "--me", "--noheader", "--format=%i"});
  if (probe.exit_code != 0)
    throw std::runtime_error("--executor slurm: squeue cannot reach a Slurm controller: " +
                             first_line(probe.err.empty() ? probe.out : probe.err));
  std::error_code ec;
  fs::create_directories(work_dir_, ec);
  bool writable = !ec && access(work_dir_.c_str(), W_OK) == 0;
  if (writable) {
    const fs::path probe_file = work_dir_ / ".write-test";
    writable = static_cast<bool>(std::ofstream(probe_file) << "");
    fs::remove(probe_file, ec);
  }
  if (!writable)
    throw std::runtime_error("--cache " + cache_dir_.string() +
                             " is not writable: Slurm tasks write their run files into it; give "
                             "--cache a folder of yours on a filesystem the compute nodes share");
  fs::permissions(work_dir_, fs::perms::owner_all, ec);
  check_private_folder(work_dir_, "Slurm work folder");
}

std::vector<TaskOutcome> SlurmExecutor::run(const std::vector<CaseTask>& tasks,
                                            const std::string& dem, const RunnerOptions& options) {
  std::vector<TaskOutcome> outcomes(tasks.size());
  if (tasks.empty()) return outcomes;
  // The tasks start in another folder, maybe on another machine: a dem given by a relative path
  // is made absolute, one looked up in PATH stays a name.
  const std::string dem_path =
      dem.find('/') == std::string::npos ? dem : fs::absolute(dem).lexically_normal().string();
  const fs::path script = work_dir_ / "task.sh";
  const fs::path logs = work_dir_ / "logs";
  fs::create_directories(logs);
  // sbatch expands %A and %a in --output, %% is a plain '%', and a backslash turns every
  // expansion off: such a cache gets no task logs (dem.log is in the case folder either way).
  std::string output;
  if (work_dir_.string().find('\\') != std::string::npos) {
    output = "/dev/null";
  } else {
    std::string escaped;
    const std::string dir = logs.string();
    for (char c : dir) escaped += c == '%' ? std::string("%%") : std::string(1, c);
    output = escaped + "/%A_%a.out";
  }

  std::vector<std::string> job(tasks.size());
  std::vector<int> failures(tasks.size(), 0);
  std::vector<bool> settled(tasks.size(), false);

  // Submits the listed tasks as job arrays and records each task's id in its case folder.
  auto submit = [&](const std::vector<std::size_t>& which) {
    for (std::size_t i : which) {
      check_private_folder(tasks[i].dir, "case folder");
      const fs::path scenario = tasks[i].dir / "scenario.toml";
      struct stat st {};
      if (lstat(scenario.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
        throw std::runtime_error("case folder " + tasks[i].dir.string() + " has no scenario.toml");
      if (st.st_uid != geteuid() || (st.st_mode & (S_IWGRP | S_IWOTH)))
        throw std::runtime_error(scenario.string() +
                                 " is not yours or is writable by group or others, who could "
                                 "change what its task runs: chmod go-w it (and check it)");
    }
    write_atomically(script, slurm_task_script(), fs::perms::owner_all);
    for (std::size_t first = 0; first < which.size(); first += max_array) {
      const std::size_t count = std::min(max_array, which.size() - first);
      std::vector<std::string> argv{"sbatch",
                                    "--parsable",
                                    "--array=0-" + std::to_string(count - 1),
                                    "--job-name=" + options_.job_name,
                                    "--nodes=1",
                                    "--ntasks=1",
                                    "--cpus-per-task=" + std::to_string(options_.threads),
                                    "--requeue",
                                    "--signal=B:TERM@" + std::to_string(options_.signal_seconds),
                                    "--chdir=" + work_dir_.string(),
                                    "--output=" + output};
      argv.insert(argv.end(), options_.sbatch.begin(), options_.sbatch.end());
      argv.push_back(script.string());
      argv.push_back(dem_path);
      argv.push_back(std::to_string(options_.threads));
      for (std::size_t k = 0; k < count; ++k) argv.push_back(tasks[which[first + k]].dir.string());
      std::string id = first_line(slurm(argv));
      id = id.substr(0, id.find(';'));  // "ID;CLUSTER" on a federation
      if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
        throw std::runtime_error("sbatch printed no job id: '" + id + "'");
      tally_.arrays.push_back(id);
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t i = which[first + k];
        job[i] = id + "_" + std::to_string(k);
        write_atomically(job_file(tasks[i].dir), job[i] + "\n",
                         fs::perms::owner_read | fs::perms::owner_write);
      }
    }
  };

  {
    FileLock lock(work_dir_ / "submit.lock");
    std::set<std::string> recorded;
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      std::string id = first_line(read_text(job_file(tasks[i].dir)));
      if (!id.empty()) recorded.insert(job[i] = id);
    }
    const std::map<std::string, std::string> states = task_states(recorded);
    std::vector<std::size_t> fresh;
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const auto s = states.find(job[i]);
      const bool alive = !job[i].empty() && s != states.end() && !terminal(s->second);
      // A recorded task that ended and left its run file is adopted too; one that ended without
      // it is submitted again (resuming its checkpoint if it left one).
      if (alive || (!job[i].empty() && fs::exists(tasks[i].dir / "run.h5"))) {
        ++tally_.adopted;
      } else {
        fresh.push_back(i);
      }
    }
    if (!fresh.empty()) submit(fresh);
    tally_.submitted += fresh.size();
  }
  std::string arrays;
  for (const std::string& a : tally_.arrays) arrays += (arrays.empty() ? "" : ", ") + a;
  say(std::to_string(tally_.submitted) + " " + options.noun + " submitted" +
      (arrays.empty() ? "" : " (job array " + arrays + ")") + ", " +
      std::to_string(tally_.adopted) + " already queued, running or finished; " +
      std::to_string(options_.threads) + " CPU(s) each");

  if (options_.submit_only) {
    for (std::size_t i = 0; i < tasks.size(); ++i)
      outcomes[i].pending = !fs::exists(tasks[i].dir / "run.h5");
    return outcomes;
  }

  const auto start = Clock::now();
  std::size_t unsettled = tasks.size();
  while (true) {
    std::set<std::string> ids;
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (!settled[i]) ids.insert(job[i]);
    std::map<std::string, std::string> states;
    // A controller that does not answer once (restart, overload) is asked again before giving up.
    for (int attempt = 0;; ++attempt) {
      try {
        states = task_states(ids);
        break;
      } catch (const std::runtime_error&) {
        if (attempt >= 5) throw;
        std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_seconds));
      }
    }
    std::size_t pending = 0, active = 0, done = 0, failed = 0;
    std::vector<std::size_t> again;
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      if (settled[i]) {
        (fs::exists(tasks[i].dir / "run.h5") ? done : failed) += 1;
        continue;
      }
      const std::string state = states.count(job[i]) ? states.at(job[i]) : "";
      if (fs::exists(tasks[i].dir / "run.h5")) {
        settled[i] = true;
        --unsettled;
        ++done;
      } else if (!terminal(state)) {
        (running(state) ? active : pending) += 1;
      } else {
        const std::string ended =
            "Slurm task " + job[i] +
            (state.empty() ? " is no longer known to Slurm" : " ended " + state);
        if (options.progress) std::fputs("\r\033[K", stderr);
        say(tasks[i].label + ": " + ended + " without its run file; " +
            (tasks[i].dir / "dem.log").string() + " ends:");
        std::vector<std::string> tail = last_lines(tasks[i].dir / "dem.log", log_tail_lines);
        if (tail.empty()) {
          tail = last_lines(logs / (job[i] + ".out"), log_tail_lines);
        }
        if (tail.empty()) tail.push_back("(nothing)");
        for (const std::string& l : tail) std::fprintf(stderr, "    %s\n", l.c_str());
        if (failures[i] < options_.retries) {
          ++failures[i];
          say("resubmitting " + tasks[i].label + " (retry " + std::to_string(failures[i]) + " of " +
              std::to_string(options_.retries) + ")");
          again.push_back(i);
          ++pending;
        } else {
          settled[i] = true;
          --unsettled;
          ++failed;
          outcomes[i].detail =
              ended + (options_.retries > 0 ? " after " + std::to_string(options_.retries) +
                                                  " retr" + (options_.retries == 1 ? "y" : "ies")
                                            : "");
        }
      }
    }
    if (!again.empty()) {
      FileLock lock(work_dir_ / "submit.lock");
      submit(again);
      tally_.resubmitted += again.size();
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const std::string status = std::to_string(pending) + " pending, " + std::to_string(active) +
                               " running, " + std::to_string(done) + " done, " +
                               std::to_string(failed) + " failed";
    if (options.progress) {
      std::fprintf(stderr, "\r\033[Kcompare: slurm: %s %s, %s elapsed", options.noun.c_str(),
                   status.c_str(), clock_text(elapsed).c_str());
      if (unsettled == 0) std::fputc('\n', stderr);
      std::fflush(stderr);
    }
    if (unsettled == 0) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_seconds));
  }
  return outcomes;
}

}  // namespace siloscope::compare

// Job pool (fork/exec, children ended with the runner) and command capture (see job_runner.hpp).
#include "siloscope/compare/job_runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace siloscope::compare {
namespace {

using Clock = std::chrono::steady_clock;

// posix_spawn_file_actions_t with RAII.
class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&actions_); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const std::string& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

pid_t spawn(const std::vector<std::string>& argv, FileActions& actions, const std::string& label) {
  if (argv.empty()) throw std::runtime_error(label + ": empty command");
  std::vector<char*> args = c_argv(argv);
  pid_t pid = -1;
  // posix_spawnp: argv[0] without a slash is looked up in PATH.
  const int rc = posix_spawnp(&pid, args[0], actions.get(), nullptr, args.data(), environ);
  if (rc != 0)
    throw std::runtime_error(label + ": cannot start '" + argv[0] + "': " + std::strerror(rc) +
                             " (give the path of the executable, e.g. --dem build/bin/dem)");
  return pid;
}

// The signal that asked the runner to stop (SIGINT or SIGTERM), 0 while none has.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void note_stop(int signal) { stop_signal = signal; }

// SIGINT and SIGTERM noted instead of ending the process while jobs run; the previous handlers
// come back when the pool is done.
class StopSignals {
 public:
  StopSignals() {
    stop_signal = 0;
    struct sigaction action = {};
    action.sa_handler = note_stop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ = {}, old_term_ = {};
};

// Starts one job: stdout and stderr to its log, stdin from /dev/null, in its working directory.
// The child gets SIGTERM when the runner dies (PR_SET_PDEATHSIG: a SIGKILLed compare leaves no
// dem running; dem answers SIGTERM with a checkpoint). fork/exec rather than posix_spawn, which
// cannot set that; a pipe closed on exec brings back why the child could not start.
pid_t start_job(const Job& job) {
  if (job.argv.empty()) throw std::runtime_error(job.label + ": empty command");
  std::vector<char*> args = c_argv(job.argv);
  const std::string log = job.log_path.empty() ? "/dev/null" : job.log_path;
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const int e = errno;
    close(report[0]);
    close(report[1]);
    throw std::runtime_error(job.label + ": fork: " + std::strerror(e));
  }
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec. stage 0: the log, 1: the rest.
    int failure[2] = {0, 0};
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the runner died before the line above
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (out < 0 || in < 0) {
      failure[1] = errno;
    } else if (dup2(out, STDOUT_FILENO) < 0 || dup2(out, STDERR_FILENO) < 0 ||
               dup2(in, STDIN_FILENO) < 0 ||
               (!job.working_directory.empty() && chdir(job.working_directory.c_str()) != 0)) {
      failure[0] = 1;
      failure[1] = errno;
    } else {
      execvp(args[0], args.data());
      failure[0] = 2;
      failure[1] = errno;
    }
    [[maybe_unused]] const ssize_t n = write(report[1], failure, sizeof failure);
    _exit(127);
  }
  close(report[1]);
  int failure[2] = {0, 0};
  ssize_t n;
  while ((n = read(report[0], failure, sizeof failure)) < 0 && errno == EINTR) {
  }
  close(report[0]);
  if (n <= 0) return pid;  // exec succeeded: the pipe closed with nothing written
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (failure[0] == 2)
    throw std::runtime_error(job.label + ": cannot start '" + job.argv[0] +
                             "': " + std::strerror(failure[1]) +
                             " (give the path of the executable, e.g. --dem build/bin/dem)");
  throw std::runtime_error(
      job.label + ": cannot " +
      (failure[0] == 0 ? "write its log " + log : "set up its output and directory") + ": " +
      std::strerror(failure[1]));
}

int decode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600)
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  return buffer;
}

}  // namespace

bool progress_wanted() { return std::getenv("CI") == nullptr && isatty(STDERR_FILENO) == 1; }

std::vector<JobResult> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& options) {
  const std::size_t parallel = options.parallel == 0 ? 1 : options.parallel;
  std::vector<JobResult> results(jobs.size());
  struct Running {
    pid_t pid;
    std::size_t index;
    Clock::time_point start;
  };
  std::vector<Running> running;
  std::size_t next = 0, done = 0;
  const auto start = Clock::now();
  auto last_draw = start - std::chrono::seconds(1);

  auto draw = [&](bool final) {
    if (!options.progress) return;
    const auto now = Clock::now();
    if (!final && now - last_draw < std::chrono::milliseconds(500)) return;
    last_draw = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    std::string eta = "ETA --";
    if (done > 0 && done < jobs.size()) {
      // Completed jobs per wall second so far, which already includes the parallelism.
      eta = "ETA " + clock_text(elapsed / static_cast<double>(done) *
                                static_cast<double>(jobs.size() - done));
    } else if (done == jobs.size()) {
      eta = "done";
    }
    std::fprintf(stderr, "\r\033[Kcompare: %zu/%zu %s done, %zu running, %s elapsed, %s", done,
                 jobs.size(), options.noun.c_str(), running.size(), clock_text(elapsed).c_str(),
                 eta.c_str());
    if (final) std::fputc('\n', stderr);
    std::fflush(stderr);
  };

  const StopSignals signals;
  // Forwards a stop signal to every running job, waits for all of them (dem writes its
  // checkpoint and exits) and throws Interrupted; jobs not started yet are not started.
  auto stop = [&]() {
    int forwarded = 0;
    while (!running.empty()) {
      if (stop_signal != forwarded) {
        forwarded = stop_signal;
        for (const Running& r : running) kill(r.pid, forwarded);
      }
      int status = 0;
      if (waitpid(running.back().pid, &status, 0) == running.back().pid || errno != EINTR)
        running.pop_back();
    }
    if (options.progress) std::fputc('\n', stderr);
    throw Interrupted(forwarded, done, jobs.size());
  };
  while (done < jobs.size()) {
    if (stop_signal != 0) stop();
    while (running.size() < parallel && next < jobs.size()) {
      pid_t pid = -1;
      try {
        pid = start_job(jobs[next]);
      } catch (...) {
        // Leave no child behind: wait for the ones already running, then report.
        for (const Running& r : running) {
          int status = 0;
          while (waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
          }
        }
        if (options.progress) std::fputc('\n', stderr);
        throw;
      }
      running.push_back({pid, next, Clock::now()});
      ++next;
    }
    if (stop_signal != 0) stop();
    draw(false);
    bool reaped = false;
    for (std::size_t i = 0; i < running.size();) {
      int status = 0;
      const pid_t r = waitpid(running[i].pid, &status, WNOHANG);
      if (r == running[i].pid || (r < 0 && errno != EINTR)) {
        JobResult& result = results[running[i].index];
        result.exit_code = r < 0 ? -1 : decode(status);
        result.seconds = std::chrono::duration<double>(Clock::now() - running[i].start).count();
        running.erase(running.begin() + static_cast<long>(i));
        ++done;
        reaped = true;
      } else {
        ++i;
      }
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  draw(true);
  return results;
}

std::string signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "signal " + std::to_string(signal);
  }
}

Interrupted::Interrupted(int signal, std::size_t done, std::size_t total)
    : std::runtime_error("stopped by " + signal_name(signal) + " with " + std::to_string(done) +
                         " of " + std::to_string(total) +
                         " runs done; the running ones were stopped and wrote their checkpoints, "
                         "the same command continues them"),
      signal(signal) {}

CommandOutput capture(const std::vector<std::string>& argv) {
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0)
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  FileActions actions;
  posix_spawn_file_actions_adddup2(actions.get(), out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(actions.get(), err_pipe[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(actions.get(), out_pipe[0]);
  posix_spawn_file_actions_addclose(actions.get(), err_pipe[0]);
  posix_spawn_file_actions_addopen(actions.get(), STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  try {
    pid = spawn(argv, actions, argv.empty() ? "command" : argv[0]);
  } catch (...) {
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) close(fd);
    throw;
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  CommandOutput output;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&output.out, &output.err};
  int open = 2;
  char buffer[4096];
  while (open > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[k]->append(buffer, static_cast<std::size_t>(n));
      } else {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  output.exit_code = decode(status);
  return output;
}

std::string last_line_of(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    // A progress line redraws with '\r': keep what follows the last one.
    const auto cr = line.find_last_of('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") != std::string::npos) last = line;
  }
  return last;
}

}  // namespace siloscope::compare

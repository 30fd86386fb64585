// compare's dem processes end with it: SIGTERM or SIGINT to compare alone is forwarded to every
// running dem, compare waits for them and exits with 128 + signal; a SIGKILLed compare takes
// them along (each gets SIGTERM). The dem is a fake whose `run` records its pid, waits, and on
// SIGTERM/SIGINT records that it stopped (as dem writes its checkpoint) and exits 3.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"

extern char** environ;

namespace sc = siloscope::compare;
namespace fs = std::filesystem;

namespace {

using namespace std::chrono_literals;

std::vector<pid_t> pids_in(const fs::path& file) {
  std::vector<pid_t> pids;
  std::ifstream in(file);
  for (pid_t p; in >> p;) pids.push_back(p);
  return pids;
}

// Alive and not a zombie (an orphan's zombie may wait for a reaper that never comes in a
// container without an init).
bool alive(pid_t pid) {
  if (kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const auto close = line.rfind(')');
  return close == std::string::npos || line.size() < close + 3 || line[close + 2] != 'Z';
}

class CompareSignals : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sc::testing::scratch_dir("signals");
    started_ = dir_ / "started";
    stopped_ = dir_ / "stopped";
    dem_ = dir_ / "waiting-dem";
    std::ofstream out(dem_);
    out << "#!/bin/sh\n"
        << "if [ \"$1\" != run ]; then exec '" << sc::testing::real_dem() << "' \"$@\"; fi\n"
        << "trap 'echo $$ >> \"" << stopped_.string() << "\"; exit 3' TERM INT\n"
        << "echo $$ >> '" << started_.string() << "'\n"
        << "while :; do sleep 0.1; done\n";
    out.close();
    fs::permissions(dem_, fs::perms::owner_all);
  }
  void TearDown() override {
    for (pid_t p : seen_)
      if (alive(p)) kill(p, SIGKILL);  // only on failure: what a compare left running
    fs::remove_all(dir_);
  }

  // compare with two cases at once, stdout and stderr to files in the scratch directory.
  pid_t start_compare() {
    const std::vector<std::string> args{sc::testing::compare_executable(),
                                        "--dem",
                                        dem_.string(),
                                        "--results",
                                        (dir_ / "results").string(),
                                        "--mu",
                                        "0.2,0.4",
                                        "--seeds",
                                        "1",
                                        "--packing",
                                        "own",
                                        "--jobs",
                                        "2",
                                        "--no-plots"};
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, (dir_ / "out").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, (dir_ / "err").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    EXPECT_EQ(rc, 0);
    return pid;
  }
  // Waits until both fake dems have started.
  std::vector<pid_t> wait_for_dems() {
    for (auto until = std::chrono::steady_clock::now() + 60s;
         std::chrono::steady_clock::now() < until; std::this_thread::sleep_for(20ms))
      if (pids_in(started_).size() == 2) break;
    const std::vector<pid_t> pids = pids_in(started_);
    if (pids.size() != 2) ADD_FAILURE() << "the dems did not start";
    seen_.insert(seen_.end(), pids.begin(), pids.end());
    return pids;
  }
  std::string err() const {
    std::ifstream in(dir_ / "err");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  fs::path dir_, started_, stopped_, dem_;
  std::vector<pid_t> seen_;  // every fake dem started, for the clean-up
};

}  // namespace

TEST_F(CompareSignals, StopSignalToCompareStopsItsDemsAndExitsWith128PlusSignal) {
  for (int signal : {SIGTERM, SIGINT}) {
    fs::remove(started_);
    fs::remove(stopped_);
    const pid_t compare = start_compare();
    const std::vector<pid_t> dems = wait_for_dems();
    ASSERT_EQ(kill(compare, signal), 0);
    int status = 0;
    ASSERT_EQ(waitpid(compare, &status, 0), compare);
    EXPECT_TRUE(WIFEXITED(status)) << "compare died of signal " << WTERMSIG(status);
    if (WIFEXITED(status)) {
      EXPECT_EQ(WEXITSTATUS(status), 128 + signal) << err();
    }
    for (pid_t p : dems) EXPECT_FALSE(alive(p)) << "dem " << p << " outlived compare";
    EXPECT_EQ(pids_in(stopped_).size(), 2u) << "each dem got the signal";
    EXPECT_NE(err().find(signal == SIGTERM ? "compare: stopped by SIGTERM with 0 of 2 runs done"
                                           : "compare: stopped by SIGINT with 0 of 2 runs done"),
              std::string::npos)
        << err();
  }
}

TEST_F(CompareSignals, KilledCompareTakesItsDemsAlong) {
  const pid_t compare = start_compare();
  const std::vector<pid_t> dems = wait_for_dems();
  ASSERT_EQ(kill(compare, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(compare, &status, 0), compare);
  bool any = true;
  for (auto until = std::chrono::steady_clock::now() + 10s;
       any && std::chrono::steady_clock::now() < until; std::this_thread::sleep_for(20ms)) {
    any = false;
    for (pid_t p : dems) any = any || alive(p);
  }
  for (pid_t p : dems) EXPECT_FALSE(alive(p)) << "dem " << p << " outlived a SIGKILLed compare";
  // Each was asked to stop (SIGTERM: dem writes its checkpoint) rather than killed.
  for (auto until = std::chrono::steady_clock::now() + 5s;
       pids_in(stopped_).size() < 2 && std::chrono::steady_clock::now() < until;)
    std::this_thread::sleep_for(20ms);
  EXPECT_EQ(pids_in(stopped_).size(), 2u);
}

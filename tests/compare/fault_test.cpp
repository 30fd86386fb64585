// Faults in a sweep: a dem of a running sweep killed with SIGKILL fails that sweep; the same
// compare again (resuming the killed case from its checkpoint, or starting it afresh) gives the
// table of an undisturbed sweep, byte for byte. Tiny cases: 120 beads, R = 2 d, short stages.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"

extern char** environ;

namespace sc = siloscope::compare;
namespace fs = std::filesystem;

namespace {

using namespace std::chrono_literals;

std::vector<std::string> sweep_args(const fs::path& results) {
  return {sc::testing::compare_executable(),
          "--dem",
          sc::testing::real_dem(),
          "--results",
          results.string(),
          "--mu",
          "0.3,0.6",
          "--seeds",
          "2",
          "--radius",
          "2",
          "--count",
          "120",
          "--packing",
          "own",
          "--window-top",
          "1",
          "--window-bottom",
          "0.5",
          "--jobs",
          "2",
          "--no-plots",
          "--format",
          "csv",
          "--dem-set",
          "pour.volume_fraction=0.3",
          "--dem-set",
          "settle.max_time=60",  // to a threshold no column reaches: each dem lives about 2 s
          "--dem-set",
          "settle.ke_threshold=1e-30",
          "--dem-set",
          "motion.duration=1",
          "--dem-set",
          "motion.relax_time=0.5",
          "--dem-set",
          "time.dt=4e-4",
          "--dem-set",
          "output.checkpoint_interval=0.5"};
}

pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0);
  return pid;
}

int finish(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The dem processes whose parent is `parent` (from /proc/<pid>/stat: "pid (comm) state ppid").
std::vector<pid_t> dem_children(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read(entry.path() / "stat");
    const auto open = stat.find('('), close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    if (stat.substr(open + 1, close - open - 1) != "dem" || stat[close + 2] == 'Z') continue;
    if (std::stol(stat.substr(close + 4)) == parent) out.push_back(std::stoi(name));
  }
  return out;
}

}  // namespace

TEST(FaultsInASweep, RerunAfterAKilledDemGivesTheUndisturbedTable) {
  const fs::path dir = sc::testing::scratch_dir("faults");
  const unsigned seed = std::random_device{}();
  SCOPED_TRACE("random seed " + std::to_string(seed));
  std::mt19937 random(seed);

  ASSERT_EQ(finish(start(sweep_args(dir / "calm"), dir / "calm.log")), 0) << read(dir / "calm.log");
  const std::string calm = read(dir / "calm" / "table.csv");
  ASSERT_NE(calm.find("\n0.6,"), std::string::npos) << calm;

  // Kill one running dem, chosen at random, a random 0.1-0.7 s after it is seen (each lives about
  // 2 s on an AVX-512 core of 2026; one that ended meanwhile is passed over for the next).
  const pid_t compare = start(sweep_args(dir / "hit"), dir / "hit.log");
  pid_t killed = -1;
  const auto give_up = std::chrono::steady_clock::now() + 120s;
  while (killed < 0 && std::chrono::steady_clock::now() < give_up) {
    const std::vector<pid_t> dems = dem_children(compare);
    if (dems.empty()) {
      std::this_thread::sleep_for(10ms);
      continue;
    }
    const pid_t victim =
        dems[std::uniform_int_distribution<std::size_t>(0, dems.size() - 1)(random)];
    std::this_thread::sleep_for(
        std::chrono::milliseconds(std::uniform_int_distribution<int>(100, 700)(random)));
    if (kill(victim, SIGKILL) == 0) killed = victim;
  }
  ASSERT_GT(killed, 0) << "no dem of the sweep was caught running";
  EXPECT_EQ(finish(compare), 1) << read(dir / "hit.log");
  EXPECT_NE(read(dir / "hit.log").find("(exit 137"), std::string::npos) << read(dir / "hit.log");

  ASSERT_EQ(finish(start(sweep_args(dir / "hit"), dir / "again.log")), 0)
      << read(dir / "again.log");
  EXPECT_EQ(read(dir / "hit" / "table.csv"), calm);
  fs::remove_all(dir);
}

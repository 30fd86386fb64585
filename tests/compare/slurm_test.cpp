// compare --executor slurm against a real Slurm (scripts/slurm-local.sh start; SLURM_CONF set):
// a sweep's table equals the local executor's byte for byte, with a cache path and an sbatch
// option full of shell syntax; a cancelled task is reported and resubmitted; a task sent SIGTERM
// requeues itself and resumes to the same run file; a second compare adopts the first one's
// tasks. Skipped (with the reason) where no Slurm controller answers. Without Slurm's commands
// the executor fails at once, and a case folder others can write is refused: those run anywhere.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <set>
#include <sstream>
#include <thread>

#include "siloscope/compare/job_runner.hpp"
#include "siloscope/compare/slurm_executor.hpp"
#include "test_support.hpp"

namespace sc = siloscope::compare;
namespace fs = std::filesystem;
using Strings = std::vector<std::string>;

namespace {

const std::string compare_exe = SILOSCOPE_COMPARE_EXECUTABLE;

// Why Slurm cannot be used here, or empty when a controller answers.
std::string slurm_missing() {
  const sc::CommandOutput out = [] {
    try {
      return sc::capture({"squeue", "--me", "--noheader"});
    } catch (const std::exception& e) {
      sc::CommandOutput failed;
      failed.err = e.what();
      return failed;
    }
  }();
  if (out.exit_code == 0) return {};
  return "no Slurm controller answers (" + out.err.substr(0, out.err.find('\n')) +
         "); start one with scripts/slurm-local.sh start and export SLURM_CONF";
}

#define REQUIRE_SLURM()                      \
  do {                                       \
    const std::string why = slurm_missing(); \
    if (!why.empty()) GTEST_SKIP() << why;   \
  } while (0)

// A sweep of tiny cases (100 beads, R = 2 d, no wall motion). long_cases: settle runs its full
// 60 tau (about 2e7 particle-steps, several seconds) so that a task can be hit mid-run.
Strings sweep_args(const std::string& mu, int seeds, bool long_cases) {
  Strings args{compare_exe,
               "--mu",
               mu,
               "--seeds",
               std::to_string(seeds),
               "--radius",
               "2",
               "--count",
               "100",
               "--dem",
               sc::testing::real_dem(),
               "--dem-set",
               "motion.wall=none",
               "--dem-set",
               "time.dt=4e-4",
               "--no-plots",
               "--format",
               "csv"};
  // A long case still runs when a test signals it a second or two after it started: 400 tau of
  // settling (about 1e6 steps, 5.6 s on an AVX-512 core of 2026) to a threshold no column
  // reaches, so that its length does not depend on how soon this one comes to rest.
  const Strings settle = long_cases ? Strings{"--dem-set", "settle.max_time=400", "--dem-set",
                                              "settle.ke_threshold=1e-30"}
                                    : Strings{"--dem-set", "settle.max_time=4"};
  args.insert(args.end(), settle.begin(), settle.end());
  return args;
}

Strings with(Strings args, const Strings& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

Strings slurm_args(const fs::path& results, const fs::path& cache) {
  return {"--executor", "slurm",          "--slurm-poll", "0.5",
          "--results",  results.string(), "--cache",      cache.string()};
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The case folders of a cache (its 16-hex-digit keys).
std::vector<fs::path> case_dirs(const fs::path& cache) {
  std::vector<fs::path> dirs;
  if (!fs::exists(cache)) return dirs;
  for (const auto& e : fs::directory_iterator(cache))
    if (e.is_directory() && fs::exists(e.path() / "scenario.toml")) dirs.push_back(e.path());  // a case
  return dirs;
}

std::string job_of(const fs::path& dir) {
  std::string id = read(dir / "slurm.job");
  while (!id.empty() && id.back() == '\n') id.pop_back();
  return id;
}

std::string state_of(const std::string& id) {
  const sc::CommandOutput out = sc::capture(
      {"squeue", "--noheader", "--array", "--states=all", "--jobs=" + id, "--format=%T"});
  std::string state = out.out.substr(0, out.out.find('\n'));
  return state;
}

// Waits (up to a minute) until `n` case folders of the cache have a task that is RUNNING and
// whose dem has started (dem.log names its contact kernel); returns their task ids.
Strings wait_for_running(const fs::path& cache, std::size_t n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    Strings ids;
    for (const fs::path& d : case_dirs(cache)) {
      if (!fs::exists(d / "slurm.job")) continue;
      const std::string id = job_of(d);
      if (state_of(id) == "RUNNING" &&
          read(d / "dem.log").find("contact kernel") != std::string::npos)
        ids.push_back(id);
    }
    if (ids.size() >= n) return ids;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return {};
}

std::future<sc::CommandOutput> start(const Strings& argv) {
  return std::async(std::launch::async, [argv] { return sc::capture(argv); });
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(SlurmExecutor, SweepTableEqualsTheLocalOneAndShellTextStaysText) {
  REQUIRE_SLURM();
  const fs::path dir = sc::testing::scratch_dir("slurm-sweep");
  const Strings sweep = sweep_args("0.2,0.5", 2, false);
  const sc::CommandOutput local =
      sc::capture(with(sweep, {"--results", (dir / "local").string(), "--jobs", "2"}));
  ASSERT_EQ(local.exit_code, 0) << local.err;

  // Every kind of shell syntax in the cache path and in an sbatch option: if any of it reached a
  // shell, a file named "pwned" would appear, or the paths would not match.
  const fs::path cache = dir / "cache with 'single' \"double\" $HOME ; touch pwned";
  const std::string comment = "it's \"odd\" $HOME ; touch pwned";
  const sc::CommandOutput slurm = sc::capture(
      with(sweep, with(slurm_args(dir / "slurm", cache), {"--slurm-opt=--comment=" + comment})));
  ASSERT_EQ(slurm.exit_code, 0) << slurm.err;
  std::printf("%s", slurm.err.c_str());
  EXPECT_TRUE(contains(slurm.err, "4 DEM cases submitted")) << slurm.err;
  EXPECT_EQ(read(dir / "slurm" / "table.csv"), read(dir / "local" / "table.csv"));
  EXPECT_FALSE(read(dir / "slurm" / "table.csv").empty());
  const std::vector<fs::path> dirs = case_dirs(cache);
  ASSERT_EQ(dirs.size(), 4u);
  const std::string id = job_of(dirs.front());
  const sc::CommandOutput recorded = sc::capture(
      {"squeue", "--noheader", "--array", "--states=all", "--jobs=" + id, "--format=%k"});
  EXPECT_EQ(recorded.out, comment + "\n");
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_NE(e.path().filename(), "pwned") << e.path();
  EXPECT_FALSE(fs::exists("pwned"));
  fs::remove_all(dir);
}

TEST(SlurmExecutor, CancelledTaskIsReportedAndResubmitted) {
  REQUIRE_SLURM();
  const fs::path dir = sc::testing::scratch_dir("slurm-cancel");
  const fs::path cache = dir / "cache";
  auto run = start(with(sweep_args("0.5", 1, true), slurm_args(dir / "results", cache)));
  const Strings ids = wait_for_running(cache, 1);
  ASSERT_EQ(ids.size(), 1u) << "the task did not start";
  const sc::CommandOutput cancel = sc::capture({"scancel", ids[0]});
  ASSERT_EQ(cancel.exit_code, 0) << cancel.err;
  const sc::CommandOutput out = run.get();
  std::printf("%s", out.err.c_str());
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_TRUE(contains(out.err, "Slurm task " + ids[0] + " ended CANCELLED")) << out.err;
  EXPECT_TRUE(contains(out.err, "dem.log ends:")) << out.err;
  EXPECT_TRUE(contains(out.err, "(retry 1 of 1)")) << out.err;
  EXPECT_TRUE(fs::exists(dir / "results" / "table.csv"));
  const std::vector<fs::path> dirs = case_dirs(cache);
  ASSERT_EQ(dirs.size(), 1u);
  EXPECT_NE(job_of(dirs[0]), ids[0]);  // the resubmitted task's id is the one recorded now
  EXPECT_TRUE(fs::exists(dirs[0] / "run.h5"));
  fs::remove_all(dir);
}

TEST(SlurmExecutor, TaskThatFailsAgainAfterItsRetriesIsNamedWithItsLog) {
  REQUIRE_SLURM();
  const fs::path dir = sc::testing::scratch_dir("slurm-fail");
  const fs::path cache = dir / "cache";
  // dem accepts the scenario but its pour fails at run time, every time.
  const sc::CommandOutput out = sc::capture(
      with(sweep_args("0.5", 1, false),
           with(slurm_args(dir / "results", cache),
                {"--dem-set", "pour.volume_fraction=0.6", "--dem-set", "pour.max_attempts=1"})));
  std::printf("%s", out.err.c_str());
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_TRUE(contains(out.err, "ended FAILED without its run file")) << out.err;
  EXPECT_TRUE(contains(out.err, "    dem: error: pour: placed only")) << out.err;
  EXPECT_TRUE(contains(out.err, "(retry 1 of 1)")) << out.err;
  EXPECT_TRUE(contains(out.err, "compare: error: 1 of 1 DEM runs failed: mu_w=0.5 d=1 seed=1"))
      << out.err;
  EXPECT_TRUE(contains(out.err, "after 1 retry")) << out.err;
  EXPECT_FALSE(fs::exists(dir / "results" / "table.csv"));
  fs::remove_all(dir);
}

TEST(SlurmExecutor, TaskSentSigtermRequeuesAndResumesToTheSameRunFile) {
  REQUIRE_SLURM();
  const fs::path dir = sc::testing::scratch_dir("slurm-requeue");
  const fs::path cache = dir / "cache";
  const Strings command = with(sweep_args("0.5", 1, true), slurm_args(dir / "results", cache));
  const sc::CommandOutput submitted = sc::capture(with(command, {"--submit-only"}));
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  EXPECT_TRUE(contains(submitted.err, "run the same command without --submit-only"))
      << submitted.err;
  const Strings ids = wait_for_running(cache, 1);
  ASSERT_EQ(ids.size(), 1u) << "the task did not start";
  std::this_thread::sleep_for(std::chrono::seconds(1));
  // What Slurm sends before a time limit (sbatch --signal=B:TERM@...): SIGTERM to the task's
  // shell (without --batch, scancel --signal reaches job steps only, and these tasks have none).
  const sc::CommandOutput term = sc::capture({"scancel", "--batch", "--signal=TERM", ids[0]});
  ASSERT_EQ(term.exit_code, 0) << term.err;
  const sc::CommandOutput out = sc::capture(command);
  std::printf("%s", out.err.c_str());
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_TRUE(contains(out.err, "0 DEM cases submitted")) << out.err;
  const fs::path case_dir = case_dirs(cache).at(0);
  EXPECT_EQ(job_of(case_dir), ids[0]);  // requeued, not submitted again
  const std::string log = read(case_dir / "dem.log");
  std::printf("%s", log.c_str());
  EXPECT_TRUE(contains(log, "checkpoint run.h5.checkpoint")) << log;
  EXPECT_TRUE(contains(log, "requeueing")) << log;
  EXPECT_TRUE(contains(log, "dem: resumed")) << log;

  const fs::path reference = dir / "uninterrupted.h5";
  const sc::CommandOutput ref =
      sc::capture({sc::testing::real_dem(), "run", (case_dir / "scenario.toml").string(), "--out",
                   reference.string(), "--threads", "1"});
  ASSERT_EQ(ref.exit_code, 0) << ref.out << ref.err;
  const sc::CommandOutput diff =
      sc::capture({"h5diff", reference.string(), (case_dir / "run.h5").string()});
  EXPECT_EQ(diff.exit_code, 0) << diff.out << diff.err;
  fs::remove_all(dir);
}

TEST(SlurmExecutor, SecondCompareAdoptsTheFirstOnesTasks) {
  REQUIRE_SLURM();
  const fs::path dir = sc::testing::scratch_dir("slurm-adopt");
  const fs::path cache = dir / "cache";
  const Strings sweep = sweep_args("0.5", 2, true);
  auto first = start(with(sweep, slurm_args(dir / "first", cache)));
  const Strings ids = wait_for_running(cache, 1);
  ASSERT_FALSE(ids.empty()) << "no task started";
  std::set<std::string> before;
  for (const fs::path& d : case_dirs(cache)) before.insert(job_of(d));
  const sc::CommandOutput second = sc::capture(with(sweep, slurm_args(dir / "second", cache)));
  const sc::CommandOutput one = first.get();
  std::printf("%s%s", one.err.c_str(), second.err.c_str());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_TRUE(contains(second.err, "0 DEM cases submitted, 2 already queued, running or finished"))
      << second.err;
  std::set<std::string> after;
  for (const fs::path& d : case_dirs(cache)) after.insert(job_of(d));
  EXPECT_EQ(before.size(), 2u);
  EXPECT_EQ(after, before);
  EXPECT_EQ(read(dir / "first" / "table.csv"), read(dir / "second" / "table.csv"));
  fs::remove_all(dir);
}

TEST(SlurmExecutor, WithoutSlurmFailsAtOnceNamingWhatIsMissing) {
  const fs::path dir = sc::testing::scratch_dir("slurm-missing");
  const auto begin = std::chrono::steady_clock::now();
  const sc::CommandOutput out =
      sc::capture(with({"/usr/bin/env", "PATH=" + (dir / "empty").string()},
                       with(sweep_args("0.5", 1, false),
                            {"--executor", "slurm", "--results", (dir / "r").string()})));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_EQ(out.err,
            "compare: error: --executor slurm: sbatch not found in PATH (install Slurm's client "
            "commands, Debian package slurm-client, or use --executor local)\n");
  EXPECT_LT(seconds, 10.0);  // no DEM case was run first
  EXPECT_TRUE(case_dirs(dir / "r" / "cases").empty());
  fs::remove_all(dir);
}

TEST(SlurmExecutor, CacheThatCannotBeWrittenIsNamed) {
  REQUIRE_SLURM();
  const fs::path dir = sc::testing::scratch_dir("slurm-readonly");
  std::ofstream(dir / "file") << "a file, not a folder";
  const sc::CommandOutput out = sc::capture(
      with(sweep_args("0.5", 1, false), slurm_args(dir / "results", dir / "file" / "cache")));
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_EQ(out.err, "compare: error: --cache " + (dir / "file" / "cache").string() +
                         " is not writable: Slurm tasks write their run files into it; give "
                         "--cache a folder of yours on a filesystem the compute nodes share\n");
  fs::remove_all(dir);
}

TEST(SlurmExecutor, FolderOthersCanWriteIsRefused) {
  const fs::path dir = sc::testing::scratch_dir("slurm-perms");
  fs::create_directories(dir / "case");
  chmod((dir / "case").c_str(), 0755);
  EXPECT_NO_THROW(sc::check_private_folder(dir / "case", "case folder"));
  chmod((dir / "case").c_str(), 0775);
  try {
    sc::check_private_folder(dir / "case", "case folder");
    ADD_FAILURE() << "a group-writable folder was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "writable by group or others")) << e.what();
  }
  chmod((dir / "case").c_str(), 0757);
  EXPECT_THROW(sc::check_private_folder(dir / "case", "case folder"), std::runtime_error);
  fs::create_directory_symlink(dir / "case", dir / "link");
  chmod((dir / "case").c_str(), 0755);
  EXPECT_THROW(sc::check_private_folder(dir / "link", "case folder"), std::runtime_error);
  fs::remove_all(dir);
}

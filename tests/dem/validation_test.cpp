// Every scenario value is checked against its domain before a run starts, and a starting packing
// against the scenario: the errors name the key, the value and what is allowed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "siloscope/dem/protocol.hpp"
#include "siloscope/dem/run_file.hpp"
#include "siloscope/dem/scenario.hpp"

using namespace siloscope::dem;

namespace {

// Empty unless resolving the scenario with these overrides fails; then the error.
std::string error_of(const std::vector<std::string>& sets) {
  try {
    Scenario::resolve("", "test.toml", sets);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// 20 beads at a coarse step: poured and settled in a fraction of a second.
std::vector<std::string> tiny_sets() {
  return {"particles.count=20", "silo.radius=2", "time.dt=1e-3", "time.force_dt=true",
          "settle.max_time=0.2"};
}

Scenario tiny(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = tiny_sets();
  sets.insert(sets.end(), extra.begin(), extra.end());
  return Scenario::resolve("", "validation test", sets);
}

}  // namespace

TEST(Validation, InfiniteOrHugeStageDurationsAreRefusedNamingTheKey) {
  for (const std::string key : {"settle.max_time", "motion.duration", "motion.relax_time"}) {
    for (const std::string value : {"inf", "1e20", "nan"}) {
      const std::string error = error_of({key + "=" + value});
      EXPECT_NE(error.find(key), std::string::npos) << key << "=" << value << ": " << error;
      if (value == "1e20") {
        EXPECT_NE(error.find("largest allowed"), std::string::npos) << error;
      }
    }
  }
  // The bound is what a step count can hold, not a guess at a sensible length.
  EXPECT_EQ(error_of({"motion.duration=1e11", "time.dt=1e-4"}), "");
  EXPECT_NE(error_of({"motion.duration=1e12", "time.dt=1e-4"}), "");
}

TEST(Validation, InfiniteIntervalsAreRefusedNamingTheKey) {
  for (const std::string key : {"output.interval", "output.frame_interval",
                                "output.checkpoint_interval", "settle.check_interval"}) {
    for (const std::string value : {"inf", "-inf", "nan", "1e20"}) {
      const std::string error = error_of({key + "=" + value});
      EXPECT_NE(error.find(key), std::string::npos) << key << "=" << value << ": " << error;
    }
  }
  // 0 keeps its documented meaning: frames at the end only, checkpoints at the end only.
  EXPECT_EQ(error_of({"output.frame_interval=0", "output.checkpoint_interval=0"}), "");
  EXPECT_NE(error_of({"output.interval=0"}).find("output.interval"), std::string::npos);
}

TEST(Validation, NonFiniteGravityAndVelocitiesAreRefusedNamingTheKey) {
  for (const std::string key : {"time.gravity", "motion.velocity", "pour.velocity", "silo.radius",
                                "contact.k_n", "walls.mu_cylinder"}) {
    for (const std::string value : {"inf", "-inf", "nan"}) {
      const std::string error = error_of({key + "=" + value});
      EXPECT_NE(error.find("'" + key + "'"), std::string::npos)
          << key << "=" << value << ": " << error;
      EXPECT_NE(error.find("finite"), std::string::npos) << error;
    }
  }
}

TEST(Validation, HugeParticleCountIsRefusedBeforeItsMemoryIsAllocated) {
  Scenario s = tiny();
  s.particle_count = 1000000;
  EXPECT_NO_THROW(require_memory(s, 2e9));
  try {
    require_memory(s, 1e8);
    FAIL() << "1e6 beads accepted in 100 MB";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("particles.count = 1000000"), std::string::npos) << what;
    EXPECT_NE(what.find("at most 100000 beads"), std::string::npos) << what;
  }
  // A protocol refuses it before the engine's arrays exist (not a bad_alloc half-way).
  s.particle_count = 1000000000000;
  try {
    Protocol protocol(s);
    FAIL() << "a protocol of 1e12 beads was made";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("particles.count"), std::string::npos) << e.what();
  }
}

TEST(Validation, KeysHelpColumnsNeverMerge) {
  std::istringstream help(scenario_keys_help());
  const std::map<std::string, std::string> keys = tiny().flat();
  std::size_t lines = 0;
  for (std::string line; std::getline(help, line); ++lines) {
    const std::string first = line.substr(0, line.find(' '));
    EXPECT_TRUE(keys.count(first)) << "the line does not start with a key and a space: " << line;
  }
  EXPECT_EQ(lines, keys.size());
}

TEST(Validation, PackingThatDiffersFromTheScenarioIsRefusedNamingTheKeys) {
  const std::string packing =
      (std::filesystem::temp_directory_path() /
       ("siloscope_validation_packing_" + std::to_string(::getpid()) + ".h5"))
          .string();
  Protocol pour(tiny());
  pour.run();
  write_run_file(packing, pour, true);

  EXPECT_NO_THROW(Protocol(tiny({"initial.packing=" + packing, "walls.mu_cylinder=0.9"})));
  struct Case {
    std::string set, key, scenario_value, packing_value;
  };
  for (const Case& c : {Case{"particles.count=30", "particles.count", "30", "20"},
                        Case{"particles.diameter=0.8", "particles.diameter", "0.8", "1"},
                        Case{"silo.radius=2.5", "silo.radius", "2.5", "2"}}) {
    try {
      Protocol next(tiny({"initial.packing=" + packing, c.set}));
      ADD_FAILURE() << c.set << ": the packing's geometry ran under the scenario's numbers";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.key + " = " + c.scenario_value), std::string::npos) << what;
      EXPECT_NE(what.find("has " + c.packing_value), std::string::npos) << what;
    }
  }
  std::filesystem::remove(packing);
}

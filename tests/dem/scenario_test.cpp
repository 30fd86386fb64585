// Scenario input errors name the key and the fix; presets and overrides resolve as documented.
#include "siloscope/dem/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "siloscope/dem/pour.hpp"
#include "siloscope/dem/stage.hpp"
#include "siloscope/dem/version.hpp"

using namespace siloscope::dem;

namespace {
std::string error_of(const std::string& toml, const std::vector<std::string>& sets = {}) {
  try {
    Scenario::resolve(toml, "test.toml", sets);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scenario, DefaultResolvesWithLandryPreset) {
  const Scenario s = Scenario::resolve(default_scenario_toml(), "default", {});
  EXPECT_EQ(s.preset, "landry");
  EXPECT_DOUBLE_EQ(s.contact.k_n, 2e5);
  EXPECT_DOUBLE_EQ(s.contact.k_t, 2e5 * 2.0 / 7.0);
  EXPECT_GT(s.pour_z_top, s.pour_z_bottom);
}

TEST(Scenario, PaperPresetAndOverrides) {
  const Scenario s = Scenario::resolve("preset = \"paper\"\n", "t", {"contact.k_n=1e5", "silo.radius=7"});
  EXPECT_DOUBLE_EQ(s.contact.gamma_t, 100.0);
  EXPECT_DOUBLE_EQ(s.contact.k_n, 1e5);
  EXPECT_DOUBLE_EQ(s.contact.k_t, 1e5 * 2.0 / 7.0);  // k_t follows k_n unless given
  EXPECT_DOUBLE_EQ(s.silo_radius, 7.0);
}

TEST(Scenario, ResolvedTomlRoundTrips) {
  // Values away from every default, so that a key the TOML drops or misreads shows up as a
  // different field after the round trip (comparing two to_toml() strings would not see it).
  const Scenario s = Scenario::resolve(
      default_scenario_toml(), "d",
      {"walls.mu_cylinder=0.8", "silo.radius=7.25", "contact.k_n=3e5", "contact.gamma_t=12",
       "time.dt=5e-5", "motion.wall=floor", "motion.velocity=0.02", "output.slab_thickness=0.5",
       "settle.max_time=33"});
  const Scenario t = Scenario::resolve(s.to_toml(), "round trip", {});
  EXPECT_DOUBLE_EQ(t.mu_cylinder, 0.8);
  EXPECT_DOUBLE_EQ(t.silo_radius, 7.25);
  EXPECT_DOUBLE_EQ(t.contact.k_n, 3e5);
  EXPECT_DOUBLE_EQ(t.contact.k_t, s.contact.k_t);
  EXPECT_DOUBLE_EQ(t.contact.gamma_t, 12.0);
  EXPECT_DOUBLE_EQ(t.dt, 5e-5);
  EXPECT_EQ(t.motion_wall, "floor");
  EXPECT_DOUBLE_EQ(t.motion_velocity, 0.02);
  EXPECT_DOUBLE_EQ(t.slab_thickness, 0.5);
  EXPECT_DOUBLE_EQ(t.settle_max_time, 33.0);
  EXPECT_DOUBLE_EQ(t.pour_z_bottom, s.pour_z_bottom);
  EXPECT_DOUBLE_EQ(t.pour_z_top, s.pour_z_top);
  EXPECT_EQ(t.to_toml(), s.to_toml());
}

TEST(Scenario, MisspeltKeyNamesTheKeyAndSuggests) {
  const std::string e = error_of("[silo]\nraduis = 5\n");
  EXPECT_NE(e.find("silo.raduis"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'silo.radius'"), std::string::npos) << e;
  EXPECT_NE(error_of("", {"partciles.count=5"}).find("particles.count"), std::string::npos);
}

TEST(Scenario, BadValuesNameTheKey) {
  EXPECT_NE(error_of("[silo]\nradius = -2\n").find("silo.radius"), std::string::npos);
  EXPECT_NE(error_of("[particles]\ndiameter = 0\n").find("particles.diameter"), std::string::npos);
  EXPECT_NE(error_of("[pour]\nvolume_fraction = 0.7\n").find("pour.volume_fraction"), std::string::npos);
  EXPECT_NE(error_of("[particles]\ncount = \"many\"\n").find("particles.count"), std::string::npos);
  EXPECT_NE(error_of("", {"seed=-1"}).find("seed"), std::string::npos);
  EXPECT_NE(error_of("preset = \"stiff\"\n").find("preset"), std::string::npos);
}

TEST(Scenario, TimeStepAboveATenthOfTheContactTimeIsRefusedUnlessForced) {
  const std::string e = error_of("[time]\ndt = 1e-3\n");
  EXPECT_NE(e.find("time.dt"), std::string::npos) << e;
  EXPECT_NE(e.find("contact time"), std::string::npos) << e;
  EXPECT_NE(e.find("time.force_dt"), std::string::npos) << e;
  EXPECT_EQ(error_of("[time]\ndt = 1e-3\nforce_dt = true\n"), "");
}

TEST(Scenario, ImpossibleInsertionIsAnErrorNotAShortfall) {
  // 0.55 is accepted as a value but random sequential insertion jams near 0.38.
  const Scenario s = Scenario::resolve("[pour]\nvolume_fraction = 0.55\nmax_attempts = 50\n", "t", {});
  Simulation sim(s.simulation_settings());
  Pourer pourer(s);
  try {
    pourer.insert_batch(sim);
    FAIL() << "expected the insertion to fail";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("pour.volume_fraction"), std::string::npos) << e.what();
  }
}

TEST(Scenario, PourPlacesTheRequestedBatchWithoutOverlap) {
  const Scenario s = Scenario::resolve("[particles]\ncount = 400\n", "t", {});
  Simulation sim(s.simulation_settings());
  Pourer pourer(s);
  const auto placed = pourer.insert_batch(sim);
  EXPECT_EQ(placed, pourer.batch_size());
  // The batch fills the region at the requested volume fraction (to one bead).
  const double region = M_PI * std::pow(s.silo_radius - 0.5, 2) * (s.pour_z_top - s.pour_z_bottom);
  EXPECT_NEAR(placed * M_PI / 6.0, s.pour_volume_fraction * region, M_PI / 6.0);
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LT(std::hypot(p.position[i].x(), p.position[i].y()), s.silo_radius - 0.5);
    for (std::size_t j = i + 1; j < p.size(); ++j)
      ASSERT_GE((p.position[i] - p.position[j]).norm(), 1.0);
  }
}

TEST(ScenarioKeys, OverridesFromTypedKeysReadBackBitForBit) {
  namespace k = scenario_keys;
  const double mu = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
  const Scenario s = Scenario::resolve(
      "", "t",
      {k::mu_cylinder.set(mu), k::particle_count.set(123), k::seed.set(4611686018427387904ull),
       k::lid.set(true), k::motion_wall.set(MovingWall::floor), k::initial_packing.set("a b.h5")});
  EXPECT_EQ(k::mu_cylinder.of(s), mu);
  EXPECT_EQ(k::particle_count.of(s), 123);
  EXPECT_EQ(s.seed, 4611686018427387904ull);  // 2^62
  EXPECT_TRUE(k::lid.of(s));
  EXPECT_EQ(k::motion_wall.of(s), MovingWall::floor);
  EXPECT_EQ(s.motion_wall, "floor");
  EXPECT_EQ(s.initial_packing, "a b.h5");
  EXPECT_EQ(k::mu_cylinder.table(), "walls");
  EXPECT_EQ(k::mu_cylinder.name(), "mu_cylinder");
  EXPECT_EQ(k::seed.table(), "");
  EXPECT_EQ(k::seed.name(), "seed");
}

TEST(ScenarioKeys, AKeysOwnDomainIsCheckedAndNamed) {
  namespace k = scenario_keys;
  EXPECT_EQ(error_of("", {k::mu_floor.set(-1.0)}), "walls.mu_floor must be non-negative");
  EXPECT_EQ(error_of("", {k::motion_wall.path + std::string("=sideways")}),
            "motion.wall must be none, cylinder or floor");
  EXPECT_EQ(error_of("", {k::particle_count.set(0)}),
            "particles.count must be a positive number of beads");
}

TEST(ScenarioKeys, ResolvedTextIsHeadedByTheEngineAndItsResultsRevision) {
  const Scenario s = Scenario::load("", {});
  const std::string text = s.resolved_text();
  EXPECT_EQ(text.substr(0, text.find('\n')), "# " + version_line());
  EXPECT_EQ(text.substr(text.find('\n') + 1), s.to_toml());
  EXPECT_NE(version_line().find("results revision " + std::to_string(kResultsRevision)),
            std::string::npos);
}

TEST(Stages, NamesReadBackToTheirStage) {
  for (Stage stage : kStages) EXPECT_EQ(parse_stage(to_string(stage)), stage);
  EXPECT_EQ(to_string(Stage::relax), "relax");
  EXPECT_FALSE(parse_stage("fill").has_value());
}

// compare paper's plan: how many cases each figure runs, the dry run's JSON, and the CPU-time
// estimate's response to the bead count and the wall travel; the CLI's dry run calls no dem.
#include "siloscope/compare/paper_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "siloscope/compare/job_runner.hpp"
#include "test_support.hpp"

namespace sc = siloscope::compare;

namespace {

std::size_t count_of(const sc::PaperPlan& plan, const std::string& figure) {
  return static_cast<std::size_t>(
      std::count_if(plan.cases.begin(), plan.cases.end(),
                    [&](const sc::PaperCase& c) { return c.figure == figure; }));
}

bool has_set(const sc::PaperCase& c, const std::string& set) {
  return std::find(c.spec.sets.begin(), c.spec.sets.end(), set) != c.spec.sets.end();
}

}  // namespace

TEST(PaperPlan, CasesPerFigure) {
  for (const std::string scale : {"paper", "reduced"}) {
    const sc::PaperScale s = sc::paper_scale(scale);
    const sc::PaperPlan all = sc::plan_paper(s, "all", 5);
    EXPECT_EQ(count_of(all, "2"), 5 * s.diameters.size()) << scale;
    EXPECT_EQ(count_of(all, "3"), 5 * s.mu_w.size()) << scale;
    EXPECT_EQ(count_of(all, "4"), 5u) << scale;
    EXPECT_EQ(count_of(all, "5"), 5 * s.mu_w.size()) << scale;
    EXPECT_EQ(count_of(all, "packing"), 5u) << scale;  // one shared pour per seed
    EXPECT_EQ(all.cases.size(), 5 * (2 * s.mu_w.size() + s.diameters.size() + 2));
    // Figs. 2 and 3 need no packing; 4 and 5 share theirs.
    EXPECT_EQ(sc::plan_paper(s, "2", 3).cases.size(), 3 * s.diameters.size());
    EXPECT_EQ(sc::plan_paper(s, "3", 2).cases.size(), 2 * s.mu_w.size());
    EXPECT_EQ(sc::plan_paper(s, "5", 2).cases.size(), 2 * s.mu_w.size() + 2);
    EXPECT_EQ(sc::plan_paper(s, "claims", 2).cases.size(),
              sc::plan_paper(s, "all", 2).cases.size());
  }
}

TEST(PaperPlan, PaperScaleIsThePapersSetUp) {
  const sc::PaperPlan plan = sc::plan_paper(sc::paper_scale("paper"), "all", 1);
  for (const sc::PaperCase& c : plan.cases) {
    EXPECT_TRUE(has_set(c, "preset=paper")) << c.spec.label;
    EXPECT_TRUE(has_set(c, "pour.volume_fraction=0.13")) << c.spec.label;
    if (c.figure == "2" && c.diameter == 1.0) {
      EXPECT_NEAR(c.particles, 44000, 500);  // the paper's "about 44 000 at d = 1"
      EXPECT_TRUE(has_set(c, "pour.z_top=280"));
      EXPECT_TRUE(has_set(c, "silo.radius=10"));
    }
    if (c.figure == "5") {
      EXPECT_NEAR(c.particles, 5500, 100);  // about 5 500 beads per column at d = 2
      EXPECT_TRUE(has_set(c, "motion.velocity=0.001"));
      EXPECT_TRUE(has_set(c, "silo.radius=5"));
      ASSERT_TRUE(c.packing.has_value());
      EXPECT_EQ(plan.cases.at(*c.packing).figure, "packing");
      EXPECT_EQ(plan.cases.at(*c.packing).seed, c.seed);
    }
  }
}

TEST(PaperPlan, EstimateGrowsWithBeadsAndTravel) {
  sc::PaperScale s = sc::paper_scale("reduced");
  const sc::PaperPlan base = sc::plan_paper(s, "5", 1);
  sc::PaperScale wider = s;
  wider.radius *= 1.5;
  const sc::PaperPlan more_beads = sc::plan_paper(wider, "5", 1);
  sc::PaperScale longer = s;
  longer.travel *= 3;
  const sc::PaperPlan more_travel = sc::plan_paper(longer, "5", 1);
  ASSERT_EQ(base.cases.size(), more_beads.cases.size());
  for (std::size_t i = 0; i < base.cases.size(); ++i) {
    EXPECT_GT(more_beads.cases[i].particles, base.cases[i].particles);
    EXPECT_GT(more_beads.cases[i].estimated_cpu_seconds, base.cases[i].estimated_cpu_seconds);
    if (base.cases[i].figure == "5") {
      EXPECT_GT(more_travel.cases[i].estimated_cpu_seconds, base.cases[i].estimated_cpu_seconds);
    } else {  // the pour does not depend on the travel
      EXPECT_EQ(more_travel.cases[i].estimated_cpu_seconds, base.cases[i].estimated_cpu_seconds);
    }
  }
  EXPECT_GT(more_beads.total_cpu_seconds, base.total_cpu_seconds);
  EXPECT_GT(more_travel.total_cpu_seconds, base.total_cpu_seconds);
  // Seeds multiply the total.
  EXPECT_NEAR(sc::plan_paper(s, "all", 4).total_cpu_seconds,
              4 * sc::plan_paper(s, "all", 1).total_cpu_seconds, 1e-6);
  // Motion case: N steps of dt for settle + travel / speed + relax.
  for (const sc::PaperCase& c : base.cases)
    if (c.figure == "5") {
      const double tau = s.restart_settle + s.travel / s.velocity + s.relax_time;
      EXPECT_NEAR(c.estimated_cpu_seconds,
                  tau / sc::kDtTau * c.particles / sc::kParticleStepsPerCoreSecond, 1e-6);
    }
}

TEST(PaperPlan, BadInputIsRefused) {
  EXPECT_THROW(sc::paper_scale("huge"), std::invalid_argument);
  EXPECT_THROW(sc::plan_paper(sc::paper_scale("paper"), "6", 5), std::invalid_argument);
  EXPECT_THROW(sc::plan_paper(sc::paper_scale("paper"), "all", 0), std::invalid_argument);
  sc::PaperScale narrow = sc::paper_scale("paper");
  narrow.radius = 5;  // d = 4 would have R/d = 1.25
  EXPECT_THROW(sc::plan_paper(narrow, "2", 1), std::invalid_argument);
}

// A part of a figure is the same cases (same specs, hence the same cache keys) as in the whole.
TEST(PaperPlan, PartOfAFigureKeepsEachCaseSpec) {
  const sc::PaperScale reduced = sc::paper_scale("reduced");
  const sc::PaperPlan whole = sc::plan_paper(reduced, "all", 2);
  const sc::PaperPlan part =
      sc::plan_paper(sc::restrict_scale(reduced, {2.0, 3.0}, {0.6}), "all", 2);
  EXPECT_EQ(count_of(part, "2"), 4u);  // d = 2, 3 x 2 seeds
  EXPECT_EQ(count_of(part, "3"), 2u);
  EXPECT_EQ(count_of(part, "5"), 2u);
  EXPECT_EQ(count_of(part, "4"), count_of(whole, "4"));
  for (const sc::PaperCase& c : part.cases) {
    const auto same =
        std::find_if(whole.cases.begin(), whole.cases.end(), [&](const sc::PaperCase& w) {
          return w.spec.label == c.spec.label && w.spec.sets == c.spec.sets;
        });
    EXPECT_NE(same, whole.cases.end()) << c.spec.label << " is not a case of the whole plan";
    if (c.figure == "2") {
      EXPECT_TRUE(c.diameter == 2.0 || c.diameter == 3.0);
    }
    if (c.figure == "3" || c.figure == "5") {
      EXPECT_DOUBLE_EQ(c.mu_w, 0.6);
    }
  }
  try {
    sc::restrict_scale(reduced, {4.0}, {});
    FAIL() << "d = 4 is not in the reduced scale";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--d 4: the reduced scale plans 1,1.5,2,3"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sc::restrict_scale(reduced, {}, {0.5}), std::invalid_argument);
}

TEST(PaperPlan, DryRunJsonThroughTheCli) {
  const auto start = std::chrono::steady_clock::now();
  // "false" as dem: a dry run must not call dem at all.
  const sc::CommandOutput out =
      sc::capture({sc::testing::compare_executable(), "paper", "--scale", "paper", "--seeds", "5",
                   "--figure", "all", "--dry-run", "--format", "json", "--dem", "false"});
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
  ASSERT_EQ(out.exit_code, 0) << out.err;
  for (const char* field : {"\"cases\": [", "\"particles\": 44280", "\"estimated_cpu_seconds\": ",
                            "\"total_cpu_seconds\": ", "\"figure\": \"5\"", "\"stages\": ["})
    EXPECT_NE(out.out.find(field), std::string::npos) << field << "\n" << out.out.substr(0, 400);
  const std::size_t cases = [&] {
    std::size_t n = 0;
    for (auto p = out.out.find("\"particles\""); p != std::string::npos;
         p = out.out.find("\"particles\"", p + 1))
      ++n;
    return n;
  }();
  EXPECT_EQ(cases, sc::plan_paper(sc::paper_scale("paper"), "all", 5).cases.size());
  const sc::CommandOutput md =
      sc::capture({sc::testing::compare_executable(), "paper", "--scale", "reduced", "--figure",
                   "3", "--seeds", "2", "--dry-run", "--dem", "false"});
  ASSERT_EQ(md.exit_code, 0) << md.err;
  EXPECT_NE(md.out.find("| 3 | 0.2 | 2 | 1 |"), std::string::npos) << md.out;
  EXPECT_NE(md.out.find("Total: "), std::string::npos);
  const sc::CommandOutput bad = sc::capture(
      {sc::testing::compare_executable(), "paper", "--figure", "7", "--dry-run", "--dem", "false"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err.rfind("compare: error: --figure '7'", 0), 0u) << bad.err;
}

TEST(PaperPlan, RateSetsTheEstimate) {
  const sc::PaperScale s = sc::paper_scale("paper");
  const sc::PaperPlan reference = sc::plan_paper(s, "5", 2);
  const sc::PaperPlan slower = sc::plan_paper(s, "5", 2, 1, sc::kParticleStepsPerCoreSecond / 2);
  ASSERT_EQ(reference.cases.size(), slower.cases.size());
  for (std::size_t i = 0; i < reference.cases.size(); ++i) {
    double particle_steps = 0.0;
    for (const sc::StageEstimate& st : slower.cases[i].stages) particle_steps += st.particle_steps;
    EXPECT_DOUBLE_EQ(slower.cases[i].estimated_cpu_seconds,
                     particle_steps / (sc::kParticleStepsPerCoreSecond / 2));
    EXPECT_DOUBLE_EQ(slower.cases[i].estimated_cpu_seconds,
                     2 * reference.cases[i].estimated_cpu_seconds);
  }
  EXPECT_DOUBLE_EQ(slower.total_cpu_seconds, 2 * reference.total_cpu_seconds);
  for (double bad : {0.0, -1e7, std::nan(""), HUGE_VAL}) {
    try {
      sc::plan_paper(s, "5", 2, 1, bad);
      ADD_FAILURE() << "rate " << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--rate ", 0), 0u) << e.what();
    }
  }
  // Through the CLI: the rate and the core count (--jobs) reach the printed plan.
  const sc::CommandOutput out = sc::capture(
      {sc::testing::compare_executable(), "paper", "--figure", "5", "--seeds", "2", "--dry-run",
       "--format", "json", "--rate", "6.35e6", "--jobs", "4", "--dem", "false"});
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_NE(out.out.find("\"particle_steps_per_core_second\": 6350000"), std::string::npos)
      << out.out.substr(0, 300);
  EXPECT_NE(out.out.find("\"cores\": 4"), std::string::npos);
  const sc::CommandOutput md =
      sc::capture({sc::testing::compare_executable(), "paper", "--figure", "5", "--seeds", "2",
                   "--dry-run", "--rate", "6.35e6", "--dem", "false"});
  ASSERT_EQ(md.exit_code, 0) << md.err;
  EXPECT_NE(md.out.find("CPU time estimated from 6350000 particle-steps/s per core (--rate)"),
            std::string::npos)
      << md.out.substr(0, 600);
}

// The claim verdicts on constructed numbers: each of the six claims can come out holds,
// contradicted or undecided, depending on the means and their error bars over seeds.
#include "siloscope/compare/paper_claims.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sc = siloscope::compare;

namespace {

// n seeds with mean m and standard error se.
sc::SeedMean sm(double m, double se, int n = 5) { return {m, se, n}; }

sc::BatchCurve curve(const std::string& label, double first, double last, double final_ratio,
                     double se, double value = 0.0) {
  return {label, sm(first, se), sm(last, se), sm(final_ratio, se), value};
}

sc::ProfilePoint point(double mu, const std::string& verdict, double a_low = 0,
                       double a_high = 0.5) {
  sc::ProfilePoint p;
  p.mu_w = mu;
  p.verdict = verdict;
  p.deviation = {0.03, 0.02, 0.04};
  p.zone_a = {0.5 * (a_low + a_high), a_low, a_high};
  return p;
}

}  // namespace

TEST(PaperClaims, SeedMeanAndStudentInterval) {
  const sc::SeedMean m = sc::seed_mean({1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(m.mean, 3.0);
  EXPECT_NEAR(m.se, std::sqrt(2.5 / 5), 1e-12);
  EXPECT_NEAR(m.half_width(), 2.7764451 * m.se, 1e-6);  // t_{4, 0.975}
  EXPECT_TRUE(std::isinf(sc::seed_mean({2.0}).half_width()));
  const sc::SeedMean d = sc::difference(sm(1, 0.3, 5), sm(0.5, 0.4, 3));
  EXPECT_DOUBLE_EQ(d.mean, 0.5);
  EXPECT_DOUBLE_EQ(d.se, 0.5);
  EXPECT_EQ(d.n, 3);
}

TEST(PaperClaims, SaturationEachVerdict) {
  EXPECT_EQ(sc::judge_saturation(
                {curve("d = 1", 0.9, 0.1, 0.4, 0.02), curve("d = 2", 0.85, 0.2, 0.5, 0.02)})
                .verdict,
            "holds");
  // One curve never saturates: its last batch adds nearly its whole weight.
  EXPECT_EQ(sc::judge_saturation(
                {curve("d = 1", 0.9, 0.1, 0.4, 0.02), curve("d = 4", 1.0, 0.95, 0.97, 0.02)})
                .verdict,
            "contradicted");
  // Wide error bars: neither.
  EXPECT_EQ(sc::judge_saturation({curve("d = 1", 0.9, 0.3, 0.5, 0.2)}).verdict, "undecided");
  EXPECT_EQ(sc::judge_saturation({}).verdict, "undecided");
}

TEST(PaperClaims, BeadSizeEachVerdict) {
  const auto small = curve("d = 1", 0.9, 0.1, 0.40, 0.01, 1.0),
             large = curve("d = 4", 0.9, 0.2, 0.55, 0.01, 4.0);
  EXPECT_EQ(sc::judge_bead_size({small, large}).verdict, "holds");
  // Curves arrive in the order their cases finished: the claim still compares d = 4 with d = 1.
  const auto middle = curve("d = 2", 0.9, 0.1, 0.45, 0.01, 2.0);
  const sc::ClaimResult shuffled = sc::judge_bead_size({middle, large, small});
  EXPECT_EQ(shuffled.verdict, "holds");
  EXPECT_NE(shuffled.numbers.find("(d = 4 minus d = 1)"), std::string::npos) << shuffled.numbers;
  const auto large_lower = curve("d = 4", 0.9, 0.2, 0.30, 0.01, 4.0);
  EXPECT_EQ(sc::judge_bead_size({small, large_lower}).verdict, "contradicted");
  EXPECT_EQ(sc::judge_bead_size({large_lower, small}).verdict, "contradicted");
  const auto large_noisy = curve("d = 4", 0.9, 0.2, 0.45, 0.1, 4.0);
  EXPECT_EQ(sc::judge_bead_size({small, large_noisy}).verdict, "undecided");
  EXPECT_EQ(sc::judge_bead_size({small}).verdict, "undecided");
}

TEST(PaperClaims, WallFrictionEachVerdict) {
  const auto low = curve("mu_w = 0.2", 0.95, 0.5, 0.7, 0.02, 0.2),
             high = curve("mu_w = 1", 0.8, 0.05, 0.3, 0.02, 1.0);
  EXPECT_EQ(sc::judge_wall_friction({low, high}).verdict, "holds");
  EXPECT_EQ(sc::judge_wall_friction({high, low}).verdict, "holds");  // listed in any order
  // The opposite physics: the larger friction carries more.
  const auto low_less = curve("mu_w = 0.2", 0.95, 0.5, 0.3, 0.02, 0.2),
             high_more = curve("mu_w = 1", 0.8, 0.05, 0.7, 0.02, 1.0);
  EXPECT_EQ(sc::judge_wall_friction({low_less, high_more}).verdict, "contradicted");
  const auto low_noisy = curve("mu_w = 0.2", 0.95, 0.5, 0.35, 0.2, 0.2);
  EXPECT_EQ(sc::judge_wall_friction({low_noisy, high}).verdict, "undecided");
}

TEST(PaperClaims, JanssenByFrictionEachVerdict) {
  const std::vector<sc::ProfilePoint> as_paper{
      point(0.2, "breaks down"), point(0.4, "hydrostatic zone"), point(0.6, "Janssen holds"),
      point(0.8, "Janssen holds"), point(1.0, "Janssen holds")};
  EXPECT_EQ(sc::judge_janssen_by_friction(as_paper).verdict, "holds");
  auto opposite = as_paper;
  opposite[0].verdict = "Janssen holds";  // low friction fits Janssen
  EXPECT_EQ(sc::judge_janssen_by_friction(opposite).verdict, "contradicted");
  auto high_fails = as_paper;
  high_fails[4].verdict = "breaks down";
  EXPECT_EQ(sc::judge_janssen_by_friction(high_fails).verdict, "contradicted");
  // The low-friction points alone, as the paper says, decide nothing about the high ones.
  const std::vector<sc::ProfilePoint> low_only{as_paper[0], as_paper[1]};
  EXPECT_EQ(sc::judge_janssen_by_friction(low_only).verdict, "undecided");
  auto open = as_paper;
  open[3].verdict = "undecided";
  EXPECT_EQ(sc::judge_janssen_by_friction(open).verdict, "undecided");
}

TEST(PaperClaims, ZoneRemovedEachVerdict) {
  const double zone_min = 1.0;
  const std::vector<sc::ProfilePoint> zone{point(0.2, "", 1.5, 4), point(0.6, "", 2, 5),
                                           point(1, "", 1.2, 3)};
  const std::vector<sc::ProfilePoint> none{point(0.2, "", 0, 0.5), point(0.6, "", 0, 0.4),
                                           point(1, "", 0, 0.8)};
  const std::vector<sc::ProfilePoint> open{point(0.2, "", 0, 2), point(0.6, "", 0.5, 3),
                                           point(1, "", 0, 0.8)};
  EXPECT_EQ(sc::judge_zone_removed(zone, none, zone_min).verdict, "holds");
  EXPECT_EQ(sc::judge_zone_removed(none, none, zone_min).verdict,
            "contradicted");  // no zone poured
  EXPECT_EQ(sc::judge_zone_removed(zone, zone, zone_min).verdict, "contradicted");  // not removed
  EXPECT_EQ(sc::judge_zone_removed(open, none, zone_min).verdict, "undecided");
  EXPECT_EQ(sc::judge_zone_removed({}, {}, zone_min).verdict, "undecided");
}

TEST(PaperClaims, CoulombSharesEachVerdict) {
  const sc::SeedMean before = sm(0.1, 0.01);
  EXPECT_EQ(sc::judge_coulomb_shares(sm(0.3, 0.02), sm(0.01, 0.002), before, before).verdict,
            "holds");
  EXPECT_EQ(sc::judge_coulomb_shares(sm(-0.05, 0.01), sm(0.01, 0.002), before, before).verdict,
            "contradicted");
  EXPECT_EQ(sc::judge_coulomb_shares(sm(0.3, 0.02), sm(0.001, 0.01), before, before).verdict,
            "undecided");
  // One seed: no interval, never decisive.
  EXPECT_EQ(sc::judge_coulomb_shares(sm(0.3, 0, 1), sm(0.01, 0, 1), before, before).verdict,
            "undecided");
}

// Batch samples: at rest when the sample at the batch's step has its kinetic energy below the
// threshold; the peak ratio is the largest M_app/M_fill among the batches.
TEST(PaperClaims, BatchSamplesAtRestAndTheOvershoot) {
  const std::vector<std::int64_t> samples{100, 200, 300, 400, 500};
  const std::vector<double> ke{1e-2, 4e-6, 3e-3, 9e-6, 2e-6};
  // Batches sampled at steps 200 (at rest), 300 (moving), 500 (at rest); M_app/M_fill 0.9, 1.2, 0.6.
  const sc::BatchRest rest =
      sc::batch_rest({200, 300, 500}, {10, 20, 30}, {9, 24, 18}, samples, ke, 1e-5);
  EXPECT_EQ(rest.batches, 3u);
  EXPECT_EQ(rest.at_rest, 2u);
  EXPECT_DOUBLE_EQ(rest.peak_ratio, 1.2);
  // A lower threshold leaves only the quietest; a batch step without a sample is not at rest.
  EXPECT_EQ(sc::batch_rest({200, 300, 500}, {10, 20, 30}, {9, 24, 18}, samples, ke, 3e-6).at_rest,
            1u);
  EXPECT_EQ(sc::batch_rest({250, 300, 500}, {10, 20, 30}, {9, 24, 18}, samples, ke, 1e-5).at_rest,
            1u);
  // Without recorded steps (older run files) none is counted, but the peak still is.
  const sc::BatchRest old = sc::batch_rest({}, {10, 20}, {9, 8}, samples, ke, 1e-5);
  EXPECT_EQ(old.at_rest, 0u);
  EXPECT_EQ(old.batches, 2u);
  EXPECT_DOUBLE_EQ(old.peak_ratio, 0.9);
}

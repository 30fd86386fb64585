// Known answers for the verdict: synthetic seed ensembles made from the continuum models (CVODE)
// with seeded noise of the kind real packings show, a whole-profile factor per seed (its own
// packing density) and an independent scatter per slab, and a free surface that moves by a few
// hundredths of d from seed to seed. Each ensemble of n seeds is the first n of one 20-seed set,
// as a user adding seeds would get. Geometry of the default sweep: R = 3 d, a column 26 d tall in
// slabs of 1 d, the window from 2 d below the surface to 1 d above the floor, mu_w = 0.5.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "siloscope/compare/analysis.hpp"
#include "siloscope/compare/statistics.hpp"
#include "siloscope/continuum/janssen_model.hpp"

namespace sc = siloscope::compare;
namespace cn = siloscope::continuum;

namespace {

constexpr double kRadius = 3.0, kMuW = 0.5, kPhi = 0.6, kHeight = 26.0;
constexpr double kK = 0.8;                          // Janssen's k
constexpr double kL = kRadius / (2.0 * kMuW * kK);  // 3.75 d
const double kRho = kPhi * 6.0 / M_PI;
constexpr double kWindowTop = 2.0, kWindowBottom = 1.0;

// sigma_zz(h) of a column model with the case's R, rho, g = 1 and screening length l.
std::vector<double> column(const char* name, const std::vector<double>& h, double a = 0.0) {
  cn::ColumnOptions options;
  options.screening_length = true;
  auto model = cn::make_column_model(name, options);
  model->set("radius", kRadius);
  model->set("rho", kRho);
  model->set("g", 1.0);
  model->set("l", kL);
  if (a > 0.0) model->set("a", a);
  return model->sigma_zz(h);
}

// Relative departure from the model at depth h (0: the model itself).
using Shape = std::function<double(double)>;

struct Noise {
  double offset = 0.02;   // relative standard deviation of each seed's whole-profile factor
  double slab = 0.01;     // relative standard deviation of each slab
  double surface = 0.05;  // d, of each seed's free surface
};

// `seeds` seeds of the model (Janssen, or Vanel-Clement with zone a) times (1 + shape(h)), with
// the wall's sigma_rr = k_meas sigma_zz and tau_rz = f mu_w sigma_rr.
sc::Ensemble synthetic(std::size_t seeds, unsigned rng_seed, const Shape& shape, double a = 0.0,
                       Noise noise = {}, double f = 1.0, double k_measured = kK) {
  std::mt19937_64 random(rng_seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  sc::Ensemble e;
  e.sources = {"synthetic"};
  e.stage = "relax";
  e.radius = kRadius;
  e.mu_w = kMuW;
  e.mu_pp = 0.5;
  e.gravity = 1.0;
  e.diameter = 1.0;
  e.bead_mass = 1.0;
  for (int k = 0; k < 26; ++k) e.z.push_back(k + 0.5);
  e.phi.assign(e.z.size(), kPhi);
  e.phi_bulk = kPhi;
  e.rho = kRho;
  for (std::size_t s = 0; s < seeds; ++s) {
    const double surface = kHeight + noise.surface * unit(random);
    const double factor = 1.0 + noise.offset * unit(random);
    std::vector<double> h;
    for (double z : e.z) h.push_back(std::max(0.0, surface - z));
    const std::vector<double> model = column(a > 0.0 ? "vanel-clement" : "janssen", h, a);
    std::vector<double> zz, rr, tz;
    for (std::size_t k = 0; k < h.size(); ++k) {
      const double v = model[k] * (1.0 + shape(h[k])) * factor * (1.0 + noise.slab * unit(random));
      zz.push_back(v);
      rr.push_back(k_measured * v * (1.0 + noise.slab * unit(random)));
      tz.push_back(f * kMuW * rr.back() * (1.0 + noise.slab * unit(random)));
    }
    e.z_surface_seeds.push_back(surface);
    e.sigma_zz_seeds.push_back(zz);
    e.sigma_rr_seeds.push_back(rr);
    e.tau_rz_seeds.push_back(tz);
  }
  sc::reduce_seeds(e);
  return e;
}

sc::AnalysisOptions options(double tolerance = 0.05) {
  sc::AnalysisOptions o;
  o.window = {kWindowTop, kWindowBottom};
  o.verdict.tolerance = tolerance;
  o.verdict.resamples = 200;
  return o;
}

const Shape kNone = [](double) { return 0.0; };
// +10 % at mid-depth with the undershoot (-10 %) towards the top and the bottom of the window
// that the DEM profiles of a strongly screened column show (a peak, then a dip).
const Shape kOvershoot = [](double h) {
  const double top = kWindowTop, bottom = kHeight - kWindowBottom;
  return 0.10 * std::cos(2.0 * M_PI * ((h - top) / (bottom - top) - 0.5));
};
// A 3 % wave over the window (one period): a shape Janssen's l cannot follow.
const Shape kWave = [](double h) {
  const double top = kWindowTop, bottom = kHeight - kWindowBottom;
  return 0.03 * std::sqrt(2.0) * std::sin(2.0 * M_PI * (h - top) / (bottom - top));
};

const std::vector<std::size_t> kSeedCounts = {2, 3, 5, 10, 20};
constexpr unsigned kReplicas = 2;  // independent 20-seed sets per case

// The verdicts at 2, 3, 5, 10, 20 seeds of replica r.
std::vector<sc::CaseAnalysis> ladder(unsigned r, const Shape& shape, double tolerance,
                                     double a = 0.0) {
  std::vector<sc::CaseAnalysis> out;
  const sc::Ensemble all = synthetic(20, 1000 + r, shape, a);
  for (std::size_t n : kSeedCounts) {
    sc::Ensemble e = all;
    e.sigma_zz_seeds.resize(n);
    e.sigma_rr_seeds.resize(n);
    e.tau_rz_seeds.resize(n);
    e.z_surface_seeds.resize(n);
    sc::reduce_seeds(e);
    out.push_back(sc::analyze(e, options(tolerance)));
  }
  return out;
}

bool opposite(const std::string& a, const std::string& b) {
  return (a == "Janssen holds" && b == "breaks down") ||
         (a == "breaks down" && b == "Janssen holds");
}

void expect_no_flip(const std::vector<sc::CaseAnalysis>& rows) {
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = i + 1; j < rows.size(); ++j)
      EXPECT_FALSE(opposite(rows[i].verdict, rows[j].verdict))
          << kSeedCounts[i] << " seeds: " << rows[i].verdict << ", " << kSeedCounts[j]
          << " seeds: " << rows[j].verdict;
}

std::string describe(const sc::CaseAnalysis& c) {
  const sc::Assessment& s = c.assessment;
  return c.verdict + " at " + std::to_string(c.ensemble.seeds) + " seeds, deviation " +
         std::to_string(100 * s.deviation_rms.value) + "% [" +
         std::to_string(100 * s.deviation_rms.low) + ", " +
         std::to_string(100 * s.deviation_rms.high) + "], a " + std::to_string(s.zone_a.value) +
         " [" + std::to_string(s.zone_a.low) + ", " + std::to_string(s.zone_a.high) + "]; " +
         s.reason;
}

}  // namespace

TEST(KnownAnswer, TheConstructedDeviationsAreWhatTheTestsClaim) {
  // Without noise, one seed: the Janssen fit's own deviation is the shape's, less what l absorbs.
  const Noise none{0.0, 0.0, 0.0};
  const auto rms = [&](const Shape& shape, double a = 0.0) {
    return sc::analyze(synthetic(1, 1, shape, a, none), options()).assessment.deviation_rms.value;
  };
  EXPECT_LT(rms(kNone), 1e-4);
  EXPECT_GT(rms(kOvershoot), 0.06) << rms(kOvershoot);
  EXPECT_NEAR(rms(kWave), 0.03, 0.005);
  // Vanel-Clement with a = 8 d is itself recovered.
  const sc::CaseAnalysis vc = sc::analyze(synthetic(1, 1, kNone, 8.0, none), options());
  EXPECT_NEAR(vc.a, 8.0, 0.05);
  EXPECT_LT(vc.vanel_clement.goodness.rms_relative_deviation, 1e-3);
}

TEST(KnownAnswer, PureJanssenHoldsAtEverySeedCount) {
  for (unsigned r = 0; r < kReplicas; ++r) {
    const auto rows = ladder(r, kNone, 0.05);
    for (const sc::CaseAnalysis& c : rows) {
      EXPECT_EQ(c.verdict, "Janssen holds") << describe(c);
      EXPECT_GT(c.assessment.confidence, 0.5) << describe(c);
      EXPECT_EQ(c.assessment.resamples + c.assessment.failed_resamples, 200u);
    }
    expect_no_flip(rows);
  }
}

TEST(KnownAnswer, VanelClementZoneOfEightDiametersIsSeen) {
  for (unsigned r = 0; r < kReplicas; ++r)
    for (const sc::CaseAnalysis& c : ladder(r, kNone, 0.05, 8.0)) {
      EXPECT_EQ(c.verdict, "hydrostatic zone") << describe(c);
      // Each seed's whole-profile factor moves the hydrostatic slope rho g, which a fit with the
      // measured rho can only follow by moving a: a few tenths of d.
      EXPECT_NEAR(c.assessment.zone_a.value, 8.0, 1.0) << describe(c);
      EXPECT_GE(c.assessment.zone_a.low - kWindowTop, 1.0) << describe(c);
    }
}

TEST(KnownAnswer, TenPercentOvershootBreaksDownFromThreeSeeds) {
  for (unsigned r = 0; r < kReplicas; ++r) {
    const auto rows = ladder(r, kOvershoot, 0.05);
    EXPECT_NE(rows[0].verdict, "Janssen holds") << describe(rows[0]);
    for (std::size_t i = 1; i < rows.size(); ++i) {
      EXPECT_EQ(rows[i].verdict, "breaks down") << describe(rows[i]);
      EXPECT_TRUE(rows[i].assessment.residuals_structured) << describe(rows[i]);
    }
    expect_no_flip(rows);
  }
}

TEST(KnownAnswer, ThreePercentHoldsAtFiveAndBreaksDownAtOnePercent) {
  for (unsigned r = 0; r < kReplicas; ++r) {
    const auto loose = ladder(r, kWave, 0.05);
    for (const sc::CaseAnalysis& c : loose) EXPECT_EQ(c.verdict, "Janssen holds") << describe(c);
    const auto strict = ladder(r, kWave, 0.01);
    for (const sc::CaseAnalysis& c : strict) {
      EXPECT_NE(c.verdict, "Janssen holds") << describe(c);
      if (c.ensemble.seeds >= 5) {
        EXPECT_EQ(c.verdict, "breaks down") << describe(c);
      }
    }
    expect_no_flip(loose);
    expect_no_flip(strict);
  }
}

TEST(KnownAnswer, AnUndecidedCaseNamesTheSeedsThatWouldDecideIt) {
  // A deviation close to the tolerance: 3 % against 3.3 %, with two seeds.
  const sc::CaseAnalysis c = sc::analyze(synthetic(2, 7, kWave), options(0.033));
  ASSERT_EQ(c.verdict, "undecided") << describe(c);
  EXPECT_GT(c.assessment.seeds_to_decide, 2u);
  EXPECT_NE(c.assessment.reason.find("seeds would likely decide"), std::string::npos)
      << c.assessment.reason;
  EXPECT_FALSE(c.assessment.leaning.empty());
}

TEST(KnownAnswer, TheBootstrapIsReproducibleAndSeeded) {
  const sc::Ensemble e = synthetic(3, 11, kWave);
  sc::AnalysisOptions o = options();
  const sc::Assessment a = sc::analyze(e, o).assessment;
  const sc::Assessment b = sc::analyze(e, o).assessment;
  EXPECT_EQ(a.deviation_rms.low, b.deviation_rms.low);
  EXPECT_EQ(a.deviation_rms.high, b.deviation_rms.high);
  EXPECT_EQ(a.confidence, b.confidence);
  o.verdict.bootstrap_seed = 2;
  const sc::Assessment c = sc::analyze(e, o).assessment;
  EXPECT_NE(a.deviation_rms.high, c.deviation_rms.high);
}

TEST(KnownAnswer, OneSeedHasNoIntervalAndDecidesOnlyFarFromTheTolerance) {
  const sc::CaseAnalysis pure = sc::analyze(synthetic(1, 3, kNone), options());
  EXPECT_FALSE(pure.assessment.deviation_rms.has_interval());
  EXPECT_TRUE(std::isnan(pure.assessment.confidence));
  EXPECT_EQ(pure.verdict, "Janssen holds") << describe(pure);  // ~1-2 % <= 5 %/3
  EXPECT_NE(pure.assessment.reason.find("one seed"), std::string::npos) << pure.assessment.reason;
  // 3 % is within a factor 3 of 5 %: no verdict from one seed.
  const sc::CaseAnalysis wave = sc::analyze(synthetic(1, 3, kWave), options());
  EXPECT_EQ(wave.verdict, "undecided") << describe(wave);
  // 3 % against 0.5 %: six times the tolerance.
  EXPECT_EQ(sc::analyze(synthetic(1, 3, kWave), options(0.005)).verdict, "breaks down");
}

TEST(KnownAnswer, TheReasonNamesAPartlyMobilisedWall) {
  // f = 0.27: the wall carries 27 % of mu_w sigma_rr. The profile itself is Janssen's with
  // k = 0.8, so the fitted k is 0.8 / 1.1 of the measured 1.1.
  const sc::CaseAnalysis c = sc::analyze(synthetic(5, 5, kNone, 0.0, {}, 0.27, 1.1), options());
  EXPECT_NEAR(c.assessment.friction.value, 0.27, 0.01);
  EXPECT_LE(c.assessment.friction.low, 0.27);
  EXPECT_GE(c.assessment.friction.high, 0.27);
  EXPECT_NEAR(c.assessment.k_ratio.value, 0.8 / 1.1, 0.03);
  EXPECT_NE(c.assessment.reason.find("wall friction 27% mobilised"), std::string::npos)
      << c.assessment.reason;
  EXPECT_NE(c.assessment.reason.find("k_fit = 0.73 k_meas"), std::string::npos)
      << c.assessment.reason;
}

TEST(Statistics, LagOneAutocorrelation) {
  EXPECT_NEAR(sc::lag1_autocorrelation(std::vector<double>{1, -1, 1, -1, 1, -1}), -5.0 / 6.0,
              1e-12);
  const std::vector<double> trend = {-3, -2, -1, 0, 1, 2, 3};
  EXPECT_GT(sc::lag1_autocorrelation(trend), sc::lag1_threshold(trend.size()));
  EXPECT_TRUE(std::isnan(sc::lag1_autocorrelation(std::vector<double>{1, 2})));
}

TEST(Statistics, BootstrapIntervalReflectsAndWidens) {
  // Two seeds: s = sqrt(2), and the Student-t factor of 1 degree of freedom, whose quantile is
  // the Cauchy distribution's, tan(pi (p - 1/2)), over the normal one: at 90%, tan(0.45 pi) /
  // 1.6448536269514722 = 3.838. Resamples 1, 2, 3 around their mean 2, observed 2: no bias, the
  // plausible values 2 - sqrt(2) 3.838 (v - 2).
  const std::vector<double> v = {1.0, 2.0, 3.0};
  const double widen = std::sqrt(2.0) * std::tan(0.45 * M_PI) / 1.6448536269514722;
  const sc::BootstrapInterval b = sc::bootstrap_interval(2.0, v, 2, 0.9, true);
  EXPECT_DOUBLE_EQ(b.interval.value, 2.0);
  EXPECT_NEAR(b.plausible[0], 2.0 + widen, 1e-9);
  EXPECT_NEAR(b.plausible[2], 2.0 - widen, 1e-9);
  EXPECT_NEAR(b.interval.high, 2.0 + 0.9 * widen, 1e-9);  // type-7 quantile of 3 values at 0.95
  EXPECT_NEAR(b.interval.low, 2.0 - 0.9 * widen, 1e-9);
  // Ten seeds: t_9(0.95) = 1.8331129326536335, so the factor is sqrt(10/9) 1.8331 / 1.6449.
  const sc::BootstrapInterval ten = sc::bootstrap_interval(2.0, v, 10, 0.9, false);
  EXPECT_NEAR(ten.plausible[0], 2.0 + std::sqrt(10.0 / 9.0) * 1.8331129326536335 / 1.6448536269514722, 1e-9);
  // Resamples above the estimate by 1 on average: the estimate moves down by s^2 = 2.
  const std::vector<double> up = {2.0, 3.0, 4.0};
  EXPECT_NEAR(sc::bootstrap_interval(2.0, up, 2, 0.9, true).interval.value, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(sc::bootstrap_interval(2.0, up, 2, 0.9, false).interval.value, 2.0);
  EXPECT_THROW(sc::bootstrap_interval(2.0, v, 1, 0.9, true), std::invalid_argument);
}

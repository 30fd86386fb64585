// k models against hand-computed values (docs/physics.md, Continuum models), phi = atan(mu).
#include "siloscope/continuum/k_models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sc = siloscope::continuum;

// mu = 0.5: sin phi = 0.5 / sqrt(1.25) = 1/sqrt 5.
TEST(KModels, JakyAndRankineAtMuOneHalf) {
  const double s = 1.0 / std::sqrt(5.0);
  EXPECT_NEAR(sc::jaky_k(0.5), 0.5527864045, 1e-10);
  EXPECT_NEAR(sc::rankine_active_k(0.5), 0.3819660113, 1e-10);  // (sqrt5 - 1)/(sqrt5 + 1)
  EXPECT_NEAR(sc::rankine_passive_k(0.5), 2.6180339887, 1e-10);
  EXPECT_DOUBLE_EQ(sc::jaky_k(0.5), 1.0 - s);
  EXPECT_NEAR(sc::rankine_active_k(0.5) * sc::rankine_passive_k(0.5), 1.0, 1e-15);
}

// phi = 30 deg, mu_w = 0.2: sin^2 = 1/4, cos^2 = 3/4, root = sqrt(0.25 - 0.03) = sqrt(0.22);
// k = (1.25 - 2 sqrt 0.22) / (0.16 + 0.75) = 0.311916848 / 0.91 = 0.342765767.
TEST(KModels, WalkerAtThirtyDegreesAndMuWallPointTwo) {
  const double mu = std::tan(std::numbers::pi / 6.0);
  EXPECT_NEAR(sc::walker_k(mu, 0.2), 0.342765767, 1e-9);
  EXPECT_NEAR(sc::walker_k(mu, 0.2), (1.25 - 2.0 * std::sqrt(0.22)) / 0.91, 1e-14);
}

TEST(KModels, WalkerLimits) {
  // No wall friction: Walker reduces to Rankine active.
  EXPECT_NEAR(sc::walker_k(0.5, 0.0), sc::rankine_active_k(0.5), 1e-15);
  // At the edge mu_w = tan phi the root vanishes: k = (1 + sin^2)/(4 mu^2 + cos^2), no NaN.
  const double k_edge = sc::walker_k(0.5, 0.5);
  EXPECT_NEAR(k_edge, (1.0 + 0.2) / (1.0 + 0.8), 1e-15);
  EXPECT_TRUE(std::isfinite(k_edge));
}

TEST(KModels, WalkerOutsideItsDomainIsAnError) {
  try {
    sc::walker_k(0.3, 0.31);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mu_w"), std::string::npos) << e.what();
  }
}

TEST(KModels, NegativeOrNonFiniteFrictionIsAnError) {
  EXPECT_THROW(sc::jaky_k(-0.1), std::invalid_argument);
  EXPECT_THROW(sc::rankine_active_k(NAN), std::invalid_argument);
  EXPECT_THROW(sc::rankine_passive_k(INFINITY), std::invalid_argument);
  EXPECT_THROW(sc::walker_k(0.5, -0.1), std::invalid_argument);
}

TEST(KModels, NamesRoundTrip) {
  for (auto m : {sc::KModel::constant, sc::KModel::jaky, sc::KModel::rankine_active,
                 sc::KModel::rankine_passive, sc::KModel::walker})
    EXPECT_EQ(sc::parse_k_model(sc::to_string(m)), m);
  EXPECT_THROW(sc::parse_k_model("coulomb"), std::invalid_argument);
  EXPECT_EQ(sc::k_from_friction(sc::KModel::jaky, 0.5, 0.3), sc::jaky_k(0.5));
  EXPECT_THROW(sc::k_from_friction(sc::KModel::constant, 0.5, 0.3), std::invalid_argument);
}

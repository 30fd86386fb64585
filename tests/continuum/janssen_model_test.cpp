// The CVODE path of JanssenModel / VanelClementModel against the closed forms of docs/physics.md
// (Continuum models), over ten screening lengths, with rtol 1e-11, atol 1e-14:
//   Janssen        sigma = rho g l (1 - e^{-h/l}) + sigma_top e^{-h/l}
//   Vanel-Clement  sigma = rho g h (h < a), rho g (a + l (1 - e^{-(h-a)/l})) below
//   (and the overload reading, Janssen restarted at a from rho g a)
//   M_app          M_sat (1 - e^{-M_fill/M_sat}), M_sat = rho pi R^2 l; shifted by M_a = rho pi R^2 a
// and the limits mu_w -> 0, h -> infinity, a top load, the switch at h = a.
#include "siloscope/continuum/janssen_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "siloscope/continuum/closed_form.hpp"
#include "siloscope/continuum/errors.hpp"
#include "siloscope/continuum/grid.hpp"

namespace sc = siloscope::continuum;

namespace {

constexpr double kRelative = 1e-8;

sc::ColumnOptions tight(sc::ColumnOptions options = {}) {
  options.solver = {.rtol = 1e-11, .atol = 1e-14, .max_steps = 1000000};
  return options;
}

// R = 10, mu_w = 0.5, k = 0.8: l = 12.5; rho = 0.6.
template <class Model>
Model reference_model(sc::ColumnOptions options = tight()) {
  Model model(std::move(options));
  model.set("radius", 10.0);
  model.set("mu_w", 0.5);
  model.set("k", 0.8);
  model.set("rho", 0.6);
  return model;
}

double relative_error(double value, double exact) {
  return exact == 0.0 ? std::abs(value) : std::abs(value - exact) / std::abs(exact);
}

std::string describe(const sc::ProfileModel& m) {
  std::string s = m.name();
  for (const auto& p : m.parameters()) s += " " + p.name + "=" + std::to_string(p.value);
  return s;
}

}  // namespace

// Several screening lengths, from long (1000 d, nearly hydrostatic over 10 l) to short (0.5 d).
class JanssenClosedForm : public ::testing::TestWithParam<std::tuple<double, double, double>> {};

TEST_P(JanssenClosedForm, ReproducedToOneInTenToTheEightOverTenScreeningLengths) {
  const auto [mu_w, k, sigma_top] = GetParam();
  auto model = reference_model<sc::JanssenModel>();
  model.set("mu_w", mu_w);
  model.set("k", k);
  model.set("sigma_top", sigma_top);
  const double l = model.screening_length();
  EXPECT_DOUBLE_EQ(l, 10.0 / (2.0 * mu_w * k));
  const auto depths = sc::linear_grid(0.0, 10.0 * l, l / 40.0);
  const auto sigma = model.sigma_zz(depths);
  ASSERT_EQ(sigma.size(), depths.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < depths.size(); ++i)
    worst = std::max(worst, relative_error(sigma[i], sc::janssen_closed_form(depths[i], 0.6, 1.0, l,
                                                                             sigma_top)));
  EXPECT_LT(worst, kRelative) << describe(model);
}

INSTANTIATE_TEST_SUITE_P(ScreeningLengths, JanssenClosedForm,
                         ::testing::Values(std::tuple{0.5, 0.8, 0.0}, std::tuple{0.2, 0.4, 0.0},
                                           std::tuple{1.0, 1.0, 0.0}, std::tuple{5.0, 2.0, 0.0},
                                           std::tuple{0.005, 1.0, 0.0}, std::tuple{0.5, 0.8, 3.0}));

// Both couplings of the hydrostatic zone, each against its closed form, with and without a load.
TEST(VanelClement, ReproducesClosedFormsToOneInTenToTheEight) {
  for (auto zone : {sc::HydrostaticZone::unscreened, sc::HydrostaticZone::overload}) {
    for (double a : {0.0, 3.7, 20.0, 200.0}) {
      for (double sigma_top : {0.0, 4.0}) {
        sc::ColumnOptions options = tight();
        options.zone = zone;
        auto model = reference_model<sc::VanelClementModel>(options);
        model.set("a", a);
        model.set("sigma_top", sigma_top);
        const double l = model.screening_length();
        const auto depths = sc::linear_grid(0.0, a + 10.0 * l, 0.25);
        const auto sigma = model.sigma_zz(depths);
        double worst = 0.0;
        for (std::size_t i = 0; i < depths.size(); ++i) {
          const double exact =
              zone == sc::HydrostaticZone::unscreened
                  ? sc::vanel_clement_closed_form(depths[i], 0.6, 1.0, l, a, sigma_top)
                  : sc::vanel_clement_overload_closed_form(depths[i], 0.6, 1.0, l, a, sigma_top);
          worst = std::max(worst, relative_error(sigma[i], exact));
        }
        EXPECT_LT(worst, kRelative)
            << sc::to_string(zone) << " a = " << a << " sigma_top = " << sigma_top;
      }
    }
  }
}

TEST(VanelClement, PaperFormSaturatesAtRhoGTimesAPlusL) {
  auto model = reference_model<sc::VanelClementModel>();
  model.set("a", 5.0);
  const double l = model.screening_length();
  EXPECT_NEAR(model.sigma_zz(std::vector{5.0 + 40.0 * l})[0], 0.6 * (5.0 + l), 1e-9);
  sc::ColumnOptions options = tight();
  options.zone = sc::HydrostaticZone::overload;
  auto overload = reference_model<sc::VanelClementModel>(options);
  overload.set("a", 5.0);
  EXPECT_NEAR(overload.sigma_zz(std::vector{5.0 + 40.0 * l})[0], 0.6 * l, 1e-9);
}

TEST(ApparentMass, JanssenAndVanelClementMatchTheirClosedForms) {
  auto janssen = reference_model<sc::JanssenModel>();
  auto vc = reference_model<sc::VanelClementModel>();
  vc.set("a", 6.0);
  sc::ColumnOptions options = tight();
  options.zone = sc::HydrostaticZone::overload;
  auto vc_overload = reference_model<sc::VanelClementModel>(options);
  vc_overload.set("a", 6.0);
  const double area = std::numbers::pi * 100.0;
  const double m_sat = janssen.m_sat();
  EXPECT_DOUBLE_EQ(m_sat, 0.6 * area * 12.5);
  EXPECT_DOUBLE_EQ(vc.m_sat(), m_sat);
  EXPECT_NEAR(vc.m_zone(), 0.6 * area * 6.0, 1e-12 * vc.m_zone());
  const auto m_fill = sc::linear_grid(0.0, 10.0 * m_sat + vc.m_zone(), m_sat / 20.0);
  const auto mj = janssen.m_app(m_fill);
  const auto mv = vc.m_app(m_fill);
  const auto mo = vc_overload.m_app(m_fill);
  double worst_j = 0.0, worst_v = 0.0, worst_o = 0.0;
  for (std::size_t i = 0; i < m_fill.size(); ++i) {
    const double m = m_fill[i];
    worst_j = std::max(worst_j, relative_error(mj[i], sc::janssen_apparent_mass(m, m_sat)));
    worst_v = std::max(
        worst_v, relative_error(mv[i], sc::vanel_clement_apparent_mass(m, m_sat, vc.m_zone())));
    worst_o = std::max(worst_o, relative_error(mo[i], sc::vanel_clement_overload_apparent_mass(
                                                          m, m_sat, vc.m_zone())));
  }
  EXPECT_LT(worst_j, kRelative);
  EXPECT_LT(worst_v, kRelative);
  EXPECT_LT(worst_o, kRelative);
  // Claim 1 of the paper in model form: linear (hydrostatic) at small fill, then saturating.
  EXPECT_NEAR(mv[1], m_fill[1], 1e-9 * m_fill[1]);
  EXPECT_NEAR(mj.back(), m_sat, 1e-4 * m_sat);
  EXPECT_NEAR(mv.back(), vc.m_zone() + m_sat, 1e-4 * m_sat);
  // A top load adds M_top e^{-M_fill/M_sat} = (pi R^2 sigma_top / g) e^{-M_fill/M_sat}.
  janssen.set("sigma_top", 2.0);
  const double m = 0.7 * m_sat;
  EXPECT_NEAR(janssen.m_app(std::vector{m})[0], sc::janssen_apparent_mass(m, m_sat, area * 2.0),
              1e-8 * m);
}

TEST(Limits, NoWallFrictionIsHydrostatic) {
  auto model = reference_model<sc::JanssenModel>();
  model.set("mu_w", 0.0);
  EXPECT_TRUE(std::isinf(model.screening_length()));
  EXPECT_TRUE(std::isinf(model.m_sat()));
  const auto depths = sc::linear_grid(0.0, 500.0, 2.5);
  const auto sigma = model.sigma_zz(depths);
  for (std::size_t i = 1; i < depths.size(); ++i)
    EXPECT_NEAR(sigma[i] / (0.6 * depths[i]), 1.0, 1e-10) << "h = " << depths[i];
  // mu_w -> 0 continuously: the deviation from rho g h is about h / (2 l).
  model.set("mu_w", 1e-7);
  const double h = 500.0, l = model.screening_length();
  EXPECT_NEAR(model.sigma_zz(std::vector{h})[0] / (0.6 * h), 1.0, 1.01 * h / (2.0 * l));
  model.set("f", 0.0);  // no mobilisation: hydrostatic again
  EXPECT_NEAR(model.sigma_zz(std::vector{h})[0] / (0.6 * h), 1.0, 1e-10);
}

TEST(Limits, LargeDepthSaturatesAtRhoGL) {
  auto model = reference_model<sc::JanssenModel>();
  model.set("g", 2.0);  // g is a parameter, not a hidden 1
  const double l = model.screening_length();
  const auto sigma = model.sigma_zz(std::vector{30.0 * l, 60.0 * l});
  EXPECT_NEAR(sigma[0] / (0.6 * 2.0 * l), 1.0, 1e-9);
  EXPECT_NEAR(sigma[1] / (0.6 * 2.0 * l), 1.0, 1e-9);
}

TEST(Limits, TopLoadDecaysExponentiallyOnTopOfTheLoadFreeSolution) {
  auto loaded = reference_model<sc::JanssenModel>();
  auto free_surface = loaded;
  const double sigma_top = 50.0;
  loaded.set("sigma_top", sigma_top);
  const double l = loaded.screening_length();
  const auto depths = sc::linear_grid(0.0, 10.0 * l, l / 10.0);
  const auto with_load = loaded.sigma_zz(depths);
  const auto without = free_surface.sigma_zz(depths);
  EXPECT_EQ(with_load[0], sigma_top);
  for (std::size_t i = 0; i < depths.size(); ++i)
    EXPECT_NEAR(with_load[i] - without[i], sigma_top * std::exp(-depths[i] / l), 1e-9 * sigma_top)
        << "h = " << depths[i];
}

// The switch sits between grid points; depths straddle it at 1e-6 and 1e-3, unsorted.
TEST(HydrostaticZone, SwitchAtAIsExactAndContinuous) {
  const double a = 7.3, rho_g = 0.6;
  const std::vector<double> depths{a + 1e-6, a, a - 1e-6, a - 1e-3, a + 1e-3};
  for (auto zone : {sc::HydrostaticZone::unscreened, sc::HydrostaticZone::overload}) {
    sc::ColumnOptions options = tight();
    options.zone = zone;
    auto model = reference_model<sc::VanelClementModel>(options);
    model.set("a", a);
    const double l = model.screening_length();
    const auto sigma = model.sigma_zz(depths);
    // At the switch the solution is the hydrostatic rho g a, to solver tolerance.
    EXPECT_NEAR(sigma[1] / (rho_g * a), 1.0, 1e-11) << sc::to_string(zone);
    for (std::size_t i = 0; i < depths.size(); ++i) {
      const double exact = zone == sc::HydrostaticZone::unscreened
                               ? sc::vanel_clement_closed_form(depths[i], 0.6, 1.0, l, a)
                               : sc::vanel_clement_overload_closed_form(depths[i], 0.6, 1.0, l, a);
      EXPECT_LT(relative_error(sigma[i], exact), 1e-10)
          << sc::to_string(zone) << " h = " << depths[i];
    }
    // No jump across a. Slope rho g above; below it rho g for paper eq. 2 (only the curvature
    // changes) and rho g (1 - a/l) for the overload reading (a kink). A switch smeared over a
    // solver step would show in these one-sided differences.
    const double slope_below =
        zone == sc::HydrostaticZone::unscreened ? rho_g : rho_g * (1.0 - a / l);
    EXPECT_NEAR((sigma[0] - sigma[1]) / 1e-6, slope_below, 1e-4);
    EXPECT_NEAR((sigma[1] - sigma[2]) / 1e-6, rho_g, 1e-4);
    EXPECT_NEAR((sigma[1] - sigma[3]) / 1e-3, rho_g, 1e-7);
    EXPECT_NEAR((sigma[4] - sigma[1]) / 1e-3, slope_below, 1e-4);
  }
}

TEST(HydrostaticZone, ZoneDeeperThanRequestedDepthsIsPurelyHydrostatic) {
  auto model = reference_model<sc::VanelClementModel>();
  model.set("a", 100.0);
  const auto sigma = model.sigma_zz(std::vector{10.0, 50.0, 100.0});
  EXPECT_NEAR(sigma[0], 6.0, 1e-12);
  EXPECT_NEAR(sigma[1], 30.0, 1e-12);
  EXPECT_NEAR(sigma[2], 60.0, 1e-12);
}

TEST(JanssenModel, DepthOrderDoesNotMatter) {
  const auto model = reference_model<sc::JanssenModel>();
  const std::vector<double> sorted{0.0, 1.0, 5.0, 5.0, 20.0};
  const std::vector<double> shuffled{20.0, 5.0, 0.0, 1.0, 5.0};
  const auto a = model.sigma_zz(sorted);
  const auto b = model.sigma_zz(shuffled);
  EXPECT_NEAR(a[4], b[0], 1e-12);
  EXPECT_NEAR(a[2], b[1], 1e-12);
  EXPECT_EQ(b[2], 0.0);
  EXPECT_NEAR(a[1], b[3], 1e-12);
  EXPECT_TRUE(model.sigma_zz(std::vector<double>{}).empty());
}

TEST(JanssenModel, ScreeningLengthFormEqualsThePhysicalForm) {
  const auto physical = reference_model<sc::JanssenModel>();
  sc::ColumnOptions options = tight();
  options.screening_length = true;
  sc::JanssenModel by_l(options);
  by_l.set("l", 12.5);
  by_l.set("rho", 0.6);
  EXPECT_FALSE(by_l.has("mu_w"));
  const auto depths = sc::linear_grid(0.0, 100.0, 5.0);
  const auto a = physical.sigma_zz(depths), b = by_l.sigma_zz(depths);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12 * (1.0 + a[i]));
}

TEST(JanssenModel, KFromFrictionUsesTheMobilisedWallFriction) {
  sc::ColumnOptions options = tight();
  options.k_model = sc::KModel::jaky;
  sc::JanssenModel jaky(options);
  jaky.set("mu", 0.5);
  jaky.set("mu_w", 0.5);
  jaky.set("radius", 10.0);
  EXPECT_FALSE(jaky.has("k"));
  EXPECT_NEAR(jaky.k(), 0.5527864045, 1e-10);
  EXPECT_NEAR(jaky.screening_length(), 10.0 / (2.0 * 0.5 * 0.5527864045), 1e-8);

  options.k_model = sc::KModel::walker;
  sc::JanssenModel walker(options);
  walker.set("mu", std::tan(std::numbers::pi / 6.0));
  walker.set("mu_w", 0.4);
  walker.set("f", 0.5);  // mu_eff = 0.2: the phi = 30 deg, mu_w = 0.2 value
  EXPECT_NEAR(walker.k(), 0.342765767, 1e-9);
  EXPECT_NEAR(walker.screening_length(), 10.0 / (2.0 * 0.2 * 0.342765767), 1e-6);
}

TEST(BadParameters, AreClearErrorsNamingTheParameter) {
  auto model = reference_model<sc::JanssenModel>();
  auto expect_message = [](auto&& action, const std::string& needle) {
    try {
      action();
      ADD_FAILURE() << "expected std::invalid_argument mentioning '" << needle << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_message([&] { model.set("radius", -1.0); }, "radius");
  expect_message([&] { model.set("f", 1.5); }, "f = 1.5");
  expect_message([&] { model.set("f", -0.1); }, "[0, 1]");
  expect_message([&] { model.set("mu_w", NAN); }, "mu_w");
  expect_message([&] { model.set("a", 1.0); }, "no parameter 'a'");
  auto zero_radius = model;
  zero_radius.set("radius", 0.0);
  expect_message([&] { zero_radius.sigma_zz(std::vector{1.0}); }, "radius");
  expect_message([&] { model.sigma_zz(std::vector{1.0, -2.0}); }, "depth[1]");
  expect_message([&] { model.sigma_zz(std::vector<double>{NAN}); }, "depth[0]");
  expect_message([&] { model.m_app(std::vector{-5.0}); }, "m_fill[0]");
  expect_message([] { sc::linear_grid(0.0, 0.0, 0.5); }, "empty range");

  sc::ColumnOptions options = tight();
  options.k_model = sc::KModel::walker;
  sc::JanssenModel walker(options);
  walker.set("mu", 0.3);
  walker.set("mu_w", 0.5);
  expect_message([&] { walker.sigma_zz(std::vector{1.0}); }, "Walker");
  expect_message([&] { walker.validate(); }, "mu_w");

  options.screening_length = true;
  expect_message([&] { sc::JanssenModel{options}; }, "k_model");
  expect_message([] { sc::make_column_model("coulomb"); }, "janssen or vanel-clement");
}

TEST(SolverFailure, IsASolverErrorNotAWrongAnswer) {
  sc::ColumnOptions options;
  options.solver = {.rtol = 1e-12, .atol = 1e-16, .max_steps = 5};
  auto model = reference_model<sc::JanssenModel>(options);
  EXPECT_THROW(model.sigma_zz(std::vector{100.0}), sc::SolverError);
}

// Janssen and Vanel-Clement column models: sigma_zz(h) and M_app(M_fill) integrated by CVODE.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "siloscope/continuum/density_profile.hpp"
#include "siloscope/continuum/k_models.hpp"
#include "siloscope/continuum/ode_solver.hpp"
#include "siloscope/continuum/profile_model.hpp"

namespace siloscope::continuum {

// How the hydrostatic zone of Vanel-Clement (depth a) couples to the Janssen column below it.
enum class HydrostaticZone {
  // Paper eq. 2 / docs/physics.md: below a, d sigma/dh = rho g - (sigma - w_a) / l with w_a the zone's
  // weight g integral_0^a rho dh: only the stress added below a (and a top load) is screened.
  unscreened,
  // The Janssen equation restarted at a from sigma(a): the zone acts as a top load.
  overload,
};

std::string_view to_string(HydrostaticZone zone);               // "unscreened", "overload"
HydrostaticZone parse_hydrostatic_zone(std::string_view name);  // throws for another name

// Which parameters a column model has; fixed when the model is made.
struct ColumnOptions {
  // constant: parameter "k"; otherwise parameter "mu" and k = k_from_friction(model, mu, f mu_w).
  KModel k_model = KModel::constant;
  // true: the wall term is given by the screening length "l" = R / (2 f mu_w k) itself instead of
  // "mu_w", "f", "k"/"mu" (these enter only through l, so a fit can determine only l).
  bool screening_length = false;
  // Measured rho(h) in place of the constant parameter "rho".
  std::optional<DensityProfile> density;
  // Vanel-Clement only; the default reproduces paper eq. 2.
  HydrostaticZone zone = HydrostaticZone::unscreened;
  SolverOptions solver;
};

// Parameters (units): radius R (d), mu_w (1), f (1, mobilisation, mu_eff = f mu_w),
// k (1) or mu (1), or l (d) instead of those; rho (m/d^3, unless a profile is given), g (g),
// sigma_top (m g/d^2, load on the free surface). Walker's k uses the mobilised mu_eff = f mu_w:
// his Mohr-circle construction takes the shear-to-normal stress ratio actually at the wall.
class JanssenModel : public ProfileModel {
 public:
  explicit JanssenModel(ColumnOptions options = {});

  std::string name() const override { return "janssen"; }
  std::unique_ptr<ProfileModel> clone() const override;
  void validate() const override;

  std::vector<double> sigma_zz(std::span<const double> depths) const override;
  // m_app = pi R^2 sigma_zz(H) / g, H the depth holding m_fill: the floor carries the top load too.
  std::vector<double> m_app(std::span<const double> m_fill) const override;
  // M_sat = rho pi R^2 l (infinity without wall friction); needs a constant density. The
  // large-fill limit of m_app is M_sat, or M_a + M_sat for Vanel-Clement as paper eq. 2
  // (M_a = VanelClementModel::m_zone()).
  double m_sat() const override;

  // The stress ratio in use and the screening length l = R / (2 f mu_w k) (infinity if zero).
  double k() const;
  double screening_length() const;
  const ColumnOptions& options() const { return options_; }

 protected:
  JanssenModel(ColumnOptions options, std::vector<Parameter> extra);
  // Depth of the hydrostatic zone (no wall friction above it): 0 for Janssen.
  virtual double hydrostatic_depth() const { return 0.0; }

 private:
  double density(double h) const;
  double depth_holding(double m_fill) const;

  ColumnOptions options_;
};

// Vanel-Clement (paper eq. 2): hydrostatic above depth "a" (d), Janssen-screened below, coupled as
// ColumnOptions::zone says; the switch is located exactly by integrating in two pieces with a
// CVODE stop time at h = a.
class VanelClementModel : public JanssenModel {
 public:
  explicit VanelClementModel(ColumnOptions options = {});

  std::string name() const override { return "vanel-clement"; }
  std::unique_ptr<ProfileModel> clone() const override;
  // M_a = pi R^2 integral_0^a rho dh, the mass of the hydrostatic zone: m_app = m_fill below it.
  double m_zone() const;

 protected:
  double hydrostatic_depth() const override { return get("a"); }
};

// "janssen" or "vanel-clement"; throws std::invalid_argument for another name.
std::unique_ptr<JanssenModel> make_column_model(std::string_view name, ColumnOptions options = {});

}  // namespace siloscope::continuum

// One sweep point compared with the continuum: Janssen and Vanel-Clement fitted, the k(mu)
// models scored as predictions, the apparent-mass curve fitted, and the verdict.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "siloscope/compare/ensemble.hpp"
#include "siloscope/compare/fit.hpp"

namespace siloscope::compare {

// The fitted depth range relative to the column, in bead diameters of the case: the top
// `exclude_top` below the free surface (surface roughness) and the bottom `exclude_bottom` above
// the floor (floor layering) are left out.
struct WindowOptions {
  double exclude_top = 2.0;
  double exclude_bottom = 1.0;
};

// The verdict rule (docs/physics.md, Verdict). The effect size decides: the Janssen fit's RMS
// relative deviation over the window, with an interval from a bootstrap over seeds, against
// `tolerance`. chi2/dof and AIC are reported and named in the reason, never decisive alone.
struct VerdictRule {
  double tolerance = 0.05;  // largest RMS relative deviation at which Janssen "holds"
  // A hydrostatic zone is seen when the lower bound of a reaches this many bead diameters below
  // the top of the window and Vanel-Clement's deviation is within the tolerance.
  double zone_min_depth = 1.0;
  std::size_t resamples = 250;       // bootstrap resamples over seeds (>= 200 in the CLI)
  std::uint64_t bootstrap_seed = 1;  // GSL mt19937 seed: the same table every time
  double confidence = 0.90;          // two-sided interval: each bound one-sided 95 %
  // One seed, no interval: holds at RMS <= tolerance / one_seed_factor, breaks down at RMS >=
  // tolerance * one_seed_factor, else undecided.
  double one_seed_factor = 3.0;
  // Reported, not decisive: a chi2/dof above chi2_max is named in the reason (the misfit exceeds
  // the seeds' errors); a Vanel-Clement AIC gain above delta_aic is named in the reason.
  double chi2_max = 3.0;
  double delta_aic = 10.0;
};

// The verdict and what it rests on (docs/physics.md, Verdict). Deviations are fractions (0.05 =
// 5 %), a in own length units, f and the k ratio dimensionless.
struct Assessment {
  std::string verdict;       // "Janssen holds", "hydrostatic zone", "breaks down", "undecided"
  std::string leaning;       // for "undecided": the verdict most resamples give
  double confidence = std::numeric_limits<double>::quiet_NaN();  // share of resamples agreeing
  std::size_t resamples = 0;        // resamples used (0 with one seed)
  std::size_t failed_resamples = 0; // resamples whose refit failed (left out)
  std::size_t seeds_to_decide = 0;  // for "undecided" with >= 2 seeds: seeds likely to decide
  Interval deviation_rms;    // Janssen, bias-corrected for the seeds' noise (>= 2 seeds)
  Interval deviation_max;    // Janssen's largest |relative deviation|, percentile interval
  Interval vc_deviation_rms; // Vanel-Clement, as deviation_rms
  Interval zone_a;           // Vanel-Clement's a
  Interval friction;         // f = median |tau_rz| / (mu_w sigma_rr) at the wall
  Interval k_ratio;          // k_fit / k_meas
  double residual_lag1 = std::numeric_limits<double>::quiet_NaN();  // Janssen's, normalised
  bool residuals_structured = false;
  std::string reason;        // the mechanism, in words
  double tolerance = 0.05;   // the rule's, for figures
};

struct AnalysisOptions {
  WindowOptions window;
  VerdictRule verdict;
  bool free_rho = false;          // fit rho in Janssen as well (default: the measured bulk rho)
  // Use the measured rho(h) = phi(h) 6/pi m/d^3 (the mean phi profile) instead of the constant
  // bulk rho in every model: the loose top layer then weighs what it weighs.
  bool density_profile = false;
  double se_floor_fraction = 0.01;  // standard errors below this fraction of |sigma| are raised
};

struct Prediction {
  std::string model;  // "jaky", "rankine-active", "walker"
  bool defined = false;
  std::string note;   // why not defined (Walker needs mu_w <= mu)
  double k = 0.0;
  double l = 0.0;     // R / (2 mu_w k)
  FitResult score;    // p = 0
};

struct CaseAnalysis {
  Ensemble ensemble;
  DepthWindow window;   // in depth h (own units)
  ProfileData data;     // the full profile, h >= 0
  FitResult janssen;        // free l (and rho with free_rho)
  FitResult vanel_clement;  // free a and l
  std::vector<Prediction> predictions;
  // Janssen M_app(M_fill), free l: fitted to the batch-filling curve when the runs have one (at
  // least 3 batches), else to the column profile's own curve over the same window.
  std::optional<FitResult> apparent_mass;
  std::string apparent_mass_source;  // "batch filling", "column profile" or empty
  // Derived, in own units: l, a with 1-sigma errors, k = R / (2 mu_w l) from Janssen.
  double l = 0.0, l_error = 0.0, k = 0.0, k_error = 0.0, a = 0.0, a_error = 0.0;
  double l_vc = 0.0, l_vc_error = 0.0;
  double delta_aic = 0.0;           // AIC(Janssen) - AIC(Vanel-Clement)
  double k_measured = 0.0;          // median sigma_rr / sigma_zz at the wall over the window
  // Median over the window of dem's mean |F_t|/(mu_w |F_n|) of the wall contacts (or, for run
  // files without it, of |tau_rz| / (mu_w sigma_rr)): 1 when the wall friction is fully mobilised.
  double wall_mobilisation = 0.0;
  // Median over the window of |tau_rz| / (mu_w sigma_rr) at the wall: the mobilised fraction f of
  // Janssen's wall term (f = 1 is his assumption). The momentum balance makes the fitted
  // k = R/(2 mu_w l) close to f k_measured.
  double wall_friction_ratio = 0.0;
  Assessment assessment;
  std::string verdict;         // assessment.verdict
  std::string verdict_reason;  // assessment.reason
  // Model curves on a fine depth grid from the surface to the floor (own units), for plots:
  // curve_names[i] ("janssen", "vanel-clement", then the defined predictions) at curve_h.
  std::vector<double> curve_h;
  std::vector<std::string> curve_names;
  std::vector<std::vector<double>> curves;
  // The fitted Janssen M_app at curve_m_fill (empty without an apparent-mass fit).
  std::vector<double> curve_m_fill, curve_m_app;
};

// Throws std::invalid_argument when the window holds too few points for a model (naming the
// window options to change) or the profile is unusable.
CaseAnalysis analyze(const Ensemble& ensemble, const AnalysisOptions& options);

}  // namespace siloscope::compare

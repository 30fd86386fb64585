// The verdict of one sweep point (docs/physics.md, Verdict) and the pieces of analysis.cpp it
// shares: private to compare's sources.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "siloscope/compare/analysis.hpp"
#include "siloscope/continuum/janssen_model.hpp"

namespace siloscope::compare::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const FittedParameter& parameter(const FitResult& r, const std::string& name);
std::string number(double v, int precision = 3);

// Median over the window's slabs of |tau_rz| / (mu_w sigma_rr) (f) and sigma_rr / sigma_zz
// (k_meas) at the wall, from the given mean profiles.
struct WallRatios {
  double friction = kNaN, k_measured = kNaN;
};
WallRatios wall_ratios(const Ensemble& e, const DepthWindow& window, const std::vector<double>& zz,
                       const std::vector<double>& rr, const std::vector<double>& tz);

// The effect-size verdict: with >= 2 seeds, `rule.resamples` bootstrap resamples of the seeds
// (GSL mt19937, seeded), each averaged and refitted (Janssen and Vanel-Clement, the full fit's
// weights, started from its values); with one seed the fit's own deviation against the widened
// one-seed thresholds. Sets c.assessment.
void assess(CaseAnalysis& c, const Ensemble& e, const continuum::JanssenModel& janssen,
            const continuum::JanssenModel& vc, const VerdictRule& rule);

}  // namespace siloscope::compare::detail

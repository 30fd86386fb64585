// Goodness of fit of a prediction against a profile: chi2, relative deviations, AIC and BIC.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

namespace siloscope::compare {

// stderr: residuals weighted by the data's standard errors, chi2 is a true chi-square.
// residual_scaled: no errors given; unit weights, chi2 is the residual sum of squares and
// parameter uncertainties are scaled by chi2/dof (the noise level estimated from the scatter).
enum class Weights { stderr_given, residual_scaled };
std::string_view to_string(Weights weights);  // "stderr", "residual-scaled"

struct GoodnessOfFit {
  std::size_t points = 0;           // n, inside the window
  std::size_t free_parameters = 0;  // p
  std::size_t dof = 0;              // n - p
  double chi2 = 0.0;                // sum of ((model - data) / sigma)^2, sigma = 1 if not given
  double chi2_per_dof = 0.0;        // chi2 / dof (NaN when dof = 0)
  // (model - data) / |data| over the points with data != 0 (relative_points of them): the
  // surface point sigma_zz = 0 has no relative deviation.
  std::size_t relative_points = 0;
  double rms_relative_deviation = 0.0;
  double max_relative_deviation = 0.0;  // largest |(model - data) / data|
  // Gaussian likelihood, maximised: with standard errors s_i,
  //   -2 ln L = chi2 + sum ln(2 pi s_i^2),            k = p;
  // without them, the common variance is estimated as RSS / n,
  //   -2 ln L = n (ln(2 pi RSS / n) + 1),             k = p + 1 (the variance is fitted too).
  // AIC = -2 ln L + 2 k, BIC = -2 ln L + k ln n. Comparable between models on the same data and
  // weights only.
  double log_likelihood = 0.0;  // ln L
  double aic = 0.0;
  double bic = 0.0;
};

// data, model and sigma (empty, or one per point) of equal length n >= 1; p free parameters.
// Throws std::invalid_argument for mismatched lengths or n = 0.
GoodnessOfFit goodness_of_fit(std::span<const double> data, std::span<const double> model,
                              std::span<const double> sigma, std::size_t free_parameters);

// Lag-1 autocorrelation of a residual sequence in depth order, r1 = sum (x_i - m)(x_{i+1} - m) /
// sum (x_i - m)^2 (m the mean): near 0 (about -1/n) for independent residuals, towards 1 when the
// model misses the profile's shape. NaN for fewer than 3 values or no scatter.
double lag1_autocorrelation(std::span<const double> residuals);

// Above this r1 the residuals count as structured: the one-sided 5 % point of r1 for n
// independent residuals, -1/n + 1.645 / sqrt(n).
double lag1_threshold(std::size_t n);

// A point estimate with an interval: value (NaN when unknown), low and high (NaN without an
// interval, e.g. from one seed).
struct Interval {
  double value = std::numeric_limits<double>::quiet_NaN();
  double low = std::numeric_limits<double>::quiet_NaN();
  double high = std::numeric_limits<double>::quiet_NaN();
  bool has_interval() const { return low == low && high == high; }
};

// The bootstrap over seeds turned into an interval (docs/physics.md, Verdict). observed: the
// estimate from all n seeds; resampled: the same estimate from each resample. The spread of the
// resamples is widened by s = sqrt(n / (n - 1)) (a bootstrap over n seeds underestimates the
// variance by (n - 1) / n); with bias_correct the estimate is moved by s^2 (mean - observed),
// the bias the resamples show. plausible[b] = corrected - s t (resampled[b] - mean) are the values
// the truth may have (the basic bootstrap's reflection), with t = t_{n-1} / z, the Student-t
// quantile of n - 1 degrees of freedom over the normal one at (1 + confidence) / 2: a mean of
// few seeds is uncertain by more than their scatter shows (t = 3.84 at 2 seeds, 1.78 at 3, 1.30
// at 5, 1.11 at 10, for 90%). The interval is their (1 -/+ confidence) / 2 quantiles. Throws
// std::invalid_argument for n < 2 or no resample.
struct BootstrapInterval {
  Interval interval;
  std::vector<double> plausible;
};
BootstrapInterval bootstrap_interval(double observed, std::span<const double> resampled,
                                     std::size_t n, double confidence, bool bias_correct);

}  // namespace siloscope::compare

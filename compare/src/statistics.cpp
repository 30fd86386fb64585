// chi2, relative deviations and Gaussian-likelihood AIC/BIC (formulas in statistics.hpp).
#include "siloscope/compare/statistics.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace siloscope::compare {

std::string_view to_string(Weights weights) {
  return weights == Weights::stderr_given ? "stderr" : "residual-scaled";
}

GoodnessOfFit goodness_of_fit(std::span<const double> data, std::span<const double> model,
                              std::span<const double> sigma, std::size_t free_parameters) {
  const std::size_t n = data.size();
  if (n == 0) throw std::invalid_argument("goodness_of_fit needs at least one point");
  if (model.size() != n || (!sigma.empty() && sigma.size() != n))
    throw std::invalid_argument("goodness_of_fit: data, model and sigma differ in length (" +
                                std::to_string(n) + ", " + std::to_string(model.size()) + ", " +
                                std::to_string(sigma.size()) + ")");
  GoodnessOfFit g;
  g.points = n;
  g.free_parameters = free_parameters;
  g.dof = n > free_parameters ? n - free_parameters : 0;
  double log_variances = 0.0;  // sum ln(2 pi s_i^2)
  double relative_squares = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = sigma.empty() ? 1.0 : sigma[i];
    const double r = (model[i] - data[i]) / s;
    g.chi2 += r * r;
    log_variances += std::log(2.0 * std::numbers::pi * s * s);
    if (data[i] != 0.0) {
      const double relative = (model[i] - data[i]) / std::abs(data[i]);
      relative_squares += relative * relative;
      g.max_relative_deviation = std::max(g.max_relative_deviation, std::abs(relative));
      ++g.relative_points;
    }
  }
  g.chi2_per_dof =
      g.dof > 0 ? g.chi2 / static_cast<double>(g.dof) : std::numeric_limits<double>::quiet_NaN();
  g.rms_relative_deviation =
      g.relative_points > 0 ? std::sqrt(relative_squares / static_cast<double>(g.relative_points))
                            : std::numeric_limits<double>::quiet_NaN();
  const double nd = static_cast<double>(n);
  double minus_two_log_l = 0.0;
  double k = static_cast<double>(free_parameters);
  if (!sigma.empty()) {
    minus_two_log_l = g.chi2 + log_variances;
  } else {
    minus_two_log_l = nd * (std::log(2.0 * std::numbers::pi * g.chi2 / nd) + 1.0);
    k += 1.0;  // the noise variance is estimated from the same residuals
  }
  g.log_likelihood = -0.5 * minus_two_log_l;
  g.aic = minus_two_log_l + 2.0 * k;
  g.bic = minus_two_log_l + k * std::log(nd);
  return g;
}

double lag1_autocorrelation(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0.0;
  for (double v : x) mean += v / static_cast<double>(n);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    den += (x[i] - mean) * (x[i] - mean);
    if (i + 1 < n) num += (x[i] - mean) * (x[i + 1] - mean);
  }
  return den > 0.0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

double lag1_threshold(std::size_t n) {
  const double nd = static_cast<double>(std::max<std::size_t>(n, 1));
  return -1.0 / nd + 1.645 / std::sqrt(nd);
}

BootstrapInterval bootstrap_interval(double observed, std::span<const double> resampled,
                                     std::size_t n, double confidence, bool bias_correct) {
  if (n < 2) throw std::invalid_argument("bootstrap_interval needs at least 2 seeds");
  if (resampled.empty()) throw std::invalid_argument("bootstrap_interval: no resample");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("bootstrap_interval: confidence must be in (0, 1)");
  const double nd = static_cast<double>(n);
  const double s = std::sqrt(nd / (nd - 1.0));
  const double tail = 0.5 * (1.0 + confidence);
  const double t = gsl_cdf_tdist_Pinv(tail, nd - 1.0) / gsl_cdf_ugaussian_Pinv(tail);
  double mean = 0.0;
  for (double v : resampled) mean += v / static_cast<double>(resampled.size());
  const double corrected = bias_correct ? observed - s * s * (mean - observed) : observed;
  BootstrapInterval out;
  out.plausible.reserve(resampled.size());
  for (double v : resampled) out.plausible.push_back(corrected - s * t * (v - mean));
  std::vector<double> sorted = out.plausible;
  std::sort(sorted.begin(), sorted.end());
  // Quantile by linear interpolation between order statistics (type 7).
  auto quantile = [&](double q) {
    const double position = q * static_cast<double>(sorted.size() - 1);
    const std::size_t i = static_cast<std::size_t>(std::floor(position));
    const std::size_t j = std::min(i + 1, sorted.size() - 1);
    return sorted[i] + (position - static_cast<double>(i)) * (sorted[j] - sorted[i]);
  };
  out.interval.value = corrected;
  out.interval.low = quantile(0.5 * (1.0 - confidence));
  out.interval.high = quantile(0.5 * (1.0 + confidence));
  return out;
}

}  // namespace siloscope::compare

// The k models of docs/physics.md (Continuum models), phi = atan(mu).
#include "siloscope/continuum/k_models.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "format.hpp"

namespace siloscope::continuum {
namespace {

constexpr std::array<std::pair<KModel, std::string_view>, 5> kNames{{
    {KModel::constant, "constant"},
    {KModel::jaky, "jaky"},
    {KModel::rankine_active, "rankine-active"},
    {KModel::rankine_passive, "rankine-passive"},
    {KModel::walker, "walker"},
}};

void check_friction(double value, const char* name) {
  if (!(std::isfinite(value) && value >= 0.0))
    throw std::invalid_argument(std::string(name) + " = " + detail::format_number(value) +
                                " must be a finite friction coefficient >= 0");
}

// sin(atan(mu)) without the trigonometry.
double sin_phi(double mu) { return mu / std::sqrt(1.0 + mu * mu); }

}  // namespace

std::string_view to_string(KModel model) {
  for (const auto& [m, name] : kNames)
    if (m == model) return name;
  return "unknown";
}

KModel parse_k_model(std::string_view name) {
  for (const auto& [m, n] : kNames)
    if (n == name) return m;
  throw std::invalid_argument("unknown k model '" + std::string(name) +
                              "': use a number or one of constant, jaky, rankine-active, "
                              "rankine-passive, walker");
}

double jaky_k(double mu) {
  check_friction(mu, "mu");
  return 1.0 - sin_phi(mu);
}

double rankine_active_k(double mu) {
  check_friction(mu, "mu");
  const double s = sin_phi(mu);
  return (1.0 - s) / (1.0 + s);
}

double rankine_passive_k(double mu) {
  check_friction(mu, "mu");
  const double s = sin_phi(mu);
  return (1.0 + s) / (1.0 - s);
}

double walker_k(double mu, double mu_w) {
  check_friction(mu, "mu");
  check_friction(mu_w, "mu_w");
  if (mu_w > mu)
    throw std::invalid_argument("Walker k is defined only for mu_w <= tan(phi) = mu; got mu_w = " +
                                detail::format_number(mu_w) +
                                " > mu = " + detail::format_number(mu) +
                                ": raise mu, lower mu_w (or f), or choose another k model");
  // sin^2 phi - mu_w^2 cos^2 phi = (mu^2 - mu_w^2) / (1 + mu^2): no cancellation at mu_w = mu.
  const double c2 = 1.0 / (1.0 + mu * mu);
  const double s2 = mu * mu * c2;
  const double root = std::sqrt((mu - mu_w) * (mu + mu_w) * c2);
  return (1.0 + s2 - 2.0 * root) / (4.0 * mu_w * mu_w + c2);
}

double k_from_friction(KModel model, double mu, double mu_w) {
  switch (model) {
    case KModel::jaky:
      return jaky_k(mu);
    case KModel::rankine_active:
      return rankine_active_k(mu);
    case KModel::rankine_passive:
      return rankine_passive_k(mu);
    case KModel::walker:
      return walker_k(mu, mu_w);
    case KModel::constant:
      break;
  }
  throw std::invalid_argument("k_from_friction: the constant k model has no friction form");
}

}  // namespace siloscope::continuum

// The stress ratio k = sigma_rr / sigma_zz: a constant or a closed form in the friction angles.
#pragma once

#include <string>
#include <string_view>

namespace siloscope::continuum {

// docs/physics.md, Continuum models: phi = atan(mu) is the internal friction angle.
enum class KModel { constant, jaky, rankine_active, rankine_passive, walker };

// "constant", "jaky", "rankine-active", "rankine-passive", "walker".
std::string_view to_string(KModel model);
// Inverse of to_string; throws std::invalid_argument listing the accepted names.
KModel parse_k_model(std::string_view name);

// Stateless formulas; each throws std::invalid_argument for mu < 0 or non-finite input.
double jaky_k(double mu);             // 1 - sin phi
double rankine_active_k(double mu);   // (1 - sin phi) / (1 + sin phi)
double rankine_passive_k(double mu);  // (1 + sin phi) / (1 - sin phi)
// [1 + sin^2 phi - 2 sqrt(sin^2 phi - mu_w^2 cos^2 phi)] / (4 mu_w^2 + cos^2 phi), defined only
// for mu_w <= tan phi = mu: outside it throws (never returns NaN).
double walker_k(double mu, double mu_w);

// k of the given friction model (not KModel::constant) at internal friction mu, wall friction mu_w.
double k_from_friction(KModel model, double mu, double mu_w);

}  // namespace siloscope::continuum

// Janssen and Vanel-Clement columns integrated by CVODE (docs/physics.md, Continuum models):
//   d sigma_zz/dh = rho(h) g - c (sigma_zz - w),  c = 2 f mu_w k / R = 1 / l,
//   sigma_zz(0) = sigma_top,
// with c = 0 above the hydrostatic depth a (Vanel-Clement; a = 0 for Janssen) and w the weight of
// that zone, g integral_0^a rho dh, for paper eq. 2 (HydrostaticZone::unscreened), or w = 0 (the
// Janssen equation proper; HydrostaticZone::overload). The closed forms in closed_form.hpp solve
// the constant-density case and are the tests of this path.
#include "siloscope/continuum/janssen_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "format.hpp"
#include "siloscope/continuum/closed_form.hpp"

namespace siloscope::continuum {
namespace {

std::vector<Parameter> column_parameters(const ColumnOptions& options) {
  if (options.screening_length && options.k_model != KModel::constant)
    throw std::invalid_argument(
        "ColumnOptions: the screening-length form replaces mu_w, f and k by l, so k_model must "
        "stay constant (got " +
        std::string(to_string(options.k_model)) + ")");
  std::vector<Parameter> p;
  p.push_back({"radius", "d", "silo radius R", 10.0, 0.0, kInfinity, false});
  if (options.screening_length) {
    p.push_back({"l", "d", "screening length l = R / (2 f mu_w k)", 10.0, 0.0, kInfinity, false});
  } else {
    p.push_back({"mu_w", "1", "wall friction coefficient", 0.5, 0.0, kInfinity, false});
    p.push_back({"f", "1", "mobilised fraction of the wall friction, mu_eff = f mu_w", 1.0, 0.0,
                 1.0, false});
    if (options.k_model == KModel::constant) {
      p.push_back({"k", "1", "stress ratio sigma_rr / sigma_zz", 0.5, 0.0, kInfinity, false});
    } else {
      p.push_back({"mu", "1",
                   "internal friction coefficient, phi = atan(mu), giving k by " +
                       std::string(to_string(options.k_model)),
                   0.5, 0.0, kInfinity, false});
    }
  }
  if (!options.density) {
    p.push_back({"rho", "m/d^3", "bulk density (volume fraction times 6/pi for unit beads)",
                 0.6 * kUnitBeadDensity, 0.0, kInfinity, false});
  }
  p.push_back({"g", "g", "gravity", 1.0, 0.0, kInfinity, false});
  p.push_back({"sigma_top", "m g/d^2", "load on the free surface", 0.0, 0.0, kInfinity, false});
  return p;
}

std::vector<Parameter> with(std::vector<Parameter> base, std::vector<Parameter> extra) {
  base.insert(base.end(), std::make_move_iterator(extra.begin()),
              std::make_move_iterator(extra.end()));
  return base;
}

void require_positive(const ProfileModel& model, const char* name, const char* fix) {
  if (!model.has(name)) return;
  if (!(model.get(name) > 0.0))
    throw std::invalid_argument(std::string("parameter ") + name + " = " +
                                detail::format_number(model.get(name)) + " must be > 0: " + fix);
}

}  // namespace

std::string_view to_string(HydrostaticZone zone) {
  return zone == HydrostaticZone::unscreened ? "unscreened" : "overload";
}

HydrostaticZone parse_hydrostatic_zone(std::string_view name) {
  if (name == "unscreened") return HydrostaticZone::unscreened;
  if (name == "overload") return HydrostaticZone::overload;
  throw std::invalid_argument("unknown hydrostatic-zone coupling '" + std::string(name) +
                              "': use unscreened (paper eq. 2) or overload");
}

JanssenModel::JanssenModel(ColumnOptions options)
    : JanssenModel(std::move(options), std::vector<Parameter>{}) {}

JanssenModel::JanssenModel(ColumnOptions options, std::vector<Parameter> extra)
    : ProfileModel(with(column_parameters(options), std::move(extra)), options.solver),
      options_(std::move(options)) {}

std::unique_ptr<ProfileModel> JanssenModel::clone() const {
  return std::make_unique<JanssenModel>(*this);
}

void JanssenModel::validate() const {
  require_positive(*this, "radius", "the silo radius is in bead diameters, e.g. 10");
  require_positive(*this, "l", "the screening length is in bead diameters");
  require_positive(*this, "rho", "the bulk density is in m/d^3, e.g. 0.6 * 6/pi");
  require_positive(*this, "g", "gravity is 1 in the project's units");
  if (!options_.screening_length) (void)k();  // the friction forms check their own domains
}

double JanssenModel::k() const {
  if (options_.screening_length)
    throw std::logic_error("model '" + name() + "' is in screening-length form: k enters only l");
  if (options_.k_model == KModel::constant) return get("k");
  const double mu = get("mu");
  const double mu_eff = get("f") * get("mu_w");
  if (options_.k_model == KModel::walker && mu_eff > mu)
    throw std::invalid_argument("Walker k needs mu_eff = f mu_w <= tan(phi) = mu; got f = " +
                                detail::format_number(get("f")) +
                                ", mu_w = " + detail::format_number(get("mu_w")) +
                                ", mu = " + detail::format_number(mu) +
                                ": raise mu, lower mu_w or f, or choose another k model");
  return k_from_friction(options_.k_model, mu, mu_eff);
}

double JanssenModel::screening_length() const {
  if (options_.screening_length) return get("l");
  return continuum::screening_length(get("radius"), get("mu_w"), get("f"), k());
}

double JanssenModel::density(double h) const {
  return options_.density ? (*options_.density)(h) : get("rho");
}

std::vector<double> JanssenModel::sigma_zz(std::span<const double> depths) const {
  validate();
  for (std::size_t i = 0; i < depths.size(); ++i) {
    if (!(std::isfinite(depths[i]) && depths[i] >= 0.0))
      throw std::invalid_argument("depth[" + std::to_string(i) +
                                  "] = " + detail::format_number(depths[i]) +
                                  " must be finite and >= 0 (depth below the free surface, d)");
    if (options_.density && depths[i] > options_.density->max_depth())
      throw std::invalid_argument("depth h = " + detail::format_number(depths[i]) +
                                  " lies below the density profile's last depth " +
                                  detail::format_number(options_.density->max_depth()) +
                                  ": extend the profile or drop the depth");
  }
  const std::size_t n = depths.size();
  std::vector<double> out(n, get("sigma_top"));
  if (n == 0) return out;

  // CVODE needs increasing output depths: visit them sorted, write them back in place.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](auto i, auto j) { return depths[i] < depths[j]; });
  const double h_end = depths[order.back()];
  if (h_end == 0.0) return out;

  const double g = get("g");
  const double l = screening_length();
  const double c = std::isinf(l) ? 0.0 : 1.0 / l;
  const double a = hydrostatic_depth();
  OdeSolver solver(1, solver_options());
  std::size_t next = 0;
  double h0 = 0.0;
  double y0 = get("sigma_top");

  // Piece 1, the hydrostatic zone [0, a]: the stop time puts a CVODE step exactly on h = a,
  // where the right-hand side jumps, so the switch is exact to solver tolerance.
  if (a > 0.0) {
    const double end = std::min(a, h_end);
    solver.start(
        h0, std::span(&y0, 1),
        [&](double h, std::span<const double>, std::span<double> dy) { dy[0] = density(h) * g; },
        end);
    for (; next < n && depths[order[next]] <= end; ++next)
      out[order[next]] = solver.solve_to(depths[order[next]])[0];
    y0 = solver.solve_to(end)[0];
    h0 = end;
  }
  // Piece 2, screened below a, restarted from sigma(a): the profile is continuous there.
  const double w = options_.zone == HydrostaticZone::unscreened ? y0 - get("sigma_top") : 0.0;
  if (next < n) {
    solver.start(
        h0, std::span(&y0, 1),
        [&](double h, std::span<const double> y, std::span<double> dy) {
          dy[0] = density(h) * g - c * (y[0] - w);
        },
        h_end);
    for (; next < n; ++next) out[order[next]] = solver.solve_to(depths[order[next]])[0];
  }
  return out;
}

double JanssenModel::depth_holding(double m_fill) const {
  const double area = std::numbers::pi * get("radius") * get("radius");
  if (!options_.density) return m_fill / (area * get("rho"));
  const DensityProfile& profile = *options_.density;
  const double capacity = area * profile.mass_per_area(profile.max_depth());
  if (m_fill > capacity)
    throw std::invalid_argument(
        "m_fill = " + detail::format_number(m_fill) + " exceeds the " +
        detail::format_number(capacity) + " m the density profile holds down to h = " +
        detail::format_number(profile.max_depth()) + ": extend the profile");
  return profile.depth_at_mass_per_area(m_fill / area);
}

std::vector<double> JanssenModel::m_app(std::span<const double> m_fill) const {
  validate();
  std::vector<double> depths(m_fill.size());
  for (std::size_t i = 0; i < m_fill.size(); ++i) {
    if (!(std::isfinite(m_fill[i]) && m_fill[i] >= 0.0))
      throw std::invalid_argument("m_fill[" + std::to_string(i) +
                                  "] = " + detail::format_number(m_fill[i]) +
                                  " must be finite and >= 0 (filling mass, m)");
    depths[i] = depth_holding(m_fill[i]);
  }
  // Force on the floor / g = pi R^2 sigma_zz(H) / g.
  std::vector<double> m = sigma_zz(depths);
  const double scale = std::numbers::pi * get("radius") * get("radius") / get("g");
  for (double& v : m) v *= scale;
  return m;
}

double JanssenModel::m_sat() const {
  validate();
  if (options_.density)
    throw std::logic_error(
        "m_sat needs a constant density; with a density profile evaluate "
        "m_app at large fill instead");
  return saturation_mass(get("rho"), get("radius"), screening_length());
}

VanelClementModel::VanelClementModel(ColumnOptions options)
    : JanssenModel(std::move(options),
                   {Parameter{"a", "d", "depth of the hydrostatic zone below the free surface", 0.0,
                              0.0, kInfinity, false}}) {}

std::unique_ptr<ProfileModel> VanelClementModel::clone() const {
  return std::make_unique<VanelClementModel>(*this);
}

double VanelClementModel::m_zone() const {
  validate();
  const double area = std::numbers::pi * get("radius") * get("radius");
  const double a = get("a");
  return area * (options().density ? options().density->mass_per_area(a) : get("rho") * a);
}

std::unique_ptr<JanssenModel> make_column_model(std::string_view name, ColumnOptions options) {
  if (name == "janssen") return std::make_unique<JanssenModel>(std::move(options));
  if (name == "vanel-clement") return std::make_unique<VanelClementModel>(std::move(options));
  throw std::invalid_argument("unknown model '" + std::string(name) +
                              "': use janssen or vanel-clement");
}

}  // namespace siloscope::continuum

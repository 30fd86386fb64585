// Closed forms of docs/physics.md (Continuum models); written with expm1 so that l >> h stays exact.
#include "siloscope/continuum/closed_form.hpp"

#include <cmath>
#include <numbers>

namespace siloscope::continuum {
namespace {

// l (1 - e^{-x/l}), tending to x as l -> infinity.
double saturating(double x, double l) { return std::isinf(l) ? x : -l * std::expm1(-x / l); }
double decay(double x, double l) { return std::isinf(l) ? 1.0 : std::exp(-x / l); }

}  // namespace

double janssen_closed_form(double h, double rho, double g, double l, double sigma_top) {
  return rho * g * saturating(h, l) + sigma_top * decay(h, l);
}

double vanel_clement_closed_form(double h, double rho, double g, double l, double a,
                                 double sigma_top) {
  if (h <= a) return sigma_top + rho * g * h;
  return rho * g * (a + saturating(h - a, l)) + sigma_top * decay(h - a, l);
}

double vanel_clement_overload_closed_form(double h, double rho, double g, double l, double a,
                                          double sigma_top) {
  if (h <= a) return sigma_top + rho * g * h;
  return janssen_closed_form(h - a, rho, g, l, sigma_top + rho * g * a);
}

double screening_length(double radius, double mu_w, double f, double k) {
  const double c = 2.0 * f * mu_w * k;
  return c == 0.0 ? INFINITY : radius / c;
}

double saturation_mass(double rho, double radius, double l) {
  return rho * std::numbers::pi * radius * radius * l;
}

double janssen_apparent_mass(double m_fill, double m_sat, double m_top) {
  return saturating(m_fill, m_sat) + m_top * decay(m_fill, m_sat);
}

double vanel_clement_apparent_mass(double m_fill, double m_sat, double m_a, double m_top) {
  if (m_fill <= m_a) return m_fill + m_top;
  return m_a + saturating(m_fill - m_a, m_sat) + m_top * decay(m_fill - m_a, m_sat);
}

double vanel_clement_overload_apparent_mass(double m_fill, double m_sat, double m_a, double m_top) {
  if (m_fill <= m_a) return m_fill + m_top;
  return janssen_apparent_mass(m_fill - m_a, m_sat, m_a + m_top);
}

}  // namespace siloscope::continuum

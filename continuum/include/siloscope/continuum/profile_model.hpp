// What every continuum model offers the fitter: named bounded parameters, sigma_zz(h), M_app.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "siloscope/continuum/ode_solver.hpp"
#include "siloscope/continuum/parameter.hpp"

namespace siloscope::continuum {

class ProfileModel {
 public:
  virtual ~ProfileModel() = default;

  // Short identifier, e.g. "janssen", "vanel-clement".
  virtual std::string name() const = 0;
  // Deep copy: a model is a value, and a fitter works on its own copy.
  virtual std::unique_ptr<ProfileModel> clone() const = 0;

  // --- parameters ----------------------------------------------------------------------------
  const std::vector<Parameter>& parameters() const { return parameters_; }
  bool has(std::string_view name) const;
  // Throws std::invalid_argument for an unknown name, listing the known ones.
  const Parameter& parameter(std::string_view name) const;
  double get(std::string_view name) const { return parameter(name).value; }
  // Throws std::invalid_argument for a non-finite value or one outside [lower, upper].
  void set(std::string_view name, double value);
  void set_free(std::string_view name, bool free = true);
  // Narrows (or widens) the search range of a fit; the current value must lie inside.
  void set_bounds(std::string_view name, double lower, double upper);

  // The free parameters in the order of parameters(): what a fitter varies.
  std::vector<std::string> free_names() const;
  std::vector<double> free_values() const;
  void set_free_values(std::span<const double> values);

  const SolverOptions& solver_options() const { return solver_options_; }
  void set_solver_options(const SolverOptions& options);

  // Checks the constraints that involve more than one parameter's bounds (radius > 0, the
  // Walker domain, ...); throws std::invalid_argument naming the parameter and the fix.
  virtual void validate() const = 0;

  // --- evaluation ----------------------------------------------------------------------------
  // sigma_zz (m g / d^2) at depths h >= 0 (d) below the free surface, in any order.
  virtual std::vector<double> sigma_zz(std::span<const double> depths) const = 0;
  // Apparent mass (force on the floor / g, in m) of columns of filling masses m_fill (m).
  virtual std::vector<double> m_app(std::span<const double> m_fill) const = 0;
  // The saturation mass M_sat of the model's apparent-mass form (docs/physics.md).
  virtual double m_sat() const = 0;

 protected:
  ProfileModel(std::vector<Parameter> parameters, SolverOptions options);
  ProfileModel(const ProfileModel&) = default;
  ProfileModel& operator=(const ProfileModel&) = default;

 private:
  Parameter& find(std::string_view name);
  std::size_t index_of(std::string_view name) const;

  std::vector<Parameter> parameters_;
  SolverOptions solver_options_;
};

}  // namespace siloscope::continuum

// siloscope._core: the continuum column models of Siloscope::continuum (CVODE) as functions of
// depth, and compare's least-squares fit of one of them to a profile (GSL), for Python. A thin layer:
// parameters by keyword, numpy arrays in and out.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "siloscope/compare/fit.hpp"
#include "siloscope/continuum/janssen_model.hpp"
#include "siloscope/continuum/k_models.hpp"

namespace py = pybind11;
using namespace siloscope::continuum;

namespace {

using Depths = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Sets the model's parameters from keywords; an unknown one is an error naming the known ones.
void apply(ProfileModel& model, const py::kwargs& parameters) {
  for (const auto& [key, value] : parameters) model.set(py::cast<std::string>(key), py::cast<double>(value));
  model.validate();
}

py::array_t<double> evaluate(const ProfileModel& model, const Depths& h) {
  std::vector<double> depths(h.data(), h.data() + h.size());
  const std::vector<double> sigma = model.sigma_zz(depths);
  py::array_t<double> out(h.request().shape);
  std::copy(sigma.begin(), sigma.end(), out.mutable_data());
  return out;
}

ColumnOptions options(const std::string& k_model, bool by_screening_length) {
  ColumnOptions o;
  o.k_model = parse_k_model(k_model);
  o.screening_length = by_screening_length;
  return o;
}

std::unique_ptr<JanssenModel> column(const std::string& name, const std::string& k_model,
                                     const py::kwargs& parameters) {
  const bool by_l = parameters.contains("l");
  auto model = make_column_model(name, options(k_model, by_l));
  apply(*model, parameters);
  return model;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "Janssen-type column models (SUNDIALS CVODE) and their least-squares fit (GSL)";
  py::register_exception<std::invalid_argument>(m, "ParameterError", PyExc_ValueError);

  const char* column_doc =
      "sigma_zz(h) in m g/d^2 at depths h (d) below the free surface.\n"
      "Parameters by keyword: radius (d), rho (m/d^3), g, sigma_top, and either l (d, the\n"
      "screening length) or mu_w, f and k (or mu with k_model='jaky', 'rankine-active',\n"
      "'walker', ...); vanel_clement takes a (d), the hydrostatic zone.";
  m.def(
      "janssen",
      [](const Depths& h, const std::string& k_model, const py::kwargs& kw) {
        return evaluate(*column("janssen", k_model, kw), h);
      },
      py::arg("h"), py::kw_only(), py::arg("k_model") = "constant", column_doc);
  m.def(
      "vanel_clement",
      [](const Depths& h, const std::string& k_model, const py::kwargs& kw) {
        return evaluate(*column("vanel-clement", k_model, kw), h);
      },
      py::arg("h"), py::kw_only(), py::arg("k_model") = "constant", column_doc);
  m.def(
      "parameters",
      [](const std::string& name, bool by_l) {
        py::list out;
        const auto model = make_column_model(name, options("constant", by_l));
        for (const Parameter& p : model->parameters())
          out.append(py::dict(py::arg("name") = p.name, py::arg("unit") = p.unit,
                              py::arg("description") = p.description, py::arg("default") = p.value,
                              py::arg("lower") = p.lower, py::arg("upper") = p.upper));
        return out;
      },
      py::arg("model"), py::arg("screening_length") = false,
      "The parameters of 'janssen' or 'vanel-clement': name, unit, description, default, bounds.");
  m.def(
      "k_from_friction",
      [](const std::string& model, double mu, double mu_w) { return k_from_friction(parse_k_model(model), mu, mu_w); },
      py::arg("model"), py::arg("mu"), py::arg("mu_w"),
        "k of a friction model ('jaky', 'rankine-active', 'rankine-passive', 'walker') at mu, mu_w.");
  m.def(
      "fit_model",
      [](const Depths& h, const Depths& sigma_zz, std::optional<Depths> sigma_se, const std::string& model_name,
         double h_min, double h_max, const std::vector<std::string>& free, const py::kwargs& kw) {
        if (h.size() != sigma_zz.size()) throw std::invalid_argument("h and sigma_zz differ in length");
        siloscope::compare::ProfileData data;
        data.depth.assign(h.data(), h.data() + h.size());
        data.sigma_zz.assign(sigma_zz.data(), sigma_zz.data() + sigma_zz.size());
        if (sigma_se) data.sigma.assign(sigma_se->data(), sigma_se->data() + sigma_se->size());
        auto model = column(model_name, "constant", kw);
        for (const std::string& name : free) model->set_free(name);
        const auto r = siloscope::compare::fit(*model, data, {h_min, h_max});
        py::dict parameters;
        for (const auto& p : r.parameters)
          parameters[py::str(p.name)] = py::dict(py::arg("value") = p.value, py::arg("uncertainty") = p.uncertainty,
                                                 py::arg("unit") = p.unit, py::arg("at_bound") = p.at_bound);
        const auto& g = r.goodness;
        return py::dict(py::arg("model") = r.model, py::arg("parameters") = parameters,
                        py::arg("weights") = std::string(to_string(r.weights)), py::arg("converged") = r.converged,
                        py::arg("points") = g.points, py::arg("chi2_per_dof") = g.chi2_per_dof,
                        py::arg("rms_relative_deviation") = g.rms_relative_deviation,
                        py::arg("max_relative_deviation") = g.max_relative_deviation, py::arg("aic") = g.aic,
                        py::arg("h") = py::array_t<double>(r.depth.size(), r.depth.data()),
                        py::arg("prediction") = py::array_t<double>(r.prediction.size(), r.prediction.data()));
      },
      py::arg("h"), py::arg("sigma_zz"), py::kw_only(), py::arg("sigma_se") = py::none(),
      py::arg("model") = "janssen", py::arg("h_min") = 0.0, py::arg("h_max") = INFINITY,
      py::arg("free") = std::vector<std::string>{"l"},
      "Least-squares fit of 'janssen' or 'vanel-clement' to sigma_zz(h) over h_min <= h <= h_max\n"
      "(GSL Levenberg-Marquardt, the fit compare uses). The other parameters by keyword, as for\n"
      "janssen(); `free` names the fitted ones (their keyword values start the fit). Weights are\n"
      "the standard errors when given, else residual-scaled. Returns the fitted parameters with\n"
      "1-sigma uncertainties, chi2/dof, the RMS and largest relative deviation, AIC, and the model\n"
      "at the fitted depths.");
}

// The run-file reader (see run_file_reader.hpp and the README's table of the layout).
#include "siloscope/dem/run_file_reader.hpp"

#include <cmath>
#include <stdexcept>

#include "siloscope/dem/hdf5_file.hpp"

namespace siloscope::dem {

std::size_t RunData::last_sample_of(const std::string& stage) const {
  for (std::size_t s = 0; s < stage_names.size(); ++s) {
    if (stage_names[s] != stage) continue;
    for (std::size_t k = sample_step.size(); k-- > 0;)
      if (sample_step[k] == stage_end_steps[s]) return k;
  }
  throw std::runtime_error("run has no completed stage '" + stage + "'");
}

namespace {

std::vector<std::vector<double>> read_profile(const h5::File& f, const std::string& name) {
  std::vector<hsize_t> shape;
  const std::vector<double> v = f.read_doubles("/observables/" + name + "/value", &shape);
  std::vector<std::vector<double>> out;
  if (shape.size() != 2)
    throw h5::Error(f.path() + ": /observables/" + name + " is not [samples, slabs]");
  for (hsize_t s = 0; s < shape[0]; ++s)
    out.emplace_back(v.begin() + s * shape[1], v.begin() + (s + 1) * shape[1]);
  return out;
}

// A number of the resolved scenario, from the key/value attributes the writer puts on
// /parameters beside the scenario's TOML. They are written with 17 significant digits, so
// they read back to the very double the run used.
double scenario_number(const h5::File& f, const std::string& key) {
  if (!f.has_attribute("/parameters", key))
    throw h5::Error(f.path() + ": /parameters has no attribute " + key +
                    " (not a run file of dem)");
  const std::string text = f.read_string_attribute("/parameters", key);
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw h5::Error(f.path() + ": /parameters@" + key + " is '" + text +
                    "', not a finite number (corrupt run file)");
  return v;
}

}  // namespace

RunData read_run_file(const std::string& path) {
  h5::File f = h5::File::open_read(path);
  RunData r;
  r.scenario_toml = f.read_string("/parameters/scenario_toml");
  r.silo_radius = scenario_number(f, "silo.radius");
  r.mu_cylinder = scenario_number(f, "walls.mu_cylinder");
  r.diameter = scenario_number(f, "particles.diameter");
  r.gravity = scenario_number(f, "time.gravity");
  r.bead_mass = scenario_number(f, "particles.mass");
  if (!(r.diameter > 0) || !(r.bead_mass > 0) || !(r.silo_radius > r.diameter))
    throw h5::Error(path +
                    ": /parameters records a diameter, bead mass or silo radius no run can have "
                    "(corrupt run file)");
  r.slab_edges = f.read_doubles("/observables/slab_edges");
  r.sample_step = f.read_ints("/observables/sigma_zz/step");
  r.sample_time = f.read_doubles("/observables/sigma_zz/time");
  for (double s : f.read_doubles("/observables/stage/value"))
    r.sample_stage.push_back(std::llround(s));
  r.apparent_mass = f.read_doubles("/observables/apparent_mass/value");
  r.filling_mass = f.read_doubles("/observables/filling_mass/value");
  r.kinetic_energy_per_bead = f.read_doubles("/observables/kinetic_energy_per_bead/value");
  r.pair_coulomb_share = f.read_doubles("/observables/coulomb_share_pair/value");
  r.wall_coulomb_share = f.read_doubles("/observables/coulomb_share_wall/value");
  r.particle_count = f.read_doubles("/observables/particle_count/value");
  r.cylinder_force_z = f.read_doubles("/observables/cylinder_force_z/value");
  r.coordination = f.read_doubles("/observables/coordination/value");
  r.wall_velocity = f.read_doubles("/observables/wall_velocity/value");
  r.sigma_zz_kinetic = read_profile(f, "sigma_zz_kinetic");
  r.wall_mobilisation = read_profile(f, "wall_mobilisation");
  r.sigma_zz = read_profile(f, "sigma_zz");
  r.sigma_zz_cg = read_profile(f, "sigma_zz_cg");
  r.volume_fraction_cg = read_profile(f, "volume_fraction_cg");
  r.pair_histogram = read_profile(f, "coulomb_histogram_pair");
  r.wall_histogram = read_profile(f, "coulomb_histogram_wall");
  r.floor_coulomb_share = f.read_doubles("/observables/coulomb_share_floor/value");
  r.momentum_residual = f.read_doubles("/observables/momentum_residual/value");
  if (f.exists("/observables/batch_filling/filling_mass")) {
    r.batch_filling_mass = f.read_doubles("/observables/batch_filling/filling_mass");
    r.batch_apparent_mass = f.read_doubles("/observables/batch_filling/apparent_mass");
    if (f.exists("/observables/batch_filling/step"))
      r.batch_step = f.read_ints("/observables/batch_filling/step");
  }
  r.floor_stress_force = f.read_doubles("/observables/floor_stress_force/value");
  r.floor_stress_profile = f.read_doubles("/observables/floor_stress_profile/value");
  r.volume_fraction = read_profile(f, "volume_fraction");
  r.sigma_rr_wall = read_profile(f, "wall_sigma_rr");
  r.tau_rz_wall = read_profile(f, "wall_tau_rz");
  // Stage names and their end steps live as attributes of /parameters/protocol.
  const std::string protocol = "/parameters/protocol";
  if (f.has_attribute(protocol, "stage_end_steps")) {
    r.stage_end_steps = f.read_ints_attribute(protocol, "stage_end_steps");
    r.stage_names = f.read_strings_attribute(protocol, "stage_names");
    r.stage_ended_by = f.read_strings_attribute(protocol, "stage_ended_by");
  }
  if (r.sigma_zz.size() != r.sample_step.size() || r.apparent_mass.size() != r.sample_step.size())
    throw h5::Error(path + ": observables have inconsistent lengths (corrupt run file)");
  return r;
}

bool run_is_complete(const std::string& path) {
  read_run_file(path);  // throws, naming the file, unless it is a readable run file
  const h5::File f = h5::File::open_read(path);
  return f.exists("/checkpoint") && f.has_attribute("/checkpoint", "complete") &&
         f.read_double_attribute("/checkpoint", "complete") == 1.0;
}

std::optional<double> recorded_silo_radius(const std::string& path) {
  const h5::File f = h5::File::open_read(path);
  if (!f.exists("/parameters")) return std::nullopt;
  if (f.has_attribute("/parameters", "silo.radius"))
    return std::stod(f.read_string_attribute("/parameters", "silo.radius"));
  if (f.has_attribute("/parameters", "silo_radius"))
    return f.read_double_attribute("/parameters", "silo_radius");
  return std::nullopt;
}

}  // namespace siloscope::dem

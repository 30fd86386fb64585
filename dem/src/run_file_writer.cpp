// The run file's writer: /h5md, /parameters and /observables here, the frames and the
// checkpoint from trajectory.cpp and checkpoint.cpp (see run_file.hpp and the README's table).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "run_file_parts.hpp"
#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/run_file.hpp"
#include "siloscope/dem/version.hpp"

namespace siloscope::dem {
namespace fs = std::filesystem;

void check_output_path(const std::string& path, bool overwrite) {
  if (path.empty()) throw ScenarioError("the output file name is empty; give one with --out");
  if (fs::is_directory(path))
    throw ScenarioError("output file '" + path + "' is a directory; give a file name with --out");
  if (fs::exists(path) && !overwrite)
    throw ScenarioError("output file '" + path + "' exists; pass --force to overwrite it");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw ScenarioError("output directory '" + parent.string() + "' does not exist");
  // The file is written under a temporary name in the same directory, then renamed.
  if (::access(parent.empty() ? "." : parent.c_str(), W_OK | X_OK) != 0)
    throw ScenarioError("output directory '" +
                        (parent.empty() ? std::string(".") : parent.string()) +
                        "' is not writable");
}

std::vector<Vec3> unflatten(const std::vector<double>& v, const std::string& what) {
  if (v.size() % 3 != 0) throw h5::Error(what + " is not a list of 3-vectors");
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  return out;
}

void write_vectors(h5::File& f, const std::string& name, const std::vector<Vec3>& v, bool compress) {
  // A Vec3 is three contiguous doubles with no padding, so the array is written in place.
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  f.write(name, std::span<const double>(v.empty() ? nullptr : v.front().data(), 3 * v.size()),
          {v.size(), 3}, compress);
}

namespace detail {

namespace {
std::string temporary_for(const std::string& path) {
  return path + ".part." + std::to_string(::getpid());
}
}  // namespace

Temporaries::~Temporaries() {
  for (const auto& [temporary, final_path] : files_) std::remove(temporary.c_str());
}

const std::string& Temporaries::add(const std::string& final_path) {
  files_.emplace_back(temporary_for(final_path), final_path);
  return files_.back().first;
}

void Temporaries::commit() {
  for (const auto& [temporary, final_path] : files_) fs::rename(temporary, final_path);
  files_.clear();
}

bool frames_spooled(const Protocol& protocol) {
  return protocol.frame_store().persistent() && !protocol.finished();
}

}  // namespace detail

namespace {

using detail::Temporaries;

void write_series(h5::File& f, const std::string& group, const std::vector<Sample>& samples,
                  const std::vector<double>& values, std::vector<hsize_t> shape,
                  const std::string& unit) {
  std::vector<std::int64_t> steps;
  std::vector<double> times;
  for (const Sample& s : samples) steps.push_back(s.step), times.push_back(s.time);
  const hsize_t n = samples.size();
  f.write(group + "/step", steps, {n});
  f.write(group + "/time", times, {n});
  shape.insert(shape.begin(), n);
  f.write(group + "/value", values, shape);
  if (!unit.empty()) f.attribute(group + "/value", "unit", unit);
}

template <class Get>
void scalar_series(h5::File& f, const std::string& name, const std::vector<Sample>& samples,
                   Get get, const std::string& unit) {
  std::vector<double> v;
  for (const Sample& s : samples) v.push_back(get(s));
  write_series(f, "/observables/" + name, samples, v, {}, unit);
}

template <class Get>
void profile_series(h5::File& f, const std::string& name, const std::vector<Sample>& samples,
                    std::size_t slabs, Get get, const std::string& unit) {
  std::vector<double> v;
  for (const Sample& s : samples) {
    const std::vector<double>& p = get(s);
    v.insert(v.end(), p.begin(), p.end());
  }
  write_series(f, "/observables/" + name, samples, v, {slabs}, unit);
}

void write_run_file_body(const std::string& temporary, const Protocol& protocol);

// `path`'s contents under the name `temporary`; a failure names `path` and the system's reason
// (a full disk, a file-size limit).
void write_run_file_to(const std::string& temporary, const std::string& path,
                       const Protocol& protocol) {
  errno = 0;
  try {
    write_run_file_body(temporary, protocol);
  } catch (const std::exception& e) {
    const int reason = errno;
    throw h5::Error("writing " + path + " failed: " + e.what() +
                    (reason ? " (" + std::string(std::strerror(reason)) + ")" : std::string()));
  }
}

void write_run_file_body(const std::string& temporary, const Protocol& protocol) {
  {
    h5::File f = h5::File::create(temporary);
    f.make_group("/h5md/author");
    f.make_group("/h5md/creator");
    f.attribute("/h5md", "version", std::vector<std::int64_t>{1, 1});
    f.attribute("/h5md/author", "name", std::string("Siloscope user"));
    f.attribute("/h5md/creator", "name", std::string("siloscope dem"));
    f.attribute("/h5md/creator", "version", std::string(kVersion));
    f.attribute("/h5md/creator", "results_revision", std::vector<std::int64_t>{kResultsRevision});
    f.integer_attribute("/h5md/creator", "run_file_format", kRunFileFormat);

    const Scenario& sc = protocol.scenario();
    f.make_group("/parameters");
    f.write_string("/parameters/scenario_toml", sc.to_toml());
    for (const auto& [key, value] : sc.flat()) f.attribute("/parameters", key, value);
    f.attribute("/parameters", "units", std::string("d = bead diameter, m = bead mass, g; tau = sqrt(d/g); stress m g/d^2"));
    // Which compiled contact kernel ran (provenance only: every kernel gives the same bits).
    f.attribute("/parameters", "contact_kernel",
                std::string(kernel_isa_name(protocol.simulation().kernel_isa())));
    std::vector<std::string> names;
    std::vector<std::int64_t> ends;
    std::vector<std::string> why;
    for (const StageRecord& s : protocol.stages()) {
      names.push_back(s.name);
      ends.push_back(s.end_step);
      why.push_back(s.ended_by);
    }
    f.make_group("/parameters/protocol");
    if (!names.empty()) {
      f.attribute("/parameters/protocol", "stage_names", names);
      f.attribute("/parameters/protocol", "stage_end_steps", ends);
      f.attribute("/parameters/protocol", "stage_ended_by", why);
    }

    const auto& samples = protocol.samples();
    const std::size_t slabs = static_cast<std::size_t>(protocol.slabs().count);
    f.write("/observables/slab_edges", protocol.slabs().edges(), {slabs + 1});
    f.attribute("/observables/slab_edges", "unit", std::string("d"));
    std::vector<double> stage;
    for (const Sample& s : samples) stage.push_back(s.stage);
    scalar_series(f, "stage", samples, [](const Sample& s) { return double(s.stage); },
                  "index into /parameters/protocol@stage_names");
    scalar_series(f, "particle_count", samples, [](const Sample& s) { return double(s.particles); }, "");
    scalar_series(f, "kinetic_energy_per_bead", samples,
                  [](const Sample& s) { return s.kinetic_energy_per_bead; }, "m g d");
    scalar_series(f, "apparent_mass", samples, [](const Sample& s) { return s.apparent_mass; }, "m");
    scalar_series(f, "filling_mass", samples, [](const Sample& s) { return s.filling_mass; }, "m");
    scalar_series(f, "cylinder_force_z", samples,
                  [](const Sample& s) { return s.cylinder_force_z; }, "m g");
    scalar_series(f, "coulomb_share_pair", samples,
                  [](const Sample& s) { return s.pair_coulomb_share; }, "");
    scalar_series(f, "coulomb_share_wall", samples,
                  [](const Sample& s) { return s.wall_coulomb_share; }, "");
    scalar_series(f, "coordination", samples, [](const Sample& s) { return s.coordination; }, "");
    scalar_series(f, "wall_velocity", samples, [](const Sample& s) { return s.wall_velocity; }, "d/tau");
    profile_series(f, "sigma_zz", samples, slabs,
                   [](const Sample& s) -> const auto& { return s.profile.sigma_zz; }, "m g/d^2");
    profile_series(f, "sigma_zz_kinetic", samples, slabs,
                   [](const Sample& s) -> const auto& { return s.profile.sigma_zz_kinetic; }, "m g/d^2");
    profile_series(f, "volume_fraction", samples, slabs,
                   [](const Sample& s) -> const auto& { return s.profile.volume_fraction; }, "");
    profile_series(f, "wall_sigma_rr", samples, slabs,
                   [](const Sample& s) -> const auto& { return s.profile.sigma_rr_wall; }, "m g/d^2");
    profile_series(f, "wall_tau_rz", samples, slabs,
                   [](const Sample& s) -> const auto& { return s.profile.tau_rz_wall; }, "m g/d^2");
    profile_series(f, "wall_mobilisation", samples, slabs,
                   [](const Sample& s) -> const auto& { return s.profile.wall_mobilisation; }, "");
    scalar_series(f, "coulomb_share_floor", samples,
                  [](const Sample& s) { return s.floor_coulomb_share; }, "");
    scalar_series(f, "momentum_residual", samples,
                  [](const Sample& s) { return s.momentum_residual; }, "rho g");
    scalar_series(f, "floor_stress_force", samples,
                  [](const Sample& s) { return s.floor_stress_force; }, "m g/d^2");
    scalar_series(f, "floor_stress_profile", samples,
                  [](const Sample& s) { return s.floor_stress_profile; }, "m g/d^2");
    profile_series(f, "sigma_zz_cg", samples, slabs,
                   [](const Sample& s) -> const auto& { return s.sigma_zz_cg; }, "m g/d^2");
    f.attribute("/observables/sigma_zz_cg", "width", sc.cg_width);
    profile_series(f, "volume_fraction_cg", samples, slabs,
                   [](const Sample& s) -> const auto& { return s.volume_fraction_cg; }, "");
    const std::size_t bins = samples.empty() ? 0 : samples.front().pair_histogram.size();
    profile_series(f, "coulomb_histogram_pair", samples, bins,
                   [](const Sample& s) -> const auto& { return s.pair_histogram; }, "contacts");
    profile_series(f, "coulomb_histogram_wall", samples, bins,
                   [](const Sample& s) -> const auto& { return s.wall_histogram; }, "contacts");
    f.attribute("/observables/coulomb_histogram_pair", "bins", std::string("|F_t|/(mu |F_n|) in 20 equal bins on [0, 1]; the last holds the contacts at the limit"));
    f.attribute("/observables/coulomb_histogram_pair", "epsilon", 1e-3);
    if (!protocol.batch_samples().empty()) {
      // Batch filling: (M_fill, M_app) after each settled batch.
      std::vector<double> fill, app;
      std::vector<std::int64_t> steps;
      for (std::size_t k : protocol.batch_samples()) {
        fill.push_back(samples[k].filling_mass);
        app.push_back(samples[k].apparent_mass);
        steps.push_back(samples[k].step);
      }
      f.write("/observables/batch_filling/filling_mass", fill, {fill.size()});
      f.write("/observables/batch_filling/apparent_mass", app, {app.size()});
      f.write("/observables/batch_filling/step", steps, {steps.size()});
      f.attribute("/observables/batch_filling/apparent_mass", "unit", std::string("m"));
    }
    // A checkpoint of a run whose frames are spooled records only how many there are
    // (write_checkpoint; the resume reopens the spool); any other file holds them.
    if (!detail::frames_spooled(protocol)) detail::write_frames(f, protocol);
    detail::write_checkpoint(f, protocol);
    f.close();  // a file whose close failed is incomplete: it must not be renamed into place
  }
}

}  // namespace

void write_run_file(const std::string& path, const Protocol& protocol, bool overwrite) {
  check_output_path(path, overwrite);
  Temporaries files;
  write_run_file_to(files.add(path), path, protocol);
  files.commit();
}

void write_outputs(const std::string& run_path, const Protocol& protocol, bool overwrite) {
  for (const std::string& path : output_paths(run_path)) check_output_path(path, overwrite);
  Temporaries files;
  write_run_file_to(files.add(run_path), run_path, protocol);
  detail::write_sidecars_to(files, run_path, protocol);
  files.commit();
}

}  // namespace siloscope::dem

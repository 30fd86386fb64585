// H5MD-layout writer and reader of run files (see run_file.hpp and the README's table).
#include "siloscope/dem/run_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "siloscope/dem/hdf5_file.hpp"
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

namespace {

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

void write_frames(h5::File& f, const Protocol& protocol) {
  const std::vector<FrameView> frames = protocol.frames();
  if (frames.empty()) return;
  const hsize_t count = frames.size();
  const hsize_t n = frames.back().beads;
  std::vector<std::int64_t> steps;
  std::vector<double> times;
  for (const FrameView& fr : frames) steps.push_back(fr.step), times.push_back(fr.time);
  const std::string g = "/particles/grains/";
  const std::array<const char*, 3> fields = {"position", "velocity", "angular_velocity"};
  for (const char* name : fields) {
    f.write(g + name + "/step", steps, {count});
    f.write(g + name + "/time", times, {count});
    f.create(g + name + "/value", {count, n, 3}, false);
  }
  // Frames are written in id order so a bead keeps its row whatever the internal sorting; one
  // frame at a time (a spooled frame is loaded into `scratch`, then its rows written).
  constexpr std::uint32_t kNotPoured = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> index_of_id;
  auto order_by_id = [&](const Particles& p) {
    index_of_id.assign(n, kNotPoured);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (static_cast<hsize_t>(p.id[i]) < n) index_of_id[p.id[i]] = static_cast<std::uint32_t>(i);
  };
  Particles scratch;
  for (hsize_t k = 0; k < count; ++k) {
    const Particles& p = protocol.frame_particles(frames[k], scratch);
    order_by_id(p);
    const std::array<const std::vector<Vec3>*, 3> values = {&p.position, &p.velocity, &p.angular_velocity};
    for (std::size_t c = 0; c < fields.size(); ++c) {
      h5::SlabWriter<double> rows(f, g + fields[c] + "/value", n, 3, k);
      for (hsize_t id = 0; id < n; ++id) {
        const Vec3 x = index_of_id[id] == kNotPoured ? Vec3::Constant(NAN) : (*values[c])[index_of_id[id]];
        rows.push({x.x(), x.y(), x.z()});
      }
      rows.finish();
    }
    if (k + 1 < count) continue;
    // Radius, mass and id per bead from the last frame (index_of_id is its order).
    h5::SlabWriter<double> radius(f, g + "radius", n, 1), mass(f, g + "mass", n, 1);
    h5::SlabWriter<std::int64_t> id(f, g + "id", n, 1);
    for (hsize_t b = 0; b < n; ++b) {
      const std::uint32_t i = index_of_id[b];
      radius.push({i == kNotPoured ? 0.0 : p.radius[i]});
      mass.push({i == kNotPoured ? 0.0 : p.mass[i]});
      id.push({static_cast<std::int64_t>(b)});
    }
    radius.finish();
    mass.finish();
    id.finish();
  }
  f.make_group("/particles/grains/box");
  f.attribute("/particles/grains/box", "dimension", std::vector<std::int64_t>{3});
  f.attribute("/particles/grains/box", "boundary", std::vector<std::string>{"none", "none", "none"});
}

// The full restart state, in the engine's internal order (bit-identical continuation).
// True while a run's frames live in its spool (FrameSpool), not in what is being written.
bool frames_spooled(const Protocol& protocol) {
  return protocol.frame_store().persistent() && !protocol.finished();
}

void write_checkpoint(h5::File& f, const Protocol& protocol) {
  // Written from the engine's own arrays, not from a state() copy: the end of a run is its
  // memory peak otherwise.
  const Simulation& sim = protocol.simulation();
  const ProtocolPosition pos = protocol.position();
  const std::string g = "/checkpoint";
  f.make_group(g);
  f.attribute(g, "complete", protocol.finished() ? 1.0 : 0.0);
  if (frames_spooled(protocol)) {  // every frame counted here is a whole file of the spool
    const FrameStore& store = protocol.frame_store();
    f.attribute(g, "spooled_frames", std::vector<std::int64_t>{static_cast<std::int64_t>(store.entries().size())});
    f.attribute(g, "spool_token", std::vector<std::int64_t>{static_cast<std::int64_t>(store.token())});
  }
  f.attribute(g, "time", sim.time());
  f.attribute(g, "step", std::vector<std::int64_t>{sim.step_index()});
  f.attribute(g, "rebuilds", std::vector<std::int64_t>{sim.rebuild_count()});
  f.attribute(g, "stage", std::vector<std::int64_t>{pos.stage});
  f.attribute(g, "stage_start_step", std::vector<std::int64_t>{pos.stage_start_step});
  f.attribute(g, "inserted", std::vector<std::int64_t>{pos.inserted});
  f.attribute(g, "batch_start_step", std::vector<std::int64_t>{pos.batch_start_step});
  std::vector<std::int64_t> batches(protocol.batch_samples().begin(), protocol.batch_samples().end());
  f.write(g + "/batch_samples", batches, {batches.size()});
  f.write_string(g + "/rng_state", pos.rng_state);
  const Particles& p = sim.particles();
  write_vectors(f, g + "/particles/position", p.position);
  write_vectors(f, g + "/particles/velocity", p.velocity);
  write_vectors(f, g + "/particles/angular_velocity", p.angular_velocity);
  write_vectors(f, g + "/particles/force", p.force);
  write_vectors(f, g + "/particles/torque", p.torque);
  f.write(g + "/particles/radius", p.radius, {p.size()}, true);
  f.write(g + "/particles/mass", p.mass, {p.size()}, true);
  f.write(g + "/particles/id", p.id, {p.size()}, true);
  write_vectors(f, g + "/position_at_build", sim.position_at_build());
  {
    // Straight from the pair list, a chunk at a time (the end of a run is its memory peak).
    hsize_t contacts = 0;
    sim.for_each_pair_history([&](std::uint32_t, std::uint32_t, const Vec3&) { ++contacts; });
    h5::SlabWriter<std::int64_t> first(f, g + "/pairs/first", contacts, 1), second(f, g + "/pairs/second", contacts, 1);
    h5::SlabWriter<double> shear(f, g + "/pairs/shear", contacts, 3);
    sim.for_each_pair_history([&](std::uint32_t i, std::uint32_t j, const Vec3& s) {
      first.push({i});
      second.push({j});
      shear.push({s.x(), s.y(), s.z()});
    });
    first.finish();
    second.finish();
    shear.finish();
  }
  std::vector<double> wall_position, wall_velocity;
  for (std::size_t w = 0; w < kWallCount; ++w) {
    const std::string name(kWallNames[w]);
    const WallKind kind = static_cast<WallKind>(w);
    const Wall& wall = sim.wall(kind);
    // Dense per bead (zero where the bead is off the wall), empty for a disabled wall.
    const hsize_t rows = wall.enabled ? p.size() : 0;
    h5::SlabWriter<double> shear(f, g + "/walls/" + name + "_shear", rows, 3);
    h5::SlabWriter<double> force(f, g + "/walls/" + name + "_force", rows, 3);
    for (hsize_t i = 0; i < rows; ++i) {
      const Vec3 s = sim.wall_shear_on(kind, i), fw = sim.wall_force_on(kind, i);
      shear.push({s.x(), s.y(), s.z()});
      force.push({fw.x(), fw.y(), fw.z()});
    }
    shear.finish();
    force.finish();
    wall_position.push_back(wall.position);
    wall_velocity.insert(wall_velocity.end(), {wall.velocity.x(), wall.velocity.y(), wall.velocity.z()});
  }
  f.write(g + "/walls/position", wall_position, {kWallCount});
  f.write(g + "/walls/velocity", wall_velocity, {kWallCount, 3});
}

}  // namespace

namespace {

std::string temporary_for(const std::string& path) {
  return path + ".part." + std::to_string(::getpid());
}

// Removes the temporaries written so far unless released: whatever fails, no part file stays.
class Temporaries {
 public:
  Temporaries() = default;
  Temporaries(const Temporaries&) = delete;
  Temporaries& operator=(const Temporaries&) = delete;
  ~Temporaries() {
    for (const auto& [temporary, final_path] : files_) std::remove(temporary.c_str());
  }
  const std::string& add(const std::string& final_path) {
    files_.emplace_back(temporary_for(final_path), final_path);
    return files_.back().first;
  }
  // Renames every file into place, once all of them are whole.
  void commit() {
    for (const auto& [temporary, final_path] : files_) fs::rename(temporary, final_path);
    files_.clear();
  }

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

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
    if (!frames_spooled(protocol)) write_frames(f, protocol);
    write_checkpoint(f, protocol);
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

std::string sidecar_path(const std::string& run_path, const std::string& extension) {
  fs::path p(run_path);
  if (p.extension() == ".h5") p.replace_extension(extension);
  else p += extension;
  return p.string();
}

namespace {
void write_text(const std::string& temporary, const std::string& path,
                const std::function<void(std::ostream&)>& body) {
  std::ofstream out(temporary);
  if (!out) throw ScenarioError("cannot write " + temporary);
  body(out);
  out.close();  // the last buffer goes out here: a full disk shows only now
  if (!out) throw ScenarioError("writing " + path + " failed (disk full?)");
}

// The sidecars of `run_path` under the temporary names `files` gives them.
void write_sidecars_to(Temporaries& files, const std::string& run_path, const Protocol& protocol) {
  const std::vector<FrameView> frames = protocol.frames();
  if (frames.empty()) return;
  const std::size_t n = frames.back().beads;
  const std::string h5_name = fs::path(run_path).filename().string();
  const std::string xdmf = sidecar_path(run_path, ".xdmf");
  write_text(files.add(xdmf), xdmf, [&](std::ostream& out) {
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
        << "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    auto slab = [&](std::size_t f, const std::string& dataset) {
      std::ostringstream o;
      o << "     <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << n << " 3\" Type=\"HyperSlab\">\n"
        << "      <DataItem Dimensions=\"3 3\" Format=\"XML\">" << f << " 0 0 1 1 1 1 " << n << " 3</DataItem>\n"
        << "      <DataItem Dimensions=\"" << frames.size() << " " << n << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        << h5_name << ":/particles/grains/" << dataset << "/value</DataItem>\n     </DataItem>\n";
      return o.str();
    };
    for (std::size_t f = 0; f < frames.size(); ++f) {
      out << "   <Grid Name=\"frame" << f << "\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << frames[f].time << "\"/>\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
          << "    <Geometry GeometryType=\"XYZ\">\n" << slab(f, "position") << "    </Geometry>\n"
          << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
          << slab(f, "velocity") << "    </Attribute>\n"
          << "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          << "     <DataItem Dimensions=\"" << n << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
          << h5_name << ":/particles/grains/radius</DataItem>\n    </Attribute>\n   </Grid>\n";
    }
    out << "  </Grid>\n </Domain>\n</Xdmf>\n";
  });
  const double radius = protocol.scenario().silo_radius;
  const std::string dump = sidecar_path(run_path, ".dump");
  write_text(files.add(dump), dump, [&](std::ostream& out) {
    out.precision(10);
    Particles scratch;
    for (const FrameView& fr : frames) {
      const Particles& p = protocol.frame_particles(fr, scratch);
      double top = 0.0;
      for (const Vec3& x : p.position) top = std::max(top, x.z());
      out << "ITEM: TIMESTEP\n" << fr.step << "\nITEM: NUMBER OF ATOMS\n" << p.size()
          << "\nITEM: BOX BOUNDS ff ff ff\n" << -radius << " " << radius << "\n" << -radius << " "
          << radius << "\n0 " << top + 1.0 << "\nITEM: ATOMS id type x y z vx vy vz radius\n";
      std::vector<std::size_t> order(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
      for (std::size_t i : order)
        out << p.id[i] + 1 << " 1 " << p.position[i].x() << " " << p.position[i].y() << " "
            << p.position[i].z() << " " << p.velocity[i].x() << " " << p.velocity[i].y() << " "
            << p.velocity[i].z() << " " << p.radius[i] << "\n";
    }
  });
}
}  // namespace

void write_sidecars(const std::string& run_path, const Protocol& protocol, bool overwrite) {
  check_output_path(sidecar_path(run_path, ".xdmf"), overwrite);
  check_output_path(sidecar_path(run_path, ".dump"), overwrite);
  Temporaries files;
  write_sidecars_to(files, run_path, protocol);
  files.commit();
}

void write_outputs(const std::string& run_path, const Protocol& protocol, bool overwrite) {
  for (const std::string& path : output_paths(run_path)) check_output_path(path, overwrite);
  Temporaries files;
  write_run_file_to(files.add(run_path), run_path, protocol);
  write_sidecars_to(files, run_path, protocol);
  files.commit();
}

std::vector<std::string> output_paths(const std::string& run_path) {
  return {run_path, sidecar_path(run_path, ".xdmf"), sidecar_path(run_path, ".dump")};
}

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
  if (shape.size() != 2) throw h5::Error(f.path() + ": /observables/" + name + " is not [samples, slabs]");
  for (hsize_t s = 0; s < shape[0]; ++s)
    out.emplace_back(v.begin() + s * shape[1], v.begin() + (s + 1) * shape[1]);
  return out;
}
}  // namespace

RunData read_run_file(const std::string& path) {
  h5::File f = h5::File::open_read(path);
  RunData r;
  r.scenario_toml = f.read_string("/parameters/scenario_toml");
  const Scenario sc = Scenario::resolve(r.scenario_toml, path + ":/parameters/scenario_toml", {});
  r.silo_radius = sc.silo_radius;
  r.mu_cylinder = sc.mu_cylinder;
  r.diameter = sc.diameter;
  r.gravity = sc.gravity;
  r.bead_mass = sc.mass;
  r.slab_edges = f.read_doubles("/observables/slab_edges");
  r.sample_step = f.read_ints("/observables/sigma_zz/step");
  r.sample_time = f.read_doubles("/observables/sigma_zz/time");
  for (double s : f.read_doubles("/observables/stage/value")) r.sample_stage.push_back(std::llround(s));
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

}  // namespace siloscope::dem

namespace siloscope::dem {

SimulationState read_final_state(const std::string& path) {
  h5::File f = h5::File::open_read(path);
  const std::string g = "/checkpoint";
  SimulationState st;
  if (!f.exists(g)) {
    // A bare packing in H5MD layout (e.g. made by LAMMPS, bench/lammps/packing_tool.py): the
    // last frame of /particles/grains, no contact history.
    const std::string p = "/particles/grains";
    if (!f.exists(p + "/position/value"))
      throw h5::Error(path + " holds neither /checkpoint nor /particles/grains/position (not a run file or packing)");
    std::vector<hsize_t> shape;
    const auto x = f.read_doubles(p + "/position/value", &shape);
    if (shape.size() != 3 || shape[2] != 3) throw h5::Error(path + ": position/value is not [frames, N, 3]");
    const std::size_t n = shape[1], offset = (shape[0] - 1) * n * 3;
    auto last_frame = [&](const std::string& name) {
      std::vector<Vec3> out(n, Vec3::Zero());
      if (!f.exists(p + "/" + name + "/value")) return out;
      const auto v = f.read_doubles(p + "/" + name + "/value");
      for (std::size_t i = 0; i < n; ++i) out[i] = Vec3(v[offset + 3 * i], v[offset + 3 * i + 1], v[offset + 3 * i + 2]);
      return out;
    };
    Particles& q = st.particles;
    for (std::size_t i = 0; i < n; ++i) q.position.emplace_back(x[offset + 3 * i], x[offset + 3 * i + 1], x[offset + 3 * i + 2]);
    q.velocity = last_frame("velocity");
    q.angular_velocity = last_frame("angular_velocity");
    q.force.assign(n, Vec3::Zero());
    q.torque.assign(n, Vec3::Zero());
    q.radius = f.read_doubles(p + "/radius");
    if (q.radius.size() != n) throw h5::Error(path + ": radius does not match position");
    // Mass from the radius at the unit grain density 6/pi (m = 1 for d = 1) unless stored.
    if (f.exists(p + "/mass")) q.mass = f.read_doubles(p + "/mass");
    else for (double a : q.radius) q.mass.push_back(std::pow(2.0 * a, 3));
    for (std::size_t i = 0; i < n; ++i) {
      q.id.push_back(static_cast<std::int64_t>(i));
      if (!q.position[i].allFinite() || !(q.radius[i] > 0))
        throw h5::Error(path + ": bead " + std::to_string(i) + " has a non-finite position or a bad radius");
    }
    for (std::size_t w = 0; w < kWallCount; ++w) {
      st.wall_shear[w].assign(n, Vec3::Zero());
      st.wall_force[w].assign(n, Vec3::Zero());
    }
    st.wall_position = {0.0, 0.0, 0.0};
    st.complete = false;
    return st;
  }
  auto vectors = [&](const std::string& name) { return unflatten(f.read_doubles(g + name), path + ":" + g + name); };
  Particles& p = st.particles;
  p.position = vectors("/particles/position");
  p.velocity = vectors("/particles/velocity");
  p.angular_velocity = vectors("/particles/angular_velocity");
  p.force = vectors("/particles/force");
  p.torque = vectors("/particles/torque");
  p.radius = f.read_doubles(g + "/particles/radius");
  p.mass = f.read_doubles(g + "/particles/mass");
  p.id = f.read_ints(g + "/particles/id");
  const std::size_t n = p.position.size();
  if (p.velocity.size() != n || p.radius.size() != n || p.mass.size() != n || p.id.size() != n)
    throw h5::Error(path + ": /checkpoint particle arrays differ in length (corrupt file)");
  for (std::size_t i = 0; i < n; ++i)
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() || !(p.radius[i] > 0))
      throw h5::Error(path + ": /checkpoint holds a non-finite state or a bad radius at particle " + std::to_string(i));
  st.position_at_build = vectors("/position_at_build");
  const auto first = f.read_ints(g + "/pairs/first");
  const auto second = f.read_ints(g + "/pairs/second");
  const auto shear = vectors("/pairs/shear");
  if (first.size() != second.size() || first.size() != shear.size())
    throw h5::Error(path + ": /checkpoint/pairs arrays differ in length (corrupt file)");
  for (std::size_t k = 0; k < first.size(); ++k)
    st.pair_history.push_back({static_cast<std::uint32_t>(first[k]), static_cast<std::uint32_t>(second[k]), shear[k]});
  const auto wall_position = f.read_doubles(g + "/walls/position");
  const auto wall_velocity = unflatten(f.read_doubles(g + "/walls/velocity"), "wall velocity");
  for (std::size_t w = 0; w < kWallCount; ++w) {
    const std::string name(kWallNames[w]);
    st.wall_shear[w] = vectors("/walls/" + name + "_shear");
    st.wall_force[w] = vectors("/walls/" + name + "_force");
    st.wall_position[w] = wall_position.at(w);
    st.wall_velocity[w] = wall_velocity.at(w);
  }
  st.time = f.read_double_attribute(g, "time");
  auto int_attr = [&](const char* name) { return f.read_ints_attribute(g, name).at(0); };
  st.step = int_attr("step");
  st.rebuilds = int_attr("rebuilds");
  return st;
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

namespace {

// The trajectory frames a checkpoint holds, those recorded before it was written (rows by bead
// id, NaN for a bead not yet poured), back as the protocol stored them: each frame with the
// beads poured by then, here in id order (the writer orders rows by id anyway).
std::vector<Frame> read_recorded_frames(const h5::File& f, const std::string& path) {
  const std::string p = "/particles/grains";
  std::vector<Frame> frames;
  if (!f.exists(p + "/position/value")) return frames;  // no frames recorded
  const std::vector<std::int64_t> steps = f.read_ints(p + "/position/step");
  const std::vector<double> times = f.read_doubles(p + "/position/time");
  std::vector<hsize_t> shape;
  const std::vector<double> position = f.read_doubles(p + "/position/value", &shape);
  if (shape.size() != 3 || shape[2] != 3 || shape[0] != steps.size() || times.size() != steps.size())
    throw h5::Error(path + ": /particles/grains/position is not [frames, N, 3] with a step and time per frame");
  const std::size_t count = shape[0], n = shape[1];
  const std::vector<double> radius = f.read_doubles(p + "/radius"), mass = f.read_doubles(p + "/mass");
  if (radius.size() != n || mass.size() != n) throw h5::Error(path + ": grain radius or mass does not match the frames");
  frames.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    Frame& frame = frames[k];
    frame.step = steps[k];
    frame.time = times[k];
    for (std::size_t id = 0; id < n; ++id) {
      const double* x = &position[(k * n + id) * 3];
      if (std::isnan(x[0])) continue;  // not poured yet
      frame.particles.position.emplace_back(x[0], x[1], x[2]);
      frame.particles.radius.push_back(radius[id]);
      frame.particles.mass.push_back(mass[id]);
      frame.particles.id.push_back(static_cast<std::int64_t>(id));
    }
  }
  // One field at a time, so that no more than one field of every frame is held twice.
  for (const char* name : {"velocity", "angular_velocity"}) {
    const std::vector<double> value = f.read_doubles(p + "/" + name + "/value");
    if (value.size() != position.size()) throw h5::Error(path + ": /particles/grains/" + name + " does not match position");
    for (std::size_t k = 0; k < count; ++k) {
      Particles& q = frames[k].particles;
      std::vector<Vec3>& out = std::string(name) == "velocity" ? q.velocity : q.angular_velocity;
      for (const std::int64_t id : q.id) {
        const double* v = &value[(k * n + static_cast<std::size_t>(id)) * 3];
        out.emplace_back(v[0], v[1], v[2]);
      }
    }
  }
  return frames;
}

}  // namespace

std::optional<SpooledFrames> spooled_frames(const std::string& checkpoint_path) {
  const h5::File f = h5::File::open_read(checkpoint_path);
  if (!f.exists("/checkpoint") || !f.has_attribute("/checkpoint", "spooled_frames")) return std::nullopt;
  if (!f.has_attribute("/checkpoint", "spool_token"))
    throw h5::Error(checkpoint_path + " comes from a development build whose frame spool cannot be resumed; "
                    "start the run afresh with dem run --force");
  return SpooledFrames{static_cast<std::size_t>(f.read_ints_attribute("/checkpoint", "spooled_frames").at(0)),
                       static_cast<std::uint64_t>(f.read_ints_attribute("/checkpoint", "spool_token").at(0))};
}

Protocol resume_protocol(const std::string& checkpoint_path) {
  const RunData run = read_run_file(checkpoint_path);
  const Scenario scenario = Scenario::resolve(run.scenario_toml, checkpoint_path, {});
  SimulationState state = read_final_state(checkpoint_path);
  h5::File f = h5::File::open_read(checkpoint_path);
  auto int_attr = [&](const char* name) { return f.read_ints_attribute("/checkpoint", name).at(0); };
  ProtocolPosition pos;
  pos.stage = static_cast<int>(int_attr("stage"));
  pos.stage_start_step = int_attr("stage_start_step");
  pos.inserted = int_attr("inserted");
  pos.rng_state = f.read_string("/checkpoint/rng_state");
  pos.batch_start_step = int_attr("batch_start_step");
  std::vector<std::size_t> batch_samples;
  for (std::int64_t k : f.read_ints("/checkpoint/batch_samples")) batch_samples.push_back(static_cast<std::size_t>(k));

  // A resumed protocol must not pour again from its packing: it continues where it was.
  Scenario fresh = scenario;
  fresh.initial_packing.clear();
  Protocol protocol(fresh);
  std::vector<StageRecord> stages;
  for (std::size_t k = 0; k < run.stage_names.size(); ++k)
    stages.push_back({run.stage_names[k], run.stage_end_steps[k], 0.0, run.stage_ended_by.at(k)});
  for (StageRecord& s : stages)
    for (std::size_t k = 0; k < run.sample_step.size(); ++k)
      if (run.sample_step[k] == s.end_step) s.end_time = run.sample_time[k];
  std::vector<Sample> samples;
  for (std::size_t k = 0; k < run.sample_step.size(); ++k) {
    Sample s;
    s.step = run.sample_step[k];
    s.time = run.sample_time[k];
    s.stage = static_cast<int>(run.sample_stage[k]);
    s.particles = std::llround(run.particle_count[k]);
    s.kinetic_energy_per_bead = run.kinetic_energy_per_bead[k];
    s.apparent_mass = run.apparent_mass[k];
    s.filling_mass = run.filling_mass[k];
    s.cylinder_force_z = run.cylinder_force_z[k];
    s.pair_coulomb_share = run.pair_coulomb_share[k];
    s.wall_coulomb_share = run.wall_coulomb_share[k];
    s.coordination = run.coordination[k];
    s.wall_velocity = run.wall_velocity[k];
    s.profile.sigma_zz = run.sigma_zz[k];
    s.profile.sigma_zz_kinetic = run.sigma_zz_kinetic[k];
    s.profile.volume_fraction = run.volume_fraction[k];
    s.profile.sigma_rr_wall = run.sigma_rr_wall[k];
    s.profile.tau_rz_wall = run.tau_rz_wall[k];
    s.profile.wall_mobilisation = run.wall_mobilisation[k];
    s.sigma_zz_cg = run.sigma_zz_cg[k];
    s.volume_fraction_cg = run.volume_fraction_cg[k];
    s.pair_histogram = run.pair_histogram[k];
    s.wall_histogram = run.wall_histogram[k];
    s.floor_coulomb_share = run.floor_coulomb_share[k];
    s.momentum_residual = run.momentum_residual[k];
    s.floor_stress_force = run.floor_stress_force[k];
    s.floor_stress_profile = run.floor_stress_profile[k];
    samples.push_back(std::move(s));
  }
  protocol.restore(state, pos, std::move(stages), std::move(samples),
                   read_recorded_frames(f, checkpoint_path), std::move(batch_samples));
  return protocol;
}

}  // namespace siloscope::dem

// /checkpoint: the full restart state of a run file, and the resume from it (see run_file.hpp).
#include <cmath>

#include "run_file_parts.hpp"
#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/run_file.hpp"

namespace siloscope::dem {

namespace detail {

// The full restart state, in the engine's internal order (bit-identical continuation).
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

}  // namespace detail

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

  // A resumed protocol does not start from its packing again: it continues where it was.
  Protocol protocol(scenario, ProtocolStart::kResumed);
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
                   detail::read_recorded_frames(f, checkpoint_path), std::move(batch_samples));
  return protocol;
}

}  // namespace siloscope::dem

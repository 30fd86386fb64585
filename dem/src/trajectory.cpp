// /particles/grains: the trajectory frames of a run file, written and read back (see
// run_file.hpp and the README's table).
#include <array>
#include <cmath>
#include <limits>

#include "run_file_parts.hpp"
#include "siloscope/dem/hdf5_file.hpp"

namespace siloscope::dem::detail {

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

}  // namespace siloscope::dem::detail

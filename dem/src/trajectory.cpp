// /particles/grains: the trajectory frames of a run file, written and read back (see
// run_file.hpp and the README's table).
//
// Laid out after H5MD 1.1 for a varying number of particles: every frame has N rows (N the
// beads of the last frame), row k holding bead k; `id` is a time-dependent element whose fill
// value (kAbsentId) marks the rows of beads not poured yet, whose position, velocity and spin
// rows are left unwritten (they read as 0). Beads get their ids in insertion order and none
// leaves, so the beads of a frame are rows 0 .. n-1: the XDMF sidecar reads that block.
#include <array>
#include <cmath>
#include <limits>

#include "run_file_parts.hpp"
#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/run_file_reader.hpp"

namespace siloscope::dem::detail {

namespace {

const std::string kGrains = "/particles/grains";

struct Field {
  const char* name;
  const char* unit;
  std::vector<Vec3> Particles::*values;
};
constexpr std::array<Field, 3> kFields = {
    {{"position", "d", &Particles::position},
     {"velocity", "d/tau", &Particles::velocity},
     {"angular_velocity", "1/tau", &Particles::angular_velocity}}};

void write_step_and_time(h5::File& f, const std::string& element,
                         const std::vector<std::int64_t>& steps, const std::vector<double>& times) {
  f.write(element + "/step", steps, {steps.size()});
  f.write(element + "/time", times, {times.size()});
  f.attribute(element + "/time", "unit", std::string("tau"));
}

}  // namespace

void write_frames(h5::File& f, const Protocol& protocol) {
  const std::vector<FrameView> frames = protocol.frames();
  if (frames.empty()) return;
  const hsize_t count = frames.size();
  const hsize_t n = frames.back().beads;
  std::vector<std::int64_t> steps;
  std::vector<double> times;
  for (const FrameView& fr : frames) steps.push_back(fr.step), times.push_back(fr.time);
  const std::string g = kGrains + "/";
  for (const Field& field : kFields) {
    write_step_and_time(f, g + field.name, steps, times);
    f.create(g + field.name + "/value", {count, n, 3}, false);
    f.attribute(g + field.name + "/value", "unit", std::string(field.unit));
  }
  write_step_and_time(f, g + "id", steps, times);
  f.create_ints(g + "id/value", {count, n}, kAbsentId);
  // Rows in id order, so a bead keeps its row whatever the internal sorting; one frame at a
  // time (a spooled frame is loaded into `scratch`, then its rows written).
  constexpr std::uint32_t kNotPoured = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> index_of_id;
  Particles scratch;
  for (hsize_t k = 0; k < count; ++k) {
    const Particles& p = protocol.frame_particles(frames[k], scratch);
    const hsize_t present = p.size();
    index_of_id.assign(n, kNotPoured);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (static_cast<hsize_t>(p.id[i]) < present)
        index_of_id[p.id[i]] = static_cast<std::uint32_t>(i);
    for (hsize_t id = 0; id < present; ++id)
      if (index_of_id[id] == kNotPoured)
        throw h5::Error("frame " + std::to_string(k) + " does not hold beads 0 to " +
                        std::to_string(present - 1) + " (bead " + std::to_string(id) +
                        " is missing): the trajectory layout needs them");
    for (const Field& field : kFields) {
      h5::SlabWriter<double> rows(f, g + field.name + "/value", present, 3, k);
      const std::vector<Vec3>& values = p.*field.values;
      for (hsize_t id = 0; id < present; ++id) {
        const Vec3& x = values[index_of_id[id]];
        rows.push({x.x(), x.y(), x.z()});
      }
      rows.finish();
    }
    std::vector<std::int64_t> ids(present);
    for (hsize_t id = 0; id < present; ++id) ids[id] = static_cast<std::int64_t>(id);
    f.write_slab(g + "id/value", {k, 0}, {1, present}, ids);
    if (k + 1 < count) continue;
    // Radius and mass per bead (row = id) from the last frame, which holds every bead.
    h5::SlabWriter<double> radius(f, g + "radius", n, 1), mass(f, g + "mass", n, 1);
    for (hsize_t b = 0; b < n; ++b) {
      radius.push({p.radius[index_of_id[b]]});
      mass.push({p.mass[index_of_id[b]]});
    }
    radius.finish();
    mass.finish();
    f.attribute(g + "radius", "unit", std::string("d"));
    f.attribute(g + "mass", "unit", std::string("m"));
  }
  f.make_group(g + "box");
  f.integer_attribute(g + "box", "dimension", 3);
  f.attribute(g + "box", "boundary", std::vector<std::string>{"none", "none", "none"});
}

// The trajectory frames a checkpoint holds, those recorded before it was written, back as the
// protocol stored them: each frame with the beads poured by then, in id order. A bead is
// absent from a frame where its `id` holds the fill value; files of run-file format 1 have a
// time-independent `id` and mark absent beads by NaN positions instead.
std::vector<Frame> read_recorded_frames(const h5::File& f, const std::string& path) {
  const std::string p = kGrains;
  std::vector<Frame> frames;
  if (!f.exists(p + "/position/value")) return frames;  // no frames recorded
  const std::vector<std::int64_t> steps = f.read_ints(p + "/position/step");
  const std::vector<double> times = f.read_doubles(p + "/position/time");
  std::vector<hsize_t> shape;
  const std::vector<double> position = f.read_doubles(p + "/position/value", &shape);
  if (shape.size() != 3 || shape[2] != 3 || shape[0] != steps.size() ||
      times.size() != steps.size())
    throw h5::Error(
        path + ": /particles/grains/position is not [frames, N, 3] with a step and time per frame");
  const std::size_t count = shape[0], n = shape[1];
  const std::vector<double> radius = f.read_doubles(p + "/radius"),
                            mass = f.read_doubles(p + "/mass");
  if (radius.size() != n || mass.size() != n)
    throw h5::Error(path + ": grain radius or mass does not match the frames");
  std::vector<std::int64_t> ids;
  std::optional<std::int64_t> absent;
  if (f.exists(p + "/id/value")) {
    std::vector<hsize_t> id_shape;
    ids = f.read_ints(p + "/id/value", &id_shape);
    absent = f.int_fill_value(p + "/id/value");
    if (id_shape.size() != 2 || id_shape[0] != count || id_shape[1] != n || !absent)
      throw h5::Error(path + ": /particles/grains/id/value is not [frames, N] with a fill value");
  }
  frames.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    Frame& frame = frames[k];
    frame.step = steps[k];
    frame.time = times[k];
    for (std::size_t row = 0; row < n; ++row) {
      const double* x = &position[(k * n + row) * 3];
      if (absent ? ids[k * n + row] == *absent : std::isnan(x[0])) continue;  // not poured yet
      if (absent && ids[k * n + row] != static_cast<std::int64_t>(row))
        throw h5::Error(path + ": frame " + std::to_string(k) + " holds bead " +
                        std::to_string(ids[k * n + row]) + " in row " + std::to_string(row) +
                        "; dem keeps bead k in row k");
      frame.particles.position.emplace_back(x[0], x[1], x[2]);
      frame.particles.radius.push_back(radius[row]);
      frame.particles.mass.push_back(mass[row]);
      frame.particles.id.push_back(static_cast<std::int64_t>(row));
    }
  }
  // One field at a time, so that no more than one field of every frame is held twice.
  for (const char* name : {"velocity", "angular_velocity"}) {
    const std::vector<double> value = f.read_doubles(p + "/" + name + "/value");
    if (value.size() != position.size())
      throw h5::Error(path + ": /particles/grains/" + name + " does not match position");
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

// Trajectory frames on disk during a run (see frame_spool.hpp).
#include "siloscope/dem/frame_spool.hpp"

#include <span>

namespace siloscope::dem {

namespace {
std::span<const double> flat(const std::vector<Vec3>& v) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));  // three contiguous doubles, no padding
  return {v.empty() ? nullptr : v.front().data(), 3 * v.size()};
}

std::vector<Vec3> vectors(const std::vector<double>& v) {
  std::vector<Vec3> out(v.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  return out;
}

// The spool is written once and read once, so HDF5's metadata cache needs no more than one
// frame's worth; left to adapt, it grows with the frames (~30 kB each at N = 20000).
void keep_metadata_cache_small(const h5::File& file) {
  H5AC_cache_config_t config;
  config.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  if (H5Fget_mdc_config(file.id(), &config) < 0) throw h5::Error("HDF5: reading the metadata cache settings of " + file.path());
  config.set_initial_size = true;
  config.initial_size = 256 * 1024;
  config.min_size = 128 * 1024;
  config.max_size = 256 * 1024;
  config.incr_mode = H5C_incr__off;
  config.flash_incr_mode = H5C_flash_incr__off;
  config.decr_mode = H5C_decr__off;
  if (H5Fset_mdc_config(file.id(), &config) < 0) throw h5::Error("HDF5: limiting the metadata cache of " + file.path());
}
}  // namespace

std::unique_ptr<FrameSpool> FrameSpool::create(const std::string& path) {
  std::unique_ptr<FrameSpool> spool(new FrameSpool(h5::File::create(path)));
  keep_metadata_cache_small(spool->file_);
  return spool;
}

std::unique_ptr<FrameSpool> FrameSpool::reopen(const std::string& path, std::size_t count) {
  std::unique_ptr<FrameSpool> spool(new FrameSpool(h5::File::open_write(path)));
  keep_metadata_cache_small(spool->file_);
  for (std::size_t k = 0; k < count; ++k) {
    const std::string g = group(k);
    if (!spool->file_.exists(g + "/position"))
      throw h5::Error(path + " holds " + std::to_string(k) + " trajectory frames, its checkpoint counts " +
                      std::to_string(count) + ": the spool does not belong to this checkpoint");
    std::vector<hsize_t> shape;
    spool->file_.read_doubles(g + "/radius", &shape);
    spool->entries_.push_back({spool->file_.read_ints_attribute(g, "step").at(0),
                               spool->file_.read_double_attribute(g, "time"), static_cast<std::size_t>(shape.at(0))});
  }
  // Frames recorded after the checkpoint: the resumed run records them again.
  for (std::size_t k = count; spool->file_.exists(group(k)); ++k) spool->file_.remove(group(k));
  return spool;
}

void FrameSpool::append(std::int64_t step, double time, const Particles& p) {
  const std::string g = group(entries_.size());
  const hsize_t n = p.size();
  file_.make_group(g);
  file_.attribute(g, "step", std::vector<std::int64_t>{step});
  file_.attribute(g, "time", time);
  file_.write(g + "/position", flat(p.position), {n, 3});
  file_.write(g + "/velocity", flat(p.velocity), {n, 3});
  file_.write(g + "/angular_velocity", flat(p.angular_velocity), {n, 3});
  file_.write(g + "/radius", p.radius, {n});
  file_.write(g + "/mass", p.mass, {n});
  file_.write(g + "/id", p.id, {n});
  entries_.push_back({step, time, p.size()});
}

const Particles& FrameSpool::load(std::size_t k, Particles& scratch) const {
  const std::string g = group(k);
  scratch = Particles{};
  scratch.position = vectors(file_.read_doubles(g + "/position"));
  scratch.velocity = vectors(file_.read_doubles(g + "/velocity"));
  scratch.angular_velocity = vectors(file_.read_doubles(g + "/angular_velocity"));
  scratch.radius = file_.read_doubles(g + "/radius");
  scratch.mass = file_.read_doubles(g + "/mass");
  scratch.id = file_.read_ints(g + "/id");
  return scratch;
}

}  // namespace siloscope::dem

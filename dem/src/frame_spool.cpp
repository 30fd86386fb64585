// Trajectory frames on disk during a run (see frame_spool.hpp).
#include "siloscope/dem/frame_spool.hpp"

#include <filesystem>
#include <random>

#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/run_file.hpp"

namespace siloscope::dem {

namespace fs = std::filesystem;

namespace {
// HDF5 has no unsigned 64-bit attribute in this wrapper: the token's bits travel as a signed one.
std::int64_t as_stored(std::uint64_t token) { return static_cast<std::int64_t>(token); }
}  // namespace

std::unique_ptr<FrameSpool> FrameSpool::create(const std::string& directory) {
  fs::remove_all(directory);
  fs::create_directories(directory);
  std::random_device entropy;  // only tells spools apart; the simulation's seed is not involved
  const std::uint64_t token = (static_cast<std::uint64_t>(entropy()) << 32) ^ entropy();
  return std::unique_ptr<FrameSpool>(new FrameSpool(directory, token));
}

std::unique_ptr<FrameSpool> FrameSpool::reopen(const std::string& directory, std::size_t count,
                                               std::uint64_t token) {
  std::unique_ptr<FrameSpool> spool(new FrameSpool(directory, token));
  for (std::size_t k = 0; k < count; ++k) {
    const std::string path = spool->file(k);
    if (!fs::exists(path))
      throw h5::Error("trajectory frame " + std::to_string(k) + " of the checkpoint's " + std::to_string(count) +
                      " is missing from " + directory + ": the run cannot be resumed with its frames");
    const h5::File f = h5::File::open_read(path);
    if (f.read_ints_attribute("/", "token").at(0) != as_stored(token))
      throw h5::Error(path + " belongs to another run than its checkpoint (the spool was replaced)");
    spool->entries_.push_back({f.read_ints_attribute("/", "step").at(0), f.read_double_attribute("/", "time"),
                               static_cast<std::size_t>(f.read_ints_attribute("/", "beads").at(0))});
  }
  // Frames recorded after the checkpoint (the last one perhaps half written): the resumed run
  // records them again.
  for (std::size_t k = count; fs::exists(spool->file(k)); ++k) fs::remove(spool->file(k));
  return spool;
}

void FrameSpool::append(std::int64_t step, double time, const Particles& p) {
  const std::size_t k = entries_.size();
  const hsize_t n = p.size();
  // Written under a temporary name and renamed once closed: a frame file that exists is whole.
  const std::string path = file(k), temporary = path + ".part";
  try {
    h5::File f = h5::File::create(temporary);
    f.attribute("/", "token", std::vector<std::int64_t>{as_stored(token_)});
    f.attribute("/", "step", std::vector<std::int64_t>{step});
    f.attribute("/", "time", time);
    f.attribute("/", "beads", std::vector<std::int64_t>{static_cast<std::int64_t>(n)});
    // Uncompressed: a frame is written once and read once, and soon.
    write_vectors(f, "/position", p.position, false);
    write_vectors(f, "/velocity", p.velocity, false);
    write_vectors(f, "/angular_velocity", p.angular_velocity, false);
    f.write("/radius", p.radius, {n});
    f.write("/mass", p.mass, {n});
    f.write("/id", p.id, {n});
    f.close();
  } catch (...) {
    std::error_code ignored;  // the write's own error is the one to report
    fs::remove(temporary, ignored);
    throw;
  }
  fs::rename(temporary, path);
  entries_.push_back({step, time, p.size()});
}

const Particles& FrameSpool::load(std::size_t k, Particles& scratch) const {
  const h5::File f = h5::File::open_read(file(k));
  scratch = Particles{};
  const std::string path = file(k);
  scratch.position = unflatten(f.read_doubles("/position"), path + ":/position");
  scratch.velocity = unflatten(f.read_doubles("/velocity"), path + ":/velocity");
  scratch.angular_velocity = unflatten(f.read_doubles("/angular_velocity"), path + ":/angular_velocity");
  scratch.radius = f.read_doubles("/radius");
  scratch.mass = f.read_doubles("/mass");
  scratch.id = f.read_ints("/id");
  return scratch;
}

}  // namespace siloscope::dem

// Trajectory frames spooled to an HDF5 file beside the run (RUN.h5.frames) as they are recorded,
// so that memory does not grow with the length of a trajectory; the run file copies them in at
// the end, one frame at a time. A checkpoint records how many frames the spool held; the resume
// reopens it and drops any recorded after that.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/protocol.hpp"

namespace siloscope::dem {

class FrameSpool final : public FrameStore {
 public:
  // A new, empty spool (an earlier one at `path` is replaced: it is scratch, not output).
  static std::unique_ptr<FrameSpool> create(const std::string& path);
  // The spool an interrupted run left, with its first `count` frames (those its checkpoint
  // counted); throws if it holds fewer.
  static std::unique_ptr<FrameSpool> reopen(const std::string& path, std::size_t count);

  void append(std::int64_t step, double time, const Particles& particles) override;
  const std::vector<Entry>& entries() const override { return entries_; }
  const Particles& load(std::size_t k, Particles& scratch) const override;
  bool persistent() const override { return true; }
  void flush() const override { file_.flush(); }
  const std::string& path() const { return file_.path(); }

 private:
  explicit FrameSpool(h5::File file) : file_(std::move(file)) {}
  static std::string group(std::size_t k) { return "/frames/" + std::to_string(k); }
  h5::File file_;
  std::vector<Entry> entries_;
};

}  // namespace siloscope::dem

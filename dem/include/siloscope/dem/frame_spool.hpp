// Trajectory frames spooled to disk as they are recorded, one small HDF5 file per frame in a
// directory beside the run (RUN.h5.frames/), so that memory grows with a trajectory's length by
// a few kB a frame (measured at N = 20000), not by the frame (1.9 MB there); the run file copies
// them in at the end, one at a time.
// A frame's file is complete once written and never opened for writing again, so a killed run
// loses at most the frame it was writing, and that one comes after its last checkpoint. The
// checkpoint records how many frames the spool held and the spool's token; the resume checks
// the token and drops the frames recorded after the checkpoint.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "siloscope/dem/protocol.hpp"

namespace siloscope::dem {

class FrameSpool final : public FrameStore {
 public:
  // A new, empty spool; an earlier one in `directory` is removed (it is scratch, not output:
  // the caller has made sure it belongs to no run that could still be resumed).
  static std::unique_ptr<FrameSpool> create(const std::string& directory);
  // The spool an interrupted run left, with the first `count` frames its checkpoint counted;
  // throws if a frame is missing or belongs to another run (another token).
  static std::unique_ptr<FrameSpool> reopen(const std::string& directory, std::size_t count,
                                            std::uint64_t token);

  void append(std::int64_t step, double time, const Particles& particles) override;
  const std::vector<Entry>& entries() const override { return entries_; }
  const Particles& load(std::size_t k, Particles& scratch) const override;
  bool persistent() const override { return true; }
  std::uint64_t token() const override { return token_; }
  const std::string& directory() const { return directory_; }

 private:
  FrameSpool(std::string directory, std::uint64_t token) : directory_(std::move(directory)), token_(token) {}
  std::string file(std::size_t k) const { return directory_ + "/" + std::to_string(k) + ".h5"; }
  std::string directory_;
  std::uint64_t token_;
  std::vector<Entry> entries_;
};

}  // namespace siloscope::dem

// What the run file's writer, checkpoint, trajectory and sidecar sources share (private to dem).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/protocol.hpp"

namespace siloscope::dem::detail {

// Removes the temporaries written so far unless committed: whatever fails, no part file stays.
class Temporaries {
 public:
  Temporaries() = default;
  Temporaries(const Temporaries&) = delete;
  Temporaries& operator=(const Temporaries&) = delete;
  ~Temporaries();
  // The temporary name under which `final_path` is written.
  const std::string& add(const std::string& final_path);
  // Renames every file into place, once all of them are whole.
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;
};

// True while a run's frames live in its spool (FrameSpool), not in what is being written.
bool frames_spooled(const Protocol& protocol);

// /particles/grains: the trajectory frames (trajectory.cpp), and back as the protocol stores
// them (for a resume; empty if the file holds none).
void write_frames(h5::File& f, const Protocol& protocol);
std::vector<Frame> read_recorded_frames(const h5::File& f, const std::string& path);

// /checkpoint: the full restart state (checkpoint.cpp).
void write_checkpoint(h5::File& f, const Protocol& protocol);

// The sidecars of `run_path` under the temporary names `files` gives them (sidecars.cpp).
void write_sidecars_to(Temporaries& files, const std::string& run_path, const Protocol& protocol);

}  // namespace siloscope::dem::detail

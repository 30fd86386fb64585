// Where a run's files live beside its run file RUN.h5: the sidecars, and the checkpoint and frame
// spool of a run that is not finished. Part of the run-file library (no engine).
#pragma once

#include <string>
#include <vector>

namespace siloscope::dem {

// RUN.xdmf, RUN.dump: `run_path` with its .h5 extension replaced (or `extension` appended).
std::string sidecar_path(const std::string& run_path, const std::string& extension);
// The run file and its sidecars' paths.
std::vector<std::string> output_paths(const std::string& run_path);

// Where a run writing `out` keeps its checkpoint, and its spooled frames, while it is not
// finished.
inline std::string checkpoint_path_for(const std::string& out) { return out + ".checkpoint"; }
inline std::string frame_spool_path_for(const std::string& out) { return out + ".frames"; }

}  // namespace siloscope::dem

// Paths of a run's files (see run_file_paths.hpp).
#include "siloscope/dem/run_file_paths.hpp"

#include <filesystem>

namespace siloscope::dem {

std::string sidecar_path(const std::string& run_path, const std::string& extension) {
  std::filesystem::path p(run_path);
  if (p.extension() == ".h5")
    p.replace_extension(extension);
  else
    p += extension;
  return p.string();
}

std::vector<std::string> output_paths(const std::string& run_path) {
  return {run_path, sidecar_path(run_path, ".xdmf"), sidecar_path(run_path, ".dump")};
}

}  // namespace siloscope::dem

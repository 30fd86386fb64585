// The fuzz input as a file: the readers take a path, so the bytes go to a temporary file first.
#pragma once

#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace siloscope::fuzz {

inline const std::string& input_file(const std::uint8_t* data, std::size_t size) {
  static const std::string path = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // as the CLIs do: errors arrive as exceptions
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir ? dir : "/tmp") + "/siloscope-fuzz-" + std::to_string(::getpid()) +
           ".h5";
  }();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) std::abort();
  return path;
}

}  // namespace siloscope::fuzz

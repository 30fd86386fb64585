// Fuzz target: the packing reader (initial.packing: a run file's final state or a bare H5MD
// packing), fed mutated run files and packings.
#include <cstddef>
#include <cstdint>

#include "h5_input.hpp"
#include "siloscope/dem/run_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = siloscope::fuzz::input_file(data, size);
  try {
    (void)siloscope::dem::read_final_state(path);
  } catch (const std::exception&) {
  }
  return 0;
}

// Fuzz target: the run-file reader (what compare reads) and the resume path (what `dem resume`
// reads: the checkpoint's spool record, its samples, state and frames), fed mutated run files.
#include <cstddef>
#include <cstdint>

#include "h5_input.hpp"
#include "siloscope/dem/run_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = siloscope::fuzz::input_file(data, size);
  try {
    const siloscope::dem::RunData run = siloscope::dem::read_run_file(path);
    for (const std::string& stage : run.stage_names) (void)run.last_sample_of(stage);
  } catch (const std::exception&) {
  }
  try {
    (void)siloscope::dem::spooled_frames(path);
    (void)siloscope::dem::resume_protocol(path);
  } catch (const std::exception&) {
  }
  return 0;
}

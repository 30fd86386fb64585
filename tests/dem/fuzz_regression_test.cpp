// Inputs the fuzz targets (tests/fuzz) found to crash a reader, kept in tests/fuzz/regressions/:
// each must now end in a clean error that names what is wrong.
#include <gtest/gtest.h>

#include <string>

#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/run_file.hpp"

using namespace siloscope::dem;

namespace {
std::string regression(const std::string& name) {
  return std::string(SILOSCOPE_FUZZ_REGRESSIONS) + "/" + name;
}
}  // namespace

// A bare packing whose position dataset claims [~1e12, N, 3] doubles (17 TB): the reader
// allocated that much before reading (out of memory); now the shape is refused first.
TEST(FuzzRegression, PackingClaimingMoreThanMemoryIsRefused) {
  try {
    (void)read_final_state(regression("packing_huge_shape.h5"));
    FAIL() << "read a packing of 17 TB";
  } catch (const h5::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/particles/grains/position/value"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("corrupt file"), std::string::npos) << e.what();
  }
}

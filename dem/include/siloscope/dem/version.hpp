// What a result depends on besides the scenario and the seed: the engine's results revision.
#pragma once

#include <string>
#include <string_view>

namespace siloscope::dem {

inline constexpr std::string_view kVersion = "0.1.0";
// Raised with every change that alters any bit of a result for the same scenario and seed (a
// speed-up that keeps the bits leaves it). `dem show` prints it and run files record it, so a
// case cached by an older engine is not taken for a result of this one (compare's case cache
// keys on the resolved scenario text, whose header names it).
//   1: up to 96abe7e
//   2: ecdee2a, the torque on a pair's partner formed from the lever (a_j - h)/r (round-off)
inline constexpr int kResultsRevision = 2;

// "dem 0.1.0, results revision 2": what `dem --version` prints and `dem show` heads its TOML with.
inline std::string version_line() {
  return "dem " + std::string(kVersion) + ", results revision " + std::to_string(kResultsRevision);
}

}  // namespace siloscope::dem

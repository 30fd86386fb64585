// Fuzz target: the scenario parser (TOML text and --set overrides). The input is the TOML text,
// then each NUL-separated piece after it one --set override ("key=value"). A scenario that
// resolves must round-trip through its own TOML form.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "siloscope/dem/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> pieces;
  std::size_t start = 0;
  while (true) {
    const auto nul = input.find('\0', start);
    pieces.push_back(
        input.substr(start, nul == std::string::npos ? std::string::npos : nul - start));
    if (nul == std::string::npos) break;
    start = nul + 1;
  }
  const std::string toml = pieces.front();
  pieces.erase(pieces.begin());
  std::string first;
  try {
    first = siloscope::dem::Scenario::resolve(toml, "fuzz.toml", pieces).to_toml();
  } catch (const std::exception&) {
    return 0;  // a clean error
  }
  // to_toml() promises a text that resolves to the same scenario.
  const std::string second = siloscope::dem::Scenario::resolve(first, "round-trip", {}).to_toml();
  if (second != first) std::abort();
  return 0;
}

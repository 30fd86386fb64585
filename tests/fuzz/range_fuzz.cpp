// Fuzz target: compare's range and list parser ("a..b", "a..b:step", "v1,v2,..."). A parse that
// succeeds gives between 1 and 100000 finite values, ascending for a range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "siloscope/compare/range.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const double default_step : {0.2, 1.0}) {
    std::vector<double> values;
    try {
      values = siloscope::compare::parse_range(text, default_step, "--mu");
    } catch (const std::exception&) {
      continue;  // a clean error
    }
    if (values.empty() || values.size() > 100000) std::abort();
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) std::abort();
      if (text.find("..") != std::string_view::npos && i > 0 && !(values[i] > values[i - 1]))
        std::abort();
    }
  }
  return 0;
}

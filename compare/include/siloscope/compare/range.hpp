// Parsing of the CLI's value lists: "a..b" or "a..b:step" (inclusive) and "v1,v2,...".
#pragma once

#include <string_view>
#include <vector>

namespace siloscope::compare {

// "0.2..1.0" (step default_step), "0.2..1.0:0.1", "0.2,0.5" or "0.4". The end of a range is
// included when it lies within 1e-9 steps of the grid. Throws std::invalid_argument naming
// `option` for a malformed number, a step <= 0, a range with no points (b < a), a non-finite
// value or a value listed twice.
std::vector<double> parse_range(std::string_view text, double default_step,
                                std::string_view option);

}  // namespace siloscope::compare

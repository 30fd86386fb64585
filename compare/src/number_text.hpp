// Numbers as text for compare's reports, figures and messages: one printf or to_chars rule per
// use, so every file that prints the same quantity prints it alike.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace siloscope::compare {

// printf's "%.*g" with `significant` digits; a non-finite value reads `nan_text` (the gnuplot
// data want "NaN", the HTML tables "n/a"), or printf's own text when nan_text is null.
inline std::string number_text(double v, int significant, const char* nan_text) {
  if (nan_text != nullptr && !std::isfinite(v)) return nan_text;
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", significant, v);
  return buffer;
}

// printf's "%.*f" with `digits` decimals, sized to the value (a large one is never cut short).
inline std::string fixed_text(double v, int digits) {
  const int n = std::snprintf(nullptr, 0, "%.*f", digits, v);
  std::string out(static_cast<std::size_t>(n), '\0');
  std::snprintf(out.data(), out.size() + 1, "%.*f", digits, v);
  return out;
}

// The shortest text that reads back as the same double (std::to_chars), for labels and errors
// that must name a value exactly as the user may type it.
inline std::string shortest_text(double v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

}  // namespace siloscope::compare

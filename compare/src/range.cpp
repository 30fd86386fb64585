// Value lists of the CLI (see range.hpp).
#include "siloscope/compare/range.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

#include "number_text.hpp"

namespace siloscope::compare {
namespace {

std::string quote(std::string_view option, std::string_view text) {
  return std::string(option) + " '" + std::string(text) + "'";
}

double number(std::string_view token, std::string_view option, std::string_view text) {
  while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
  while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
  double value = 0.0;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  if (token.empty() || ec != std::errc() || ptr != end)
    throw std::invalid_argument(quote(option, text) + ": '" + std::string(token) +
                                "' is not a number (use a..b, a..b:step or v1,v2,...)");
  if (!std::isfinite(value))
    throw std::invalid_argument(quote(option, text) + ": values must be finite");
  return value;
}

}  // namespace

std::vector<double> parse_range(std::string_view text, double default_step,
                                std::string_view option) {
  if (text.empty()) throw std::invalid_argument(std::string(option) + " is empty: give a..b or v1,v2");
  std::vector<double> values;
  const auto dots = text.find("..");
  if (dots == std::string_view::npos) {
    std::size_t start = 0;
    while (start <= text.size()) {
      const auto comma = text.find(',', start);
      const auto stop = comma == std::string_view::npos ? text.size() : comma;
      values.push_back(number(text.substr(start, stop - start), option, text));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    // A value listed twice would be a second, identical row of every table.
    for (std::size_t i = 1; i < values.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (values[j] == values[i])
          throw std::invalid_argument(quote(option, text) + ": " + shortest_text(values[i]) +
                                      " is listed twice; give each value once");
    return values;
  }
  const std::string_view rest = text.substr(dots + 2);
  const auto colon = rest.find(':');
  const double a = number(text.substr(0, dots), option, text);
  const double b = number(rest.substr(0, colon), option, text);
  const double step =
      colon == std::string_view::npos ? default_step : number(rest.substr(colon + 1), option, text);
  if (!(step > 0.0))
    throw std::invalid_argument(quote(option, text) + ": the step must be > 0");
  if (b < a)
    throw std::invalid_argument(quote(option, text) + ": the range has no points (end " +
                                shortest_text(b) + " below start " + shortest_text(a) +
                                "); write a..b with a <= b");
  const double span = (b - a) / step;
  // (Compared as a double first: a span of 1e300 steps, or an infinite one, has no long.)
  const auto count = span < 100000.0 ? static_cast<long>(std::floor(span + 1e-9)) + 1 : 100001;
  if (count > 100000)
    throw std::invalid_argument(quote(option, text) + ": more than 100000 points; raise the step");
  for (long i = 0; i < count; ++i) values.push_back(a + static_cast<double>(i) * step);
  // Land exactly on the end when it is on the grid (0.2..1.0:0.2 ends at 1.0, not 1.0000000002).
  if (std::abs(values.back() - b) <= 1e-9 * step) values.back() = b;
  return values;
}

}  // namespace siloscope::compare

// What an action's exception says, or "" when it throws none: for tests of error messages.
#pragma once

#include <exception>
#include <functional>
#include <string>

namespace siloscope::testing {

inline std::string error_text(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace siloscope::testing

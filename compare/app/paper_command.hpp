// `compare paper` (paper_command.cpp): argv[0] is "paper".
#pragma once

#include <string>

namespace siloscope::compare {
// Errors other than a bad command line are thrown; main's guarded() turns them into one line.
int paper_command(int argc, char** argv, const std::string& default_dem);
}  // namespace siloscope::compare

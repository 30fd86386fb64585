// `compare paper` (paper_command.cpp): argv[0] is "paper".
#pragma once

#include <string>

namespace siloscope::compare {
int paper_command(int argc, char** argv, const std::string& default_dem);
}

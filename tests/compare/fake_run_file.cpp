// fake_run_file SCENARIO OUT: writes OUT with only what identifies a run (the resolved scenario
// as dem run --threads 1 records it, and the results revision of the `dem show` header in
// SCENARIO, else this dem's), for the fake dem of the cache tests: a run file the cache checks,
// nothing simulated.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/scenario.hpp"
#include "siloscope/dem/version.hpp"

int main(int argc, char** argv) {
  namespace dem = siloscope::dem;
  if (argc != 3) {
    std::fprintf(stderr, "usage: fake_run_file SCENARIO OUT\n");
    return 2;
  }
  try {
    const dem::Scenario sc = dem::Scenario::from_file(argv[1], {"threads=1"});
    std::int64_t revision = dem::kResultsRevision;
    std::ifstream in(argv[1]);
    const std::string marker = "results revision ";
    for (std::string line; std::getline(in, line) && line.rfind('#', 0) == 0;)
      if (const auto pos = line.find(marker); pos != std::string::npos)
        revision = std::strtoll(line.c_str() + pos + marker.size(), nullptr, 10);
    dem::h5::File f = dem::h5::File::create(argv[2]);
    f.make_group("/h5md/creator");
    f.attribute("/h5md/creator", "results_revision", std::vector<std::int64_t>{revision});
    f.make_group("/parameters");
    f.write_string("/parameters/scenario_toml", sc.to_toml());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fake_run_file: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

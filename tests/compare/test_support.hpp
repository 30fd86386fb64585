// Helpers of the compare tests: scratch directories, the real dem, and a fake dem that records
// `run` invocations instead of simulating.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace siloscope::compare::testing {

inline std::filesystem::path scratch_dir(const std::string& name) {
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("siloscope-compare-" + name + "-" + std::to_string(rd()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string real_dem() { return SILOSCOPE_DEM_EXECUTABLE; }
inline std::string compare_executable() { return SILOSCOPE_COMPARE_EXECUTABLE; }

// A dem that only appends every call's arguments to `log` and succeeds: for checks that must end
// before compare calls dem at all.
inline std::filesystem::path write_recording_dem(const std::filesystem::path& dir,
                                                 const std::filesystem::path& log) {
  const auto path = dir / "recording-dem";
  std::ofstream out(path);
  out << "#!/bin/sh\necho \"$@\" >> '" << log.string() << "'\n";
  out.close();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

// A dem stand-in: `show` and `keys` go to the real dem; `run` appends its arguments to `log`,
// fails (exit 3) for a scenario with settle.max_time = 13, and otherwise writes a run file that
// holds only the scenario and results revision (fake_run_file) through a temporary name, as dem
// does; `resume RUN` logs too, writes RUN (of the scenario.toml beside it) and removes its
// checkpoint.
inline std::filesystem::path write_fake_dem(const std::filesystem::path& dir,
                                            const std::filesystem::path& log) {
  const auto path = dir / "fake-dem";
  std::ofstream out(path);
  out << "#!/bin/sh\n"
      << "case \"$1\" in\n"
      << "  run)\n"
      << "    echo \"$@\" >> '" << log.string() << "'\n"
      << "    if grep -q 'max_time = 13' \"$2\"; then echo 'dem: error: refused by the fake' >&2; "
         "exit 3; fi\n"
      << "    scenario=\"$2\"; out=''\n"
      << "    while [ $# -gt 0 ]; do if [ \"$1\" = --out ]; then out=\"$2\"; fi; shift; done\n"
      << "    '" << SILOSCOPE_FAKE_RUN_FILE
      << "' \"$scenario\" \"$out.tmp\" && mv \"$out.tmp\" \"$out\" ;;\n"
      << "  resume)\n"
      << "    echo \"$@\" >> '" << log.string() << "'\n"
      << "    '" << SILOSCOPE_FAKE_RUN_FILE
      << "' \"$(dirname \"$2\")/scenario.toml\" \"$2.tmp\" && mv \"$2.tmp\" \"$2\" && rm -f "
         "\"$2.checkpoint\" ;;\n"
      << "  *) exec '" << real_dem() << "' \"$@\" ;;\n"
      << "esac\n";
  out.close();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

inline std::size_t count_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) n += !line.empty();
  return n;
}

}  // namespace siloscope::compare::testing

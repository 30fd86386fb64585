// A DEM scenario: every setting of a run, its presets, its TOML file form and its validation.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "siloscope/dem/simulation.hpp"

namespace siloscope::dem {

// An input error: names the offending key and says how to fix it.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// All values in the dimensionless units of docs/physics.md: lengths in bead diameters d, masses in
// bead masses m, time in tau = sqrt(d/g), stress in m g / d^2.
struct Scenario {
  std::string preset = "landry";
  std::uint64_t seed = 1;
  int threads = 0;  // 0: OpenMP's default

  std::int64_t particle_count = 2000;
  double diameter = 1.0;
  double mass = 1.0;  // of one bead

  double silo_radius = 5.0;
  double mu_floor = 0.5;
  double mu_cylinder = 0.5;
  bool lid = false;
  double lid_height = 0.0;
  double mu_lid = 0.5;

  ContactParameters contact;  // from the preset unless overridden
  double dt = 1e-4;
  bool force_dt = false;
  double gravity = 1.0;

  double skin = 0.3;
  int sort_every = 20;

  double pour_z_bottom = 0.0;  // resolved: above the expected column unless given
  double pour_z_top = 0.0;     // resolved: tall enough for all beads in one batch unless given
  double pour_volume_fraction = 0.13;
  double pour_velocity = 0.0;  // initial downward speed of inserted beads
  int pour_max_attempts = 200;  // tries per bead before the insertion is declared impossible
  bool pour_settle_batches = false;  // batch filling: settle and record after every batch
  std::int64_t pour_batch_size = 0;  // beads per batch (0: as many as the region holds)

  double settle_ke_threshold = 1e-5;  // mean kinetic energy per bead, in m g d
  double settle_max_time = 150.0;
  double settle_check_interval = 0.5;

  std::string initial_packing;  // run file whose final state replaces the pour (empty: pour)

  std::string motion_wall = "none";  // none | cylinder | floor
  double motion_velocity = 0.001;
  double motion_duration = 0.0;
  double relax_time = 0.0;

  double output_interval = 1.0;  // time between observable samples
  double frame_interval = 0.0;   // time between particle frames (0: only the final state)
  double slab_thickness = 1.0;
  double cg_width = 1.0;  // width of the coarse-graining Gaussian
  double checkpoint_interval = 0.0;  // tau between checkpoints (0: only at the end or on a stop)

  // Applies defaults, the preset, then the file, then overrides, and validates the result.
  static Scenario resolve(const std::string& toml_text, const std::string& source_name,
                          const std::vector<std::string>& overrides);
  static Scenario from_file(const std::string& path, const std::vector<std::string>& overrides);

  // The resolved scenario as TOML (round-trips through resolve) and as key/value text pairs.
  std::string to_toml() const;
  std::map<std::string, std::string> flat() const;

  SimulationSettings simulation_settings() const;
  double contact_time() const;  // linear-spring estimate used to judge dt
  // Throws a ScenarioError naming the key unless every value lies in its domain: numbers
  // finite, durations and intervals at most kMaxStageSteps steps of time.dt.
  void validate() const;

  // 2^53: the largest step count a double holds exactly (durations / dt are rounded in it).
  static constexpr double kMaxStageSteps = 9007199254740992.0;
  // Peak resident memory per bead of a run, rounded up from the 941-950 B per particle measured
  // at N = 20000 (the end of a run, when the writer's buffers join the engine's arrays).
  static constexpr double kBytesPerBead = 1000.0;
  double memory_estimate() const;  // bytes at the peak of a run
};

// Memory the system can give this process now (MemAvailable of /proc/meminfo), in bytes.
double available_memory();
// Throws a ScenarioError naming particles.count if a run would need more than `available_bytes`.
void require_memory(const Scenario& s, double available_bytes);

// The scenario the CLI uses when none is given: a small silo that pours and settles in minutes.
std::string default_scenario_toml();

// One line per key: name, unit, meaning (for `dem keys`).
std::string scenario_keys_help();

}  // namespace siloscope::dem

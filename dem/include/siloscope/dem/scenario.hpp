// A DEM scenario: every setting of a run, its presets, its TOML file form and its validation,
// and its keys as typed objects (scenario_keys::mu_cylinder, ...) for programs that build or
// read scenarios. This header knows no Simulation: compare resolves scenarios through it.
#pragma once

#include <charconv>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "siloscope/dem/contact_law.hpp"

namespace siloscope::dem {

struct SimulationSettings;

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

  // Applies defaults, the preset, then the file, then overrides ("key=value", later ones win),
  // and validates the result.
  static Scenario resolve(const std::string& toml_text, const std::string& source_name,
                          const std::vector<std::string>& overrides);
  static Scenario from_file(const std::string& path, const std::vector<std::string>& overrides);
  // from_file, or with an empty path the embedded default (default_scenario_toml()).
  static Scenario load(const std::string& path, const std::vector<std::string>& overrides);

  // The resolved scenario as TOML (round-trips through resolve) and as key/value text pairs.
  std::string to_toml() const;
  std::map<std::string, std::string> flat() const;
  // What `dem show` prints: resolved_header() and to_toml(). compare's case keys hash this text,
  // so a change of engine results revision is a change of every key.
  std::string resolved_text() const;

  // The engine's settings for this scenario (defined with the engine, scenario_simulation.cpp).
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

// The first line of resolved_text(): "# " and version_line() (version.hpp).
std::string resolved_header();

// The wall motion.wall drags after settling.
enum class MovingWall { none, cylinder, floor };
std::string_view to_string(MovingWall wall);
std::optional<MovingWall> parse_moving_wall(std::string_view name);

// One scenario key: its TOML path, unit and meaning, where its value lives in a Scenario (of
// type Stored), and the domain of that value on its own (refuse: the reason a value is out of
// it, e.g. "must be positive", or nullptr; checks across keys are Scenario::validate's). Value is
// the type programs read and set it as (motion.wall is stored as its name, read as a MovingWall).
template <class Stored>
const char* any_value(const Stored&) {
  return nullptr;
}

template <class Stored, class Value = Stored>
struct ScenarioKey {
  const char* path;
  const char* unit;
  const char* help;
  Stored& (*field)(Scenario&);
  const char* (*refuse)(const Stored&) = any_value<Stored>;

  // The table of the TOML dem writes ("walls" of walls.mu_cylinder; empty for a top-level key)
  // and the key's name in it ("mu_cylinder").
  std::string_view table() const {
    const std::string_view p(path);
    const auto dot = p.rfind('.');
    return dot == std::string_view::npos ? std::string_view() : p.substr(0, dot);
  }
  std::string_view name() const {
    const std::string_view p(path);
    return p.substr(p.rfind('.') + 1);  // npos + 1 == 0: the whole path
  }

  Value of(const Scenario& s) const {
    const Stored& stored = field(const_cast<Scenario&>(s));
    if constexpr (std::is_same_v<Value, MovingWall>) {
      const std::optional<MovingWall> wall = parse_moving_wall(stored);
      if (!wall) throw ScenarioError(std::string(path) + " is '" + stored + "'");
      return *wall;
    } else {
      return stored;
    }
  }
  // The override ("path=text", as --set takes it) that gives the key this value; a double is
  // written in its shortest form that reads back to the same bits.
  std::string set(const Value& value) const {
    std::string text;
    if constexpr (std::is_same_v<Value, double>) {
      char buffer[32];
      text.assign(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
    } else if constexpr (std::is_same_v<Value, bool>) {
      text = value ? "true" : "false";
    } else if constexpr (std::is_same_v<Value, std::string>) {
      text = value;
    } else if constexpr (std::is_same_v<Value, MovingWall>) {
      text = to_string(value);
    } else {
      text = std::to_string(value);
    }
    return std::string(path) + "=" + text;
  }
};

// Every key of a scenario, in the order of `dem keys` and of the TOML dem writes.
namespace scenario_keys {
namespace domain {
inline const char* positive(const double& v) { return v > 0 ? nullptr : "must be positive"; }
inline const char* non_negative(const double& v) {
  return v >= 0 ? nullptr : "must be non-negative";
}
}  // namespace domain

inline constexpr ScenarioKey<std::string> preset{
    "preset", "", "contact preset: landry or paper (docs/physics.md)",
    [](Scenario& s) -> std::string& { return s.preset; }};
inline constexpr ScenarioKey<std::uint64_t> seed{
    "seed", "", "random seed of the insertion",
    [](Scenario& s) -> std::uint64_t& { return s.seed; }};
inline constexpr ScenarioKey<int> threads{
    "threads", "", "OpenMP threads (0: OpenMP default)",
    [](Scenario& s) -> int& { return s.threads; },
    [](const int& v) -> const char* {
      return v >= 0 ? nullptr : "must be 0 (OpenMP default) or positive";
    }};
inline constexpr ScenarioKey<std::int64_t> particle_count{
    "particles.count", "", "number of beads N",
    [](Scenario& s) -> std::int64_t& { return s.particle_count; },
    [](const std::int64_t& v) -> const char* {
      return v > 0 ? nullptr : "must be a positive number of beads";
    }};
inline constexpr ScenarioKey<double> diameter{
    "particles.diameter", "d", "bead diameter", [](Scenario& s) -> double& { return s.diameter; },
    [](const double& v) -> const char* {
      return v > 0 ? nullptr : "must be positive (it is the length unit: use 1)";
    }};
inline constexpr ScenarioKey<double> mass{
    "particles.mass", "m", "bead mass", [](Scenario& s) -> double& { return s.mass; },
    [](const double& v) -> const char* {
      return v > 0 ? nullptr : "must be positive (it is the mass unit: use 1)";
    }};
inline constexpr ScenarioKey<double> silo_radius{
    "silo.radius", "d", "cylinder radius R", [](Scenario& s) -> double& { return s.silo_radius; }};
inline constexpr ScenarioKey<bool> lid{"silo.lid", "", "close the top with a lid",
                                       [](Scenario& s) -> bool& { return s.lid; }};
inline constexpr ScenarioKey<double> lid_height{
    "silo.lid_height", "d", "height of the lid",
    [](Scenario& s) -> double& { return s.lid_height; }};
inline constexpr ScenarioKey<double> mu_floor{"walls.mu_floor", "", "bead-floor friction",
                                              [](Scenario& s) -> double& { return s.mu_floor; },
                                              domain::non_negative};
inline constexpr ScenarioKey<double> mu_cylinder{
    "walls.mu_cylinder", "", "bead-cylinder friction mu_w",
    [](Scenario& s) -> double& { return s.mu_cylinder; }, domain::non_negative};
inline constexpr ScenarioKey<double> mu_lid{"walls.mu_lid", "", "bead-lid friction",
                                            [](Scenario& s) -> double& { return s.mu_lid; },
                                            domain::non_negative};
inline constexpr ScenarioKey<double> contact_k_n{
    "contact.k_n", "m g/d", "normal stiffness",
    [](Scenario& s) -> double& { return s.contact.k_n; }, domain::positive};
inline constexpr ScenarioKey<double> contact_k_t{
    "contact.k_t", "m g/d", "tangential stiffness (default 2/7 k_n)",
    [](Scenario& s) -> double& { return s.contact.k_t; }, domain::non_negative};
inline constexpr ScenarioKey<double> contact_gamma_n{
    "contact.gamma_n", "1/tau", "normal damping",
    [](Scenario& s) -> double& { return s.contact.gamma_n; }, domain::non_negative};
inline constexpr ScenarioKey<double> contact_gamma_t{
    "contact.gamma_t", "1/tau", "tangential damping",
    [](Scenario& s) -> double& { return s.contact.gamma_t; }, domain::non_negative};
inline constexpr ScenarioKey<double> contact_mu{"contact.mu", "", "bead-bead friction",
                                                [](Scenario& s) -> double& { return s.contact.mu; },
                                                domain::non_negative};
inline constexpr ScenarioKey<double> dt{
    "time.dt", "tau", "time step", [](Scenario& s) -> double& { return s.dt; }, domain::positive};
inline constexpr ScenarioKey<bool> force_dt{"time.force_dt", "",
                                            "accept dt above 1/10 of the contact time",
                                            [](Scenario& s) -> bool& { return s.force_dt; }};
inline constexpr ScenarioKey<double> gravity{
    "time.gravity", "g", "gravitational acceleration (along -z)",
    [](Scenario& s) -> double& { return s.gravity; },
    [](const double& v) -> const char* {
      return v >= 0 ? nullptr : "must be 0 or positive (gravity points along -z)";
    }};
inline constexpr ScenarioKey<double> skin{
    "neighbor.skin", "d", "Verlet skin", [](Scenario& s) -> double& { return s.skin; },
    [](const double& v) -> const char* {
      return v > 0 ? nullptr : "must be positive (0.1 to 0.5 d is usual)";
    }};
inline constexpr ScenarioKey<int> sort_every{
    "neighbor.sort_every", "", "spatial re-sort every this many rebuilds (0: never)",
    [](Scenario& s) -> int& { return s.sort_every; },
    [](const int& v) -> const char* { return v >= 0 ? nullptr : "must be 0 (never) or positive"; }};
inline constexpr ScenarioKey<double> pour_z_bottom{
    "pour.z_bottom", "d", "bottom of the insertion region (default: above the expected column)",
    [](Scenario& s) -> double& { return s.pour_z_bottom; }};
inline constexpr ScenarioKey<double> pour_z_top{
    "pour.z_top", "d", "top of the insertion region (default: room for all beads at once)",
    [](Scenario& s) -> double& { return s.pour_z_top; }};
inline constexpr ScenarioKey<double> pour_volume_fraction{
    "pour.volume_fraction", "", "volume fraction of each inserted batch",
    [](Scenario& s) -> double& { return s.pour_volume_fraction; },
    [](const double& v) -> const char* {
      return v > 0 && v <= 0.6 ? nullptr
                               : "must lie in (0, 0.6]; random insertion jams far below 0.6, use "
                                 "about 0.13 as the paper does";
    }};
inline constexpr ScenarioKey<double> pour_velocity{
    "pour.velocity", "sqrt(g d)", "initial downward speed of inserted beads",
    [](Scenario& s) -> double& { return s.pour_velocity; }};
inline constexpr ScenarioKey<int> pour_max_attempts{
    "pour.max_attempts", "", "random tries per bead before the insertion fails",
    [](Scenario& s) -> int& { return s.pour_max_attempts; },
    [](const int& v) -> const char* { return v > 0 ? nullptr : "must be positive"; }};
inline constexpr ScenarioKey<bool> pour_settle_batches{
    "pour.settle_batches", "", "batch filling: settle and record (M_fill, M_app) after each batch",
    [](Scenario& s) -> bool& { return s.pour_settle_batches; }};
inline constexpr ScenarioKey<std::int64_t> pour_batch_size{
    "pour.batch_size", "", "beads per batch (0: as many as the region holds)",
    [](Scenario& s) -> std::int64_t& { return s.pour_batch_size; },
    [](const std::int64_t& v) -> const char* {
      return v >= 0 ? nullptr : "must be 0 (region capacity) or positive";
    }};
inline constexpr ScenarioKey<double> settle_ke_threshold{
    "settle.ke_threshold", "m g d", "quiescent when mean kinetic energy per bead is below this",
    [](Scenario& s) -> double& { return s.settle_ke_threshold; },
    [](const double& v) -> const char* {
      return v > 0 ? nullptr : "must be positive (in m g d per bead)";
    }};
inline constexpr ScenarioKey<double> settle_max_time{
    "settle.max_time", "tau", "give up settling after this long",
    [](Scenario& s) -> double& { return s.settle_max_time; }, domain::positive};
inline constexpr ScenarioKey<double> settle_check_interval{
    "settle.check_interval", "tau", "how often the kinetic energy is checked",
    [](Scenario& s) -> double& { return s.settle_check_interval; }, domain::positive};
inline constexpr ScenarioKey<std::string> initial_packing{
    "initial.packing", "", "run file whose final state is the starting packing (skips the pour)",
    [](Scenario& s) -> std::string& { return s.initial_packing; }};
inline constexpr ScenarioKey<std::string, MovingWall> motion_wall{
    "motion.wall", "", "wall dragged after settling: none, cylinder or floor",
    [](Scenario& s) -> std::string& { return s.motion_wall; },
    [](const std::string& v) -> const char* {
      return parse_moving_wall(v) ? nullptr : "must be none, cylinder or floor";
    }};
inline constexpr ScenarioKey<double> motion_velocity{
    "motion.velocity", "d/tau", "wall velocity along +z (negative: downward)",
    [](Scenario& s) -> double& { return s.motion_velocity; }};
inline constexpr ScenarioKey<double> motion_duration{
    "motion.duration", "tau", "how long the wall moves",
    [](Scenario& s) -> double& { return s.motion_duration; },
    [](const double& v) -> const char* {
      return v >= 0 ? nullptr : "must be 0 (no wall motion) or positive";
    }};
inline constexpr ScenarioKey<double> relax_time{
    "motion.relax_time", "tau", "relaxation after the wall stops",
    [](Scenario& s) -> double& { return s.relax_time; },
    [](const double& v) -> const char* {
      return v >= 0 ? nullptr : "must be 0 (no relaxation) or positive";
    }};
inline constexpr ScenarioKey<double> output_interval{
    "output.interval", "tau", "time between observable samples",
    [](Scenario& s) -> double& { return s.output_interval; }, domain::positive};
inline constexpr ScenarioKey<double> frame_interval{
    "output.frame_interval", "tau", "time between particle frames (0: final only)",
    [](Scenario& s) -> double& { return s.frame_interval; },
    [](const double& v) -> const char* {
      return v >= 0 ? nullptr : "must be 0 (final only) or positive";
    }};
inline constexpr ScenarioKey<double> slab_thickness{
    "output.slab_thickness", "d", "thickness of the stress-profile slabs",
    [](Scenario& s) -> double& { return s.slab_thickness; }, domain::positive};
inline constexpr ScenarioKey<double> cg_width{
    "output.cg_width", "d", "width of the coarse-graining Gaussian",
    [](Scenario& s) -> double& { return s.cg_width; },
    [](const double& v) -> const char* {
      return v > 0 ? nullptr : "must be positive (about one diameter)";
    }};
inline constexpr ScenarioKey<double> checkpoint_interval{
    "output.checkpoint_interval", "tau",
    "time between checkpoints (0: at the end and on Ctrl-C only)",
    [](Scenario& s) -> double& { return s.checkpoint_interval; },
    [](const double& v) -> const char* {
      return v >= 0 ? nullptr : "must be 0 (end only) or positive";
    }};

}  // namespace scenario_keys

}  // namespace siloscope::dem

// Scenario keys, presets, TOML parsing with unknown-key detection, and validation.
#include "siloscope/dem/scenario.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>
#include <toml.hpp>
#include <variant>

#include "siloscope/dem/column_analysis.hpp"
#include "siloscope/dem/version.hpp"

namespace siloscope::dem {
namespace {

using Ref = std::variant<double*, std::int64_t*, int*, std::uint64_t*, bool*, std::string*>;

// One row of the key table, for the code that handles every key alike (file, --set, TOML out).
struct Field {
  const char* key;
  const char* unit;
  const char* help;
  Ref (*bind)(Scenario&);
  // The key's own domain: the message naming the key, or empty when the value lies in it.
  std::string (*refusal)(const Scenario&);
};

template <const auto& key>
Field field() {
  return {key.path, key.unit, key.help, [](Scenario& s) -> Ref { return &key.field(s); },
          [](const Scenario& s) -> std::string {
            const char* why = key.refuse(key.field(const_cast<Scenario&>(s)));
            return why ? std::string(key.path) + " " + why : std::string();
          }};
}

// The one list of scenario keys: file keys, --set keys and the /parameters output all use it.
const std::vector<Field>& fields() {
  namespace k = scenario_keys;
  static const std::vector<Field> table = {
      field<k::preset>(),
      field<k::seed>(),
      field<k::threads>(),
      field<k::particle_count>(),
      field<k::diameter>(),
      field<k::mass>(),
      field<k::silo_radius>(),
      field<k::lid>(),
      field<k::lid_height>(),
      field<k::mu_floor>(),
      field<k::mu_cylinder>(),
      field<k::mu_lid>(),
      field<k::contact_k_n>(),
      field<k::contact_k_t>(),
      field<k::contact_gamma_n>(),
      field<k::contact_gamma_t>(),
      field<k::contact_mu>(),
      field<k::dt>(),
      field<k::force_dt>(),
      field<k::gravity>(),
      field<k::skin>(),
      field<k::sort_every>(),
      field<k::pour_z_bottom>(),
      field<k::pour_z_top>(),
      field<k::pour_volume_fraction>(),
      field<k::pour_velocity>(),
      field<k::pour_max_attempts>(),
      field<k::pour_settle_batches>(),
      field<k::pour_batch_size>(),
      field<k::settle_ke_threshold>(),
      field<k::settle_max_time>(),
      field<k::settle_check_interval>(),
      field<k::initial_packing>(),
      field<k::motion_wall>(),
      field<k::motion_velocity>(),
      field<k::motion_duration>(),
      field<k::relax_time>(),
      field<k::output_interval>(),
      field<k::frame_interval>(),
      field<k::slab_thickness>(),
      field<k::cg_width>(),
      field<k::checkpoint_interval>(),
  };
  return table;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

const Field& find_field(const std::string& key, const std::string& where) {
  for (const Field& f : fields())
    if (key == f.key) return f;
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const Field& f : fields()) {
    const std::size_t d = edit_distance(key, f.key);
    if (d < best_d) best_d = d, best = f.key;
  }
  std::string msg = "unknown scenario key '" + key + "' in " + where;
  if (best_d <= 3) msg += "; did you mean '" + best + "'?";
  msg += " (`dem keys` lists every key)";
  throw ScenarioError(msg);
}

void assign_from_toml(Scenario& s, const Field& f, const toml::value& v, const std::string& where) {
  const std::string key = f.key;
  auto fail = [&](const char* expected) {
    throw ScenarioError("scenario key '" + key + "' in " + where + " must be " + expected);
  };
  std::visit(
      [&](auto* target) {
        using T = std::remove_pointer_t<decltype(target)>;
        if constexpr (std::is_same_v<T, double>) {
          if (v.is_floating()) *target = v.as_floating();
          else if (v.is_integer()) *target = static_cast<double>(v.as_integer());
          else fail("a number");
        } else if constexpr (std::is_same_v<T, bool>) {
          if (!v.is_boolean()) fail("true or false");
          *target = v.as_boolean();
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (!v.is_string()) fail("a string");
          *target = v.as_string().str;
        } else {
          if (!v.is_integer()) fail("an integer");
          if constexpr (std::is_same_v<T, std::uint64_t>) {
            if (v.as_integer() < 0) fail("a non-negative integer");
          }
          *target = static_cast<T>(v.as_integer());
        }
      },
      f.bind(s));
}

void assign_from_text(Scenario& s, const Field& f, const std::string& text) {
  const std::string key = f.key;
  auto fail = [&](const char* expected) {
    throw ScenarioError("--set " + key + "=" + text + ": the value must be " + expected);
  };
  std::visit(
      [&](auto* target) {
        using T = std::remove_pointer_t<decltype(target)>;
        try {
          std::size_t used = 0;
          if constexpr (std::is_same_v<T, double>) {
            *target = std::stod(text, &used);
          } else if constexpr (std::is_same_v<T, bool>) {
            if (text == "true") *target = true;
            else if (text == "false") *target = false;
            else fail("true or false");
            used = text.size();
          } else if constexpr (std::is_same_v<T, std::string>) {
            *target = text;
            used = text.size();
          } else {
            const long long value = std::stoll(text, &used);
            if (std::is_same_v<T, std::uint64_t> && value < 0) fail("a non-negative integer");
            *target = static_cast<T>(value);
          }
          if (used != text.size()) fail(std::is_same_v<T, double> ? "a number" : "an integer");
        } catch (const std::logic_error&) {
          fail(std::is_same_v<T, double> ? "a number" : "an integer");
        }
      },
      f.bind(s));
}

void flatten(const toml::value& table, const std::string& prefix,
             std::vector<std::pair<std::string, toml::value>>& out) {
  for (const auto& [k, v] : table.as_table()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_table()) flatten(v, key, out);
    else out.emplace_back(key, v);
  }
}

std::string format_value(const Ref& ref) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        std::ostringstream os;
        if constexpr (std::is_same_v<T, double>) os << std::setprecision(17) << *p;
        else if constexpr (std::is_same_v<T, bool>) os << (*p ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::string>) os << std::quoted(*p);
        else os << *p;
        std::string text = os.str();
        if constexpr (std::is_same_v<T, double>) {
          // Keep TOML floats floats: 2 -> 2.0
          if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
        }
        return text;
      },
      ref);
}

void apply_preset(Scenario& s) {
  if (s.preset == "landry") {  // Silbert 2001, LAMMPS bench/in.chute
    s.contact = {2e5, 2.0 / 7.0 * 2e5, 50.0, 0.0, 0.5};
    s.dt = 1e-4;
  } else if (s.preset == "paper") {  // the paper, section 2
    s.contact = {4e5, 2.0 / 7.0 * 4e5, 100.0, 100.0, 0.5};
    s.dt = 1e-4;
  } else {
    throw ScenarioError("scenario key 'preset' is '" + s.preset + "'; use 'landry' or 'paper'");
  }
}

}  // namespace

Scenario Scenario::resolve(const std::string& toml_text, const std::string& source_name,
                           const std::vector<std::string>& overrides) {
  std::vector<std::pair<std::string, toml::value>> file_entries;
  try {
    std::istringstream in(toml_text);
    flatten(toml::parse(in, source_name), "", file_entries);
  } catch (const toml::exception& e) {
    throw ScenarioError("cannot parse " + source_name + ": " + e.what());
  }
  std::vector<std::pair<std::string, std::string>> set_entries;
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ScenarioError("--set '" + o + "' must have the form key=value");
    set_entries.emplace_back(o.substr(0, eq), o.substr(eq + 1));
  }

  // The preset decides the contact defaults, so it is read first (an override beats the file).
  Scenario s;
  for (const auto& [k, v] : file_entries)
    if (k == "preset") assign_from_toml(s, find_field(k, source_name), v, source_name);
  for (const auto& [k, v] : set_entries)
    if (k == "preset") s.preset = v;
  apply_preset(s);

  std::set<std::string> given;
  for (const auto& [k, v] : file_entries) {
    assign_from_toml(s, find_field(k, source_name), v, source_name);
    given.insert(k);
  }
  for (const auto& [k, v] : set_entries) {
    assign_from_text(s, find_field(k, "--set"), v);
    given.insert(k);
  }
  if (!given.count("contact.k_t")) s.contact.k_t = 2.0 / 7.0 * s.contact.k_n;

  // Pouring region: above the column expected at volume fraction 0.6, and at most max(10 d, 2 R)
  // tall, so beads arrive in batches that land gently (as LAMMPS fix pour does). One tall region
  // holding every bead (the paper's z = 280) drops a dense slug that rebounds and can lock the
  // wall friction the wrong way: a floor force above the weight (seen at N = 600, R = 3).
  const double bead = bead_volume(s.diameter);
  const double inner = s.silo_radius - 0.5 * s.diameter;
  const double column = s.particle_count * bead / (0.6 * M_PI * s.silo_radius * s.silo_radius);
  if (!given.count("pour.z_bottom")) s.pour_z_bottom = 1.15 * column + 2.0 * s.diameter;
  if (!given.count("pour.z_top") && inner > 0 && s.pour_volume_fraction > 0) {
    const double all_at_once =
        1.01 * s.particle_count * bead / (s.pour_volume_fraction * M_PI * inner * inner);
    const double cap = std::max(10.0 * s.diameter, 2.0 * s.silo_radius);
    s.pour_z_top = s.pour_z_bottom + std::max(s.diameter, std::min(all_at_once, cap));
  }
  if (s.lid && !given.count("silo.lid_height")) s.lid_height = s.pour_z_top + s.diameter;
  s.validate();
  return s;
}

Scenario Scenario::from_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw ScenarioError("cannot open scenario file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return resolve(text.str(), path, overrides);
}

Scenario Scenario::load(const std::string& path, const std::vector<std::string>& overrides) {
  return path.empty() ? resolve(default_scenario_toml(), "the embedded default", overrides)
                      : from_file(path, overrides);
}

double Scenario::contact_time() const { return linear_contact_time(contact, 0.5 * mass); }

double Scenario::memory_estimate() const {
  return kBytesPerBead * static_cast<double>(particle_count);
}

double available_memory() {
  // MemAvailable counts the page cache the kernel can drop; sysconf's free pages do not.
  std::ifstream meminfo("/proc/meminfo");
  std::string name, unit;
  double kilobytes = 0;
  while (meminfo >> name >> kilobytes >> unit)
    if (name == "MemAvailable:") return kilobytes * 1024.0;
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page)
                               : std::numeric_limits<double>::infinity();
}

void require_memory(const Scenario& s, double available_bytes) {
  const double needed = s.memory_estimate();
  if (needed <= available_bytes) return;
  std::ostringstream msg;
  msg << std::setprecision(3) << "particles.count = " << s.particle_count << " needs about "
      << needed / 1e9 << " GB of memory (" << static_cast<int>(Scenario::kBytesPerBead)
      << " B per bead) but " << available_bytes / 1e9 << " GB is available; at most "
      << static_cast<long long>(available_bytes / Scenario::kBytesPerBead) << " beads fit";
  throw ScenarioError(msg.str());
}

void Scenario::validate() const {
  auto require = [](bool ok, const std::string& msg) {
    if (!ok) throw ScenarioError(msg);
  };
  // Every number must be finite: an infinite duration or interval becomes a step count that
  // overflows (a stage of no steps, a sample at every step), an infinite speed a NaN state.
  {
    Scenario copy = *this;
    for (const Field& f : fields()) {
      const Ref ref = f.bind(copy);
      if (double* const* value = std::get_if<double*>(&ref))
        require(std::isfinite(**value), "scenario key '" + std::string(f.key) + "' is " +
                                            format_value(ref) + "; it must be a finite number");
    }
  }
  for (const Field& f : fields())
    if (const std::string why = f.refusal(*this); !why.empty()) throw ScenarioError(why);
  require(silo_radius > diameter,
          "silo.radius must exceed particles.diameter (beads must fit in the cylinder)");
  require(pour_z_top >= pour_z_bottom + diameter,
          "pour.z_top must exceed pour.z_bottom by at least one diameter");
  require(pour_z_bottom >= 0.5 * diameter, "pour.z_bottom must be above the floor");
  require(!lid || lid_height > pour_z_top, "silo.lid_height must be above pour.z_top");
  // Durations and intervals become step counts (Protocol::steps_of): each must fit the range in
  // which a double counts steps exactly, so that stages and their sums stay far inside int64.
  namespace k = scenario_keys;
  const std::pair<const char*, double> timed[] = {
      {k::settle_max_time.path, settle_max_time},
      {k::settle_check_interval.path, settle_check_interval},
      {k::motion_duration.path, motion_duration},
      {k::relax_time.path, relax_time},
      {k::output_interval.path, output_interval},
      {k::frame_interval.path, frame_interval},
      {k::checkpoint_interval.path, checkpoint_interval}};
  for (const auto& [key, value] : timed) {
    if (value / dt <= kMaxStageSteps) continue;
    std::ostringstream msg;
    msg << key << " = " << value << " tau is " << value / dt << " steps of time.dt = " << dt
        << " tau; the largest allowed is " << kMaxStageSteps * dt << " tau (2^53 steps)";
    throw ScenarioError(msg.str());
  }
  const double tc = contact_time();
  if (!force_dt && dt > tc / 10.0) {
    std::ostringstream msg;
    msg << "time.dt = " << dt << " is above 1/10 of the contact time " << tc
        << " tau for contact.k_n = " << contact.k_n << "; use time.dt <= " << tc / 10.0
        << " or set time.force_dt = true";
    throw ScenarioError(msg.str());
  }
}

std::string Scenario::to_toml() const {
  Scenario copy = *this;
  std::ostringstream out;
  std::string section;
  // Top-level keys first, then one table per section, in the order of the key list.
  for (const Field& f : fields()) {
    const std::string key = f.key;
    if (key.find('.') == std::string::npos) out << key << " = " << format_value(f.bind(copy)) << "\n";
  }
  for (const Field& f : fields()) {
    const std::string key = f.key;
    const auto dot = key.find('.');
    if (dot == std::string::npos) continue;
    const std::string sec = key.substr(0, dot);
    if (sec != section) out << "\n[" << sec << "]\n", section = sec;
    out << key.substr(dot + 1) << " = " << format_value(f.bind(copy)) << "\n";
  }
  return out.str();
}

std::map<std::string, std::string> Scenario::flat() const {
  Scenario copy = *this;
  std::map<std::string, std::string> out;
  for (const Field& f : fields()) out[f.key] = format_value(f.bind(copy));
  return out;
}

std::string scenario_keys_help() {
  // Columns as wide as their longest entry plus two spaces, so that no key runs into its unit.
  std::size_t key_width = 0, unit_width = 0;
  for (const Field& f : fields()) {
    key_width = std::max(key_width, std::strlen(f.key) + 2);
    unit_width = std::max(unit_width, std::strlen(f.unit) + 2);
  }
  std::ostringstream out;
  for (const Field& f : fields())
    out << std::left << std::setw(static_cast<int>(key_width)) << f.key
        << std::setw(static_cast<int>(unit_width)) << f.unit << f.help << "\n";
  return out.str();
}

std::string resolved_header() { return "# " + version_line(); }

std::string Scenario::resolved_text() const { return resolved_header() + "\n" + to_toml(); }

std::string_view to_string(MovingWall wall) {
  switch (wall) {
    case MovingWall::cylinder:
      return "cylinder";
    case MovingWall::floor:
      return "floor";
    default:
      return "none";
  }
}

std::optional<MovingWall> parse_moving_wall(std::string_view name) {
  for (MovingWall wall : {MovingWall::none, MovingWall::cylinder, MovingWall::floor})
    if (to_string(wall) == name) return wall;
  return std::nullopt;
}

std::string default_scenario_toml() {
  return R"(# Embedded default: a small silo, R = 3 d, filled to about 5 silo diameters (N = 1000), poured
# in batches and settled to a mean kinetic energy of 1e-5 m g d per bead.
preset = "landry"
seed = 1

[particles]
count = 1000

[silo]
radius = 3.0

[walls]
mu_floor = 0.5
mu_cylinder = 0.5

[pour]
volume_fraction = 0.3

[settle]
ke_threshold = 1e-5
max_time = 100.0
)";
}

}  // namespace siloscope::dem

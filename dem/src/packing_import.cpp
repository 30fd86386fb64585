// Readers for LAMMPS data files and LAMMPS/LIGGGHTS text dumps, and the packing writer.
#include "siloscope/dem/packing_import.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include "siloscope/dem/column_analysis.hpp"
#include "siloscope/dem/hdf5_file.hpp"
#include "siloscope/dem/scenario.hpp"
#include "siloscope/dem/version.hpp"

namespace siloscope::dem {
namespace fs = std::filesystem;

PackingFormat parse_packing_format(const std::string& name) {
  if (name == "lammps-data") return PackingFormat::LammpsData;
  if (name == "lammps-dump") return PackingFormat::LammpsDump;
  if (name == "liggghts-dump") return PackingFormat::LiggghtsDump;
  throw ScenarioError("--format '" + name + "': use lammps-data, lammps-dump or liggghts-dump");
}

const char* to_string(PackingFormat format) {
  switch (format) {
    case PackingFormat::LammpsData: return "lammps-data";
    case PackingFormat::LammpsDump: return "lammps-dump";
    case PackingFormat::LiggghtsDump: return "liggghts-dump";
  }
  return "?";
}

namespace {

class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw ScenarioError("cannot open " + path);
  }
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++number_;
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw ScenarioError(path_ + ":" + std::to_string(number_) + ": " + what);
  }
  std::vector<double> numbers(const std::string& line, std::size_t at_least) const {
    std::istringstream s(line.substr(0, line.find('#')));
    std::vector<double> out;
    std::string word;
    while (s >> word) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size()) fail("'" + word + "' is not a number");
      out.push_back(v);
    }
    if (out.size() < at_least)
      fail("expected at least " + std::to_string(at_least) + " numbers, found " + std::to_string(out.size()));
    return out;
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t number_ = 0;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::int64_t as_id(const LineReader& reader, double v) {
  if (!(v >= 1 && v == std::floor(v) && v < 9.0e15)) reader.fail("atom id " + std::to_string(v) + " is not a positive integer");
  return static_cast<std::int64_t>(v);
}

void sort_by_id(ForeignPacking& p, const std::string& path) {
  std::vector<std::size_t> order(p.id.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (p.id[order[k]] == p.id[order[k - 1]])
      throw ScenarioError(path + ": atom id " + std::to_string(p.id[order[k]]) + " appears twice");
  auto apply = [&](auto& v) {
    if (v.empty()) return;
    auto copy = v;
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = copy[order[k]];
  };
  apply(p.id), apply(p.position), apply(p.velocity), apply(p.angular_velocity), apply(p.radius),
      apply(p.density);
}

// LAMMPS data file, atom_style sphere: "Atoms # sphere" lines are
// id type diameter density x y z [ix iy iz]; "Velocities" lines are id vx vy vz wx wy wz.
ForeignPacking read_lammps_data(const std::string& path) {
  LineReader reader(path);
  std::string line;
  reader.next(line);  // the first line is a title
  std::optional<std::int64_t> atoms;
  std::string section;
  std::map<std::int64_t, std::size_t> index;
  ForeignPacking p;
  std::size_t velocities = 0;
  while (reader.next(line)) {
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (std::isalpha(static_cast<unsigned char>(t[0]))) {
      section = trim(t.substr(0, t.find('#')));
      if (section == "Atoms") {
        const auto hash = t.find('#');
        const std::string style = hash == std::string::npos ? "" : trim(t.substr(hash + 1));
        if (!style.empty() && style != "sphere")
          reader.fail("atom_style " + style + "; dem import reads atom_style sphere (per-atom diameter and density)");
        if (!atoms) reader.fail("the Atoms section comes before the header line 'N atoms'");
      }
      continue;
    }
    if (section.empty()) {
      const std::string header = t.substr(0, t.find('#'));
      if (header.find(" atoms") != std::string::npos && header.find("types") == std::string::npos) {
        const double n = reader.numbers(header.substr(0, header.find(" atoms")), 1)[0];
        if (!(n >= 0 && n == std::floor(n))) reader.fail("bad atom count");
        atoms = static_cast<std::int64_t>(n);
      }
      continue;
    }
    if (section == "Atoms") {
      const auto v = reader.numbers(t, 7);
      if (v.size() != 7 && v.size() != 10)
        reader.fail("an atom_style sphere line has 7 or 10 columns (id type diameter density x y z [ix iy iz]), this one " +
                    std::to_string(v.size()));
      const std::int64_t id = as_id(reader, v[0]);
      if (!index.emplace(id, p.id.size()).second) reader.fail("atom id " + std::to_string(id) + " appears twice");
      p.id.push_back(id);
      p.radius.push_back(0.5 * v[2]);
      p.density.push_back(v[3]);
      p.position.emplace_back(v[4], v[5], v[6]);
    } else if (section == "Velocities") {
      const auto v = reader.numbers(t, 4);
      if (v.size() != 4 && v.size() != 7)
        reader.fail("a Velocities line has id vx vy vz [wx wy wz], this one " + std::to_string(v.size()) + " columns");
      const auto it = index.find(as_id(reader, v[0]));
      if (it == index.end()) reader.fail("velocity of atom " + std::to_string(as_id(reader, v[0])) + ", which the Atoms section does not have");
      if (p.velocity.empty()) {
        p.velocity.assign(p.id.size(), Vec3::Zero());
        p.angular_velocity.assign(p.id.size(), Vec3::Zero());
      }
      p.velocity[it->second] = Vec3(v[1], v[2], v[3]);
      if (v.size() == 7) {
        p.angular_velocity[it->second] = Vec3(v[4], v[5], v[6]);
        p.has_angular_velocity = true;
      }
      ++velocities;
    }
  }
  if (!atoms) throw ScenarioError(path + ": no 'N atoms' header line (not a LAMMPS data file?)");
  if (static_cast<std::int64_t>(p.id.size()) != *atoms)
    throw ScenarioError(path + ": the header says " + std::to_string(*atoms) + " atoms, the Atoms section has " +
                        std::to_string(p.id.size()));
  if (velocities > 0 && velocities != p.id.size())
    throw ScenarioError(path + ": the Velocities section has " + std::to_string(velocities) + " of " +
                        std::to_string(p.id.size()) + " atoms");
  p.has_velocity = velocities > 0;
  if (!p.has_velocity) {
    p.velocity.assign(p.id.size(), Vec3::Zero());
    p.angular_velocity.assign(p.id.size(), Vec3::Zero());
  }
  sort_by_id(p, path);
  return p;
}

// LAMMPS `dump custom` (LIGGGHTS writes the same layout): snapshots of ITEM: TIMESTEP, NUMBER OF
// ATOMS, BOX BOUNDS and ATOMS with named columns; the last snapshot is the packing.
ForeignPacking read_dump(const std::string& path) {
  LineReader reader(path);
  std::string line;
  ForeignPacking last;
  bool any = false;
  while (reader.next(line)) {
    std::string t = trim(line);
    if (t.empty()) continue;
    if (t.rfind("ITEM: TIMESTEP", 0) != 0) reader.fail("expected 'ITEM: TIMESTEP' (not a LAMMPS/LIGGGHTS text dump?)");
    ForeignPacking p;
    if (!reader.next(line)) reader.fail("the file ends after ITEM: TIMESTEP");
    p.timestep = static_cast<std::int64_t>(reader.numbers(line, 1)[0]);
    if (!reader.next(line) || trim(line).rfind("ITEM: NUMBER OF ATOMS", 0) != 0) reader.fail("expected 'ITEM: NUMBER OF ATOMS'");
    if (!reader.next(line)) reader.fail("the file ends after ITEM: NUMBER OF ATOMS");
    const double n_value = reader.numbers(line, 1)[0];
    if (!(n_value >= 0 && n_value == std::floor(n_value))) reader.fail("bad atom count");
    const auto n = static_cast<std::size_t>(n_value);
    if (!reader.next(line) || trim(line).rfind("ITEM: BOX BOUNDS", 0) != 0) reader.fail("expected 'ITEM: BOX BOUNDS'");
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      if (!reader.next(line)) reader.fail("the file ends inside BOX BOUNDS");
      const auto b = reader.numbers(line, 2);
      lo[k] = b[0], hi[k] = b[1];
    }
    if (!reader.next(line) || trim(line).rfind("ITEM: ATOMS", 0) != 0) reader.fail("expected 'ITEM: ATOMS id ...'");
    std::istringstream names(trim(line).substr(11));
    std::map<std::string, std::size_t> column;
    std::string name;
    for (std::size_t k = 0; names >> name; ++k) column.emplace(name, k);
    auto find = [&](std::initializer_list<const char*> choices) -> std::optional<std::size_t> {
      for (const char* c : choices)
        if (auto it = column.find(c); it != column.end()) return it->second;
      return std::nullopt;
    };
    const auto id = find({"id"});
    if (!id) reader.fail("the ATOMS line has no 'id' column");
    std::optional<std::size_t> pos[3];
    bool scaled = false;
    const char* plain[3] = {"x", "y", "z"};
    const char* unwrapped[3] = {"xu", "yu", "zu"};
    const char* scaled_names[3] = {"xs", "ys", "zs"};
    for (int k = 0; k < 3; ++k) {
      pos[k] = find({plain[k], unwrapped[k]});
      if (!pos[k] && (pos[k] = find({scaled_names[k]}))) scaled = true;
      if (!pos[k]) reader.fail(std::string("the ATOMS line has no '") + plain[k] + "' column");
    }
    const auto radius = find({"radius"});
    const auto diameter = find({"diameter"});
    if (!radius && !diameter) reader.fail("the ATOMS line has neither 'radius' nor 'diameter' (dump custom ... radius)");
    const auto vx = find({"vx"}), vy = find({"vy"}), vz = find({"vz"});
    const auto wx = find({"omegax"}), wy = find({"omegay"}), wz = find({"omegaz"});
    const auto mass = find({"mass"});
    p.has_velocity = vx && vy && vz;
    p.has_angular_velocity = wx && wy && wz;
    for (std::size_t i = 0; i < n; ++i) {
      if (!reader.next(line)) reader.fail("the snapshot at step " + std::to_string(p.timestep) + " ends after " + std::to_string(i) + " of " + std::to_string(n) + " atoms");
      const auto v = reader.numbers(line, column.size());
      p.id.push_back(as_id(reader, v[*id]));
      Vec3 x(v[*pos[0]], v[*pos[1]], v[*pos[2]]);
      if (scaled)
        for (int k = 0; k < 3; ++k) x[k] = lo[k] + x[k] * (hi[k] - lo[k]);
      p.position.push_back(x);
      const double a = radius ? v[*radius] : 0.5 * v[*diameter];
      p.radius.push_back(a);
      p.velocity.push_back(p.has_velocity ? Vec3(v[*vx], v[*vy], v[*vz]) : Vec3::Zero());
      p.angular_velocity.push_back(p.has_angular_velocity ? Vec3(v[*wx], v[*wy], v[*wz]) : Vec3::Zero());
      if (mass) p.density.push_back(v[*mass] / (kBeadVolumePerDiameterCubed * 8.0 * a * a * a));
    }
    last = std::move(p);
    any = true;
  }
  if (!any) throw ScenarioError(path + ": no snapshot (an empty file?)");
  sort_by_id(last, path);
  return last;
}

}  // namespace

ForeignPacking read_foreign_packing(const std::string& path, PackingFormat format) {
  if (!fs::is_regular_file(path)) throw ScenarioError(path + ": no such file");
  return format == PackingFormat::LammpsData ? read_lammps_data(path) : read_dump(path);
}

ImportReport import_packing(const ForeignPacking& packing, const UnitConversion& units,
                            double silo_radius, const std::string& source, const std::string& out,
                            bool overwrite) {
  if (!(units.length > 0 && std::isfinite(units.length)))
    throw ScenarioError("--length-unit must be a positive number");
  if (!(units.gravity > 0 && std::isfinite(units.gravity)))
    throw ScenarioError("--gravity must be a positive number");
  if (!(silo_radius > 0 && std::isfinite(silo_radius)))
    throw ScenarioError("--silo-radius must be a positive number of bead diameters");
  if (out.empty() || fs::is_directory(out)) throw ScenarioError("--out '" + out + "' must name a file");
  if (fs::exists(out) && !overwrite)
    throw ScenarioError("output file '" + out + "' exists; pass --force to overwrite it");
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw ScenarioError("output directory '" + parent.string() + "' does not exist");

  const std::size_t n = packing.id.size();
  if (n == 0) throw ScenarioError(source + " holds no beads");
  const double velocity_unit = std::sqrt(units.gravity * units.length);
  std::vector<double> position, velocity, spin, radius;
  position.reserve(3 * n), velocity.reserve(3 * n), spin.reserve(3 * n), radius.reserve(n);
  ImportReport report;
  report.beads = n;
  report.has_velocity = packing.has_velocity;
  report.has_angular_velocity = packing.has_angular_velocity;
  report.diameter_min = INFINITY, report.diameter_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = packing.position[i] / units.length;
    const Vec3 v = packing.velocity[i] / velocity_unit;
    const Vec3 w = packing.angular_velocity[i] / velocity_unit * units.length;
    const double a = packing.radius[i] / units.length;
    const std::string bead = "bead id " + std::to_string(packing.id[i]);
    if (!(x.allFinite() && v.allFinite() && w.allFinite() && std::isfinite(a)))
      throw ScenarioError(source + ": " + bead + " has a non-finite position, velocity or spin");
    if (!(a > 0)) throw ScenarioError(source + ": " + bead + " has radius " + std::to_string(a) + " (must be > 0)");
    const double r = std::hypot(x.x(), x.y());
    const double tolerance = kWallOverlapTolerance * a;
    if (r + a > silo_radius + tolerance) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "%s lies outside the silo: its centre is at r = %.6g d, so it reaches r = %.6g d, "
                    "beyond --silo-radius %.6g d",
                    bead.c_str(), r, r + a, silo_radius);
      throw ScenarioError(source + ": " + text);
    }
    if (x.z() - a < -tolerance) {
      char text[160];
      std::snprintf(text, sizeof text, "%s lies below the floor: its centre is at z = %.6g d, its radius %.6g d",
                    bead.c_str(), x.z(), a);
      throw ScenarioError(source + ": " + text);
    }
    position.insert(position.end(), {x.x(), x.y(), x.z()});
    velocity.insert(velocity.end(), {v.x(), v.y(), v.z()});
    spin.insert(spin.end(), {w.x(), w.y(), w.z()});
    radius.push_back(a);
    report.top = std::max(report.top, x.z() + a);
    report.diameter_min = std::min(report.diameter_min, 2 * a);
    report.diameter_max = std::max(report.diameter_max, 2 * a);
  }
  if (!packing.density.empty()) {
    const auto [lo, hi] = std::minmax_element(packing.density.begin(), packing.density.end());
    if (!(*lo > 0) || *hi - *lo > 1e-9 * *hi)
      throw ScenarioError(source + ": grain densities range from " + std::to_string(*lo) + " to " +
                          std::to_string(*hi) + "; dem takes one grain density for all beads");
  }

  const std::string temporary = out + ".part." + std::to_string(::getpid());
  try {
    h5::File f = h5::File::create(temporary);
    const std::string g = "/particles/grains";
    const std::vector<hsize_t> frame{1, n, 3};
    f.make_group(g + "/position");
    f.make_group(g + "/velocity");
    f.make_group(g + "/angular_velocity");
    f.write(g + "/position/value", position, frame, true);
    f.write(g + "/velocity/value", velocity, frame, true);
    f.write(g + "/angular_velocity/value", spin, frame, true);
    const std::int64_t step = packing.timestep;
    const double time = 0.0;
    for (const char* field : {"position", "velocity", "angular_velocity"}) {
      f.write(g + "/" + field + "/step", std::span<const std::int64_t>(&step, 1), {1});
      f.write(g + "/" + field + "/time", std::span<const double>(&time, 1), {1});
    }
    f.write(g + "/radius", radius, {n}, true);
    f.write(g + "/id", packing.id, {n}, true);
    f.attribute(g + "/position", "unit", "d");
    f.attribute(g + "/velocity", "unit", "sqrt(g d)");
    f.attribute(g + "/angular_velocity", "unit", "sqrt(g/d)");
    f.attribute(g + "/radius", "unit", "d");
    f.make_group("/parameters");
    f.attribute("/parameters", "silo_radius", silo_radius);
    f.attribute("/parameters", "made_by", "dem import (" + std::string(kVersion) + ")");
    f.attribute("/parameters", "source", source);
    f.close();
  } catch (...) {
    std::error_code ec;
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, out);
  return report;
}

}  // namespace siloscope::dem

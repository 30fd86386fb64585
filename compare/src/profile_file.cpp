// Readers for external stress profiles (see profile_file.hpp).
#include "siloscope/compare/profile_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "siloscope/compare/ensemble.hpp"

namespace siloscope::compare {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> out;
  if (separator == ' ') {
    std::istringstream in(line);
    std::string word;
    while (in >> word) out.push_back(word);
    return out;
  }
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, separator)) out.push_back(trim(field));
  return out;
}

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw std::invalid_argument(path + ":" + std::to_string(line) + ": " + what);
}

double number(const std::string& path, std::size_t line, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) fail(path, line, "'" + text + "' is not a number");
  if (!std::isfinite(v)) fail(path, line, "'" + text + "' is not finite");
  return v;
}

// "# key = value" lines; known keys go into the profile unless the command line gave them.
void header_value(ExternalProfile& p, const std::string& path, std::size_t line, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) return;
  const std::string key = trim(text.substr(0, eq)), value = trim(text.substr(eq + 1));
  double* target = key == "radius" ? &p.radius : key == "rho" ? &p.rho : key == "mu_w" ? &p.mu_w
                   : key == "mu"   ? &p.mu     : nullptr;
  if (target) *target = number(path, line, value);
}

void apply_options(ExternalProfile& p, const ProfileFileOptions& o) {
  if (o.radius) p.radius = *o.radius;
  if (o.rho) p.rho = *o.rho;
  if (o.mu_w) p.mu_w = *o.mu_w;
  if (o.mu) p.mu = *o.mu;
}

ExternalProfile read_csv(const std::string& path, std::ifstream& in, const ProfileFileOptions& options) {
  ExternalProfile p;
  p.path = path;
  p.format = "csv";
  std::string line;
  std::size_t number_of_line = 0;
  std::map<std::string, std::size_t> column;
  std::size_t columns = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      header_value(p, path, number_of_line, t.substr(1));
      continue;
    }
    const std::vector<std::string> fields = split(t, ',');
    if (column.empty()) {
      for (std::size_t k = 0; k < fields.size(); ++k) column[fields[k]] = k;
      columns = fields.size();
      const bool h = column.count("h"), z = column.count("z");
      if (h == z)
        fail(path, number_of_line, "the header must name exactly one of 'h' (depth below the surface) and 'z' (height above the floor)");
      if (!column.count("sigma_zz")) fail(path, number_of_line, "the header has no 'sigma_zz' column");
      p.by_depth = h;
      continue;
    }
    if (fields.size() != columns)
      fail(path, number_of_line, std::to_string(fields.size()) + " fields where the header has " + std::to_string(columns));
    p.position.push_back(number(path, number_of_line, fields[column[p.by_depth ? "h" : "z"]]));
    p.sigma_zz.push_back(number(path, number_of_line, fields[column["sigma_zz"]]));
    if (column.count("sigma_zz_se")) p.sigma_zz_se.push_back(number(path, number_of_line, fields[column["sigma_zz_se"]]));
    if (column.count("phi")) p.phi.push_back(number(path, number_of_line, fields[column["phi"]]));
  }
  if (column.empty()) throw std::invalid_argument(path + ": no header row (h or z, sigma_zz, ...)");
  apply_options(p, options);
  return p;
}

// LAMMPS fix ave/chunk: three comment lines (the third names the columns: Chunk Coord1 Ncount
// VALUES...), then blocks of "Timestep Number-of-chunks Total-count" and one row per chunk.
ExternalProfile read_ave_chunk(const std::string& path, std::ifstream& in, const ProfileFileOptions& options) {
  ExternalProfile p;
  p.path = path;
  p.format = "lammps-ave-chunk";
  apply_options(p, options);
  if (!(p.radius > 0))
    throw std::invalid_argument(path + ": a LAMMPS chunk file does not say the silo radius: give --radius (in d)");
  if (options.stress_column.empty())
    throw std::invalid_argument(path + ": name the stress column with --stress-column (e.g. v_szz)");
  std::string line;
  std::size_t number_of_line = 0;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::size_t expected = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      const std::vector<std::string> words = split(t.substr(1), ' ');
      if (!words.empty() && words[0] == "Chunk") names = words;
      continue;
    }
    const std::vector<std::string> words = split(t, ' ');
    if (expected == 0) {
      if (words.size() != 3) fail(path, number_of_line, "expected a block header 'Timestep Number-of-chunks Total-count'");
      p.timestep = static_cast<std::int64_t>(number(path, number_of_line, words[0]));
      expected = static_cast<std::size_t>(number(path, number_of_line, words[1]));
      rows.clear();
      continue;
    }
    if (words.size() != names.size())
      fail(path, number_of_line, std::to_string(words.size()) + " columns where the header names " + std::to_string(names.size()));
    std::vector<double> row;
    for (const std::string& w : words) row.push_back(number(path, number_of_line, w));
    rows.push_back(std::move(row));
    if (rows.size() == expected) expected = 0;  // the block is complete; a later one replaces it
  }
  if (names.empty()) throw std::invalid_argument(path + ": no '# Chunk Coord1 Ncount ...' header line");
  if (expected != 0) throw std::invalid_argument(path + ": the last block ends after " + std::to_string(rows.size()) + " chunks");
  const auto find = [&](const std::string& name) -> std::size_t {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument(path + ": no column '" + name + "' (its columns: " + known + ")");
    }
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t coord = find("Coord1"), count = find("Ncount"), stress = find(options.stress_column);
  if (rows.size() < 2) throw std::invalid_argument(path + ": fewer than 2 chunks");
  const double dz = rows[1][coord] - rows[0][coord];
  if (!(dz > 0)) throw std::invalid_argument(path + ": Coord1 does not increase (a bin/1d z chunking, bins upwards)");
  for (std::size_t k = 1; k < rows.size(); ++k)
    if (std::abs(rows[k][coord] - rows[k - 1][coord] - dz) > 1e-9 * dz)
      throw std::invalid_argument(path + ": the bins are not evenly spaced at chunk " + std::to_string(k + 1));
  const double slab_volume = std::numbers::pi * p.radius * p.radius * dz;
  const double bead_volume = dem::bead_volume(1.0);
  for (const auto& row : rows) {
    p.position.push_back(row[coord]);
    const double total = options.chunk_value == ChunkValue::sum ? row[stress] : row[stress] * row[count];
    p.sigma_zz.push_back(total / slab_volume);
    p.phi.push_back(row[count] * bead_volume / slab_volume);
  }
  return p;
}

}  // namespace

ChunkValue parse_chunk_value(const std::string& text) {
  if (text == "sum") return ChunkValue::sum;
  if (text == "mean") return ChunkValue::mean;
  throw std::invalid_argument("--chunk-value '" + text + "': use sum (norm none) or mean (per bead)");
}

ExternalProfile read_profile_file(const std::string& path, const ProfileFileOptions& options) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open");
  std::string first;
  std::getline(in, first);
  in.seekg(0);
  ExternalProfile p = first.rfind("# Chunk-averaged data", 0) == 0 ? read_ave_chunk(path, in, options)
                                                                    : read_csv(path, in, options);
  if (p.position.size() < 3) throw std::invalid_argument(path + ": fewer than 3 rows");
  for (std::size_t k = 1; k < p.position.size(); ++k)
    if (!(p.position[k] > p.position[k - 1]))
      throw std::invalid_argument(path + ": " + (p.by_depth ? "h" : "z") + " must increase from row to row (row " +
                                  std::to_string(k + 1) + ")");
  if (p.by_depth && p.position.front() < 0) throw std::invalid_argument(path + ": a depth h below 0");
  if (!(p.radius > 0)) throw std::invalid_argument(path + ": no silo radius: give --radius or a '# radius = R' line");
  return p;
}

Ensemble make_profile_ensemble(const std::vector<ExternalProfile>& seeds, const EnsembleOptions& options) {
  if (seeds.empty()) throw std::invalid_argument("--profile needs at least one file");
  const ExternalProfile& first = seeds.front();
  for (const ExternalProfile& p : seeds) {
    if (p.by_depth != first.by_depth || p.position != first.position)
      throw std::invalid_argument(p.path + ": its rows differ from " + first.path +
                                  "'s; the seeds of one point share one grid of h or z");
    if (p.radius != first.radius || !(p.mu_w == first.mu_w || (std::isnan(p.mu_w) && std::isnan(first.mu_w))))
      throw std::invalid_argument(p.path + ": silo radius or mu_w differs from " + first.path);
    if (p.phi.empty() != first.phi.empty())
      throw std::invalid_argument(p.path + ": phi is given in some files and not in others");
  }
  if (!(first.mu_w > 0))
    throw std::invalid_argument(first.path + ": no wall friction: give --profile-mu-w or a '# mu_w = ...' line (k = R/(2 mu_w l) needs it)");
  Ensemble e;
  e.stage = "profile";
  e.radius = first.radius;
  e.mu_w = first.mu_w;
  e.mu_pp = std::isnan(first.mu) ? 0.5 : first.mu;
  e.gravity = 1.0;
  e.diameter = 1.0;
  e.bead_mass = 1.0;
  const std::size_t rows = first.position.size();
  const double spacing = (first.position.back() - first.position.front()) / static_cast<double>(rows - 1);
  // Heights above the floor: for depth files the deepest row's slab lies on the floor.
  const double column = first.by_depth ? first.position.back() + 0.5 * spacing : 0.0;
  std::vector<std::size_t> order(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    order[k] = first.by_depth ? rows - 1 - k : k;
    e.z.push_back(first.by_depth ? column - first.position[order[k]] : first.position[k]);
  }
  const double n = static_cast<double>(seeds.size());
  e.phi.assign(rows, 0.0);
  for (const ExternalProfile& p : seeds) {
    std::vector<double> zz(rows), phi(rows);
    for (std::size_t k = 0; k < rows; ++k) {
      zz[k] = p.sigma_zz[order[k]];
      if (!p.phi.empty()) phi[k] = p.phi[order[k]];
    }
    double surface = column;
    if (!first.by_depth) {
      if (p.phi.empty())
        throw std::invalid_argument(p.path + ": with heights z the free surface comes from phi: add a phi column, or give depths h");
      surface = dem::free_surface(e.z, phi, options.surface_fraction, e.diameter).z;
    }
    for (std::size_t k = 0; k < rows; ++k) e.phi[k] += phi[k] / n;
    e.sigma_zz_seeds.push_back(std::move(zz));
    e.sigma_rr_seeds.emplace_back(rows, 0.0);  // no wall stresses: f and k_meas unknown
    e.tau_rz_seeds.emplace_back(rows, 0.0);
    e.z_surface_seeds.push_back(surface);
    e.sources.push_back(p.path);
  }
  reduce_seeds(e);
  const double grain = dem::grain_density(1.0, 1.0);
  if (!first.phi.empty()) {
    e.phi_bulk = dem::free_surface(e.z, e.phi, options.surface_fraction, e.diameter).phi_bulk;
    e.rho = std::isnan(first.rho) ? e.phi_bulk * grain : first.rho;
  } else {
    if (std::isnan(first.rho))
      throw std::invalid_argument(first.path + ": no density: give --profile-rho, a '# rho = ...' line or a phi column");
    e.rho = first.rho;
    e.phi_bulk = e.rho / grain;
    e.phi.assign(rows, e.phi_bulk);
  }
  // The floor's load from the bottom slab's stress, the filling mass from the density.
  const double area = std::numbers::pi * e.radius * e.radius;
  e.m_app = area * e.sigma_zz.front();
  for (std::size_t k = 0; k < rows; ++k)
    if (e.z_surface - e.z[k] > -0.5 * spacing) e.m_fill += area * spacing * e.phi[k] * grain;
  return e;
}

}  // namespace siloscope::compare

// The reduced-scale reference study and the default sweep's agreement with it (see
// reference_study.hpp).
#include "siloscope/compare/reference_study.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "number_text.hpp"
#include "siloscope/compare/default_scenario.hpp"
#include "siloscope/compare/paper_plan.hpp"
#include "siloscope/dem/column_analysis.hpp"
#include "siloscope/dem/scenario.hpp"

namespace siloscope::compare {

// Generated at configure time from data/paper/reduced/fig5/table.csv (compare/CMakeLists.txt).
const char* embedded_reduced_scale_table();

namespace {

// One CSV record: fields split at commas outside double quotes; "" inside quotes is a quote.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

double number_field(const std::string& text, const std::string& column, std::size_t row) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
    if (text == "nan") return std::nan("");
  }
  throw std::invalid_argument("reference table row " + std::to_string(row) + ": column '" + column +
                              "' is '" + text + "', not a number");
}

// As the table prints its numbers ("%.6g"): 0.6 rather than 0.6000000000000001, 0.0002.
std::string g(double v) { return number_text(v, 6, nullptr); }

bool same_mu(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b)); }

std::string verdict_phrase(const std::string& verdict, const std::string& leaning) {
  return verdict == "undecided" && !leaning.empty() ? verdict + " (leans " + leaning + ")"
                                                    : verdict;
}

}  // namespace

std::vector<ReferenceVerdict> parse_reference_table(const std::string& csv_text) {
  std::istringstream in(csv_text);
  std::string line;
  std::map<std::string, std::size_t> column;
  std::vector<ReferenceVerdict> out;
  std::size_t row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = csv_fields(line);
    if (column.empty()) {
      for (std::size_t i = 0; i < f.size(); ++i) column[f[i]] = i;
      for (const char* needed : {"mu_w", "seeds", "verdict", "leaning", "deviation_rms",
                                 "deviation_rms_low", "deviation_rms_high"})
        if (!column.count(needed))
          throw std::invalid_argument(std::string("reference table: no column '") + needed + "'");
      continue;
    }
    ++row;
    if (f.size() != column.size())
      throw std::invalid_argument("reference table row " + std::to_string(row) + ": " +
                                  std::to_string(f.size()) + " fields, the header has " +
                                  std::to_string(column.size()));
    const auto at = [&](const char* name) { return f[column.at(name)]; };
    ReferenceVerdict r;
    r.mu_w = number_field(at("mu_w"), "mu_w", row);
    r.seeds = static_cast<int>(number_field(at("seeds"), "seeds", row));
    r.verdict = at("verdict");
    r.leaning = at("leaning");
    r.deviation_rms = {number_field(at("deviation_rms"), "deviation_rms", row),
                       number_field(at("deviation_rms_low"), "deviation_rms_low", row),
                       number_field(at("deviation_rms_high"), "deviation_rms_high", row)};
    out.push_back(r);
  }
  return out;
}

const std::vector<ReferenceVerdict>& reduced_scale_verdicts() {
  static const std::vector<ReferenceVerdict> table =
      parse_reference_table(embedded_reduced_scale_table());
  return table;
}

std::string agreement(const Assessment& here, const ReferenceVerdict& there) {
  if (here.verdict == there.verdict) return "agrees";
  if ((here.verdict == "undecided" && here.leaning == there.verdict) ||
      (there.verdict == "undecided" && there.leaning == here.verdict))
    return "leans the same way";
  return "differs";
}

std::vector<std::string> reference_lines(const std::vector<PointResult>& rows,
                                         const std::vector<ReferenceVerdict>& reference,
                                         const std::vector<std::string>& setup_differences) {
  std::vector<std::string> parts;
  int agree = 0, compared = 0;
  for (const PointResult& p : rows) {
    const auto match =
        std::find_if(reference.begin(), reference.end(),
                     [&](const ReferenceVerdict& r) { return same_mu(r.mu_w, p.mu_w); });
    if (match == reference.end()) continue;
    const Assessment& a = p.analysis.assessment;
    const std::string how = agreement(a, *match);
    ++compared;
    if (how == "agrees") ++agree;
    parts.push_back("mu_w " + g(p.mu_w) + " " + how + " (here " +
                    verdict_phrase(a.verdict, a.leaning) + "; there " +
                    verdict_phrase(match->verdict, match->leaning) + ", RMS " +
                    fixed_text(100 * match->deviation_rms.value, 1) + "% [" +
                    fixed_text(100 * match->deviation_rms.low, 1) + ", " +
                    fixed_text(100 * match->deviation_rms.high, 1) + "], " +
                    std::to_string(match->seeds) + " seeds)");
  }
  if (compared == 0) return {};
  std::string line =
      "against the paper's protocol at the reduced scale (compare paper --figure 5 "
      "--scale reduced; data/paper/reduced/fig5): ";
  for (std::size_t i = 0; i < parts.size(); ++i) line += (i ? "; " : "") + parts[i];
  std::vector<std::string> lines{line};
  if (agree < compared && !setup_differences.empty()) {
    std::string why = "where they differ, the set-ups do: ";
    for (std::size_t i = 0; i < setup_differences.size(); ++i)
      why += (i ? "; " : "") + setup_differences[i];
    lines.push_back(why + " (here against there; docs/convergence.md)");
  }
  return lines;
}

std::vector<std::string> embedded_default_against_reduced_scale() {
  const dem::Scenario here = dem::Scenario::resolve(default_base_scenario(), "embedded", {});
  const PaperScale there = paper_scale("reduced");
  const double fill = here.particle_count * dem::bead_volume(here.diameter) /
                      (0.6 * M_PI * here.silo_radius * here.silo_radius) / (2 * here.silo_radius);
  const double travel = here.motion_velocity * here.motion_duration;
  return {
      "R/d " + g(here.silo_radius) + " against " + g(there.radius / there.d_mu),
      "contact preset " + here.preset + " against paper",
      "dt " + g(here.dt) + " against " + g(kDtTau) + " tau",
      "filled to " + fixed_text(fill, 1) + " against " + g(there.fill_diameters) +
          " silo diameters",
      "poured at volume fraction " + g(here.pour_volume_fraction) +
          " just above the column against " + g(there.pour_fraction) +
          " from z = " + g(there.drop_height / there.d_mu) + " d",
      "settled to " + g(here.settle_ke_threshold) + " (or " + g(here.settle_max_time) +
          " tau) against " + g(there.ke_threshold) + " m g d per bead",
      "wall at " + g(here.motion_velocity) + " d/tau for " + g(travel) + " d against " +
          g(there.velocity) + " d/tau for " + g(there.travel) + " d",
  };
}

}  // namespace siloscope::compare

// Sweep planning (see sweep.hpp).
#include "siloscope/compare/sweep.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <toml.hpp>

#include "number_text.hpp"

namespace siloscope::compare {
namespace {

toml::value find_value(const std::string& toml_text, const std::string& table,
                       const std::string& key) {
  std::istringstream in(toml_text);
  const toml::value root = toml::parse(in, "resolved scenario");
  const std::string name = table.empty() ? key : table + "." + key;
  try {
    return table.empty() ? toml::find(root, key) : toml::find(root, table, key);
  } catch (const std::exception&) {
    throw std::runtime_error("the resolved scenario has no key " + name +
                             " (is the dem executable older than compare?)");
  }
}

}  // namespace

std::string_view to_string(Scaling scaling) {
  return scaling == Scaling::similarity ? "similarity" : "fixed-material";
}

Scaling parse_scaling(std::string_view name) {
  if (name == "similarity") return Scaling::similarity;
  if (name == "fixed-material") return Scaling::fixed_material;
  throw std::invalid_argument("--scaling '" + std::string(name) +
                              "': use similarity or fixed-material");
}

std::string_view to_string(PackingMode mode) {
  switch (mode) {
    case PackingMode::shared:
      return "shared";
    case PackingMode::own:
      return "own";
    default:
      return "auto";
  }
}

PackingMode parse_packing_mode(std::string_view name) {
  if (name == "auto") return PackingMode::automatic;
  if (name == "shared") return PackingMode::shared;
  if (name == "own") return PackingMode::own;
  throw std::invalid_argument("--packing '" + std::string(name) + "': use auto, shared or own");
}

double scenario_number(const std::string& toml_text, const std::string& table,
                       const std::string& key) {
  const toml::value v = find_value(toml_text, table, key);
  if (v.is_floating()) return v.as_floating();
  if (v.is_integer()) return static_cast<double>(v.as_integer());
  throw std::runtime_error("scenario key " + (table.empty() ? key : table + "." + key) +
                           " is not a number");
}

double scenario_number(const std::string& toml_text, const dem::ScenarioKey<double>& key) {
  return scenario_number(toml_text, std::string(key.table()), std::string(key.name()));
}

std::string scenario_string(const std::string& toml_text, const std::string& table,
                            const std::string& key) {
  const toml::value v = find_value(toml_text, table, key);
  if (!v.is_string())
    throw std::runtime_error("scenario key " + (table.empty() ? key : table + "." + key) +
                             " is not a string");
  return v.as_string().str;
}

SweepPlan plan_sweep(const CaseCache& cache, const SweepOptions& options) {
  if (options.mu_w.empty()) throw std::invalid_argument("--mu gives no wall friction");
  if (options.diameters.empty()) throw std::invalid_argument("--d gives no bead diameter");
  if (options.seeds < 1)
    throw std::invalid_argument("--seeds " + std::to_string(options.seeds) + ": need at least 1");
  for (double mu : options.mu_w)
    if (!(mu >= 0.0))
      throw std::invalid_argument("--mu " + shortest_text(mu) + ": mu_w must be >= 0");

  namespace keys = dem::scenario_keys;
  std::vector<std::string> common;
  if (options.preset) common.push_back(keys::preset.set(*options.preset));
  common.insert(common.end(), options.dem_sets.begin(), options.dem_sets.end());
  const dem::Scenario base = cache.scenario(common);

  SweepPlan plan;
  plan.radius_fixed = options.radius_fixed.value_or(base.silo_radius);
  plan.count_fixed = options.count_fixed.value_or(static_cast<double>(base.particle_count));
  const bool motion =
      keys::motion_wall.of(base) != dem::MovingWall::none && base.motion_duration > 0.0;
  const bool relax = base.relax_time > 0.0;
  plan.stage = options.before_motion || !motion ? dem::Stage::settle
               : relax                          ? dem::Stage::relax
                                                : dem::Stage::motion;

  switch (options.packing) {
    case PackingMode::own:
      plan.packing_note = "every case pours its own packing (--packing own)";
      break;
    case PackingMode::shared:
      plan.shared_packing = true;
      break;
    case PackingMode::automatic:
      if (plan.stage == dem::Stage::settle)
        plan.packing_note = "every case pours its own packing (profiles before wall motion)";
      else
        plan.shared_packing = true;
      break;
  }
  const double packing_mu = options.packing_mu_w.value_or(base.mu_cylinder);
  if (plan.shared_packing)
    plan.packing_note = "all mu_w start from one poured packing per (d, seed), poured at mu_w = " +
                        shortest_text(packing_mu);

  const dem::ContactParameters& contact = base.contact;

  // The keys fixed by the bead size and seed, shared by a packing and the cases poured from it.
  auto geometry = [&](double d, std::uint64_t seed) {
    std::vector<std::string> sets = common;
    if (!(d > 0.0))
      throw std::invalid_argument("--d " + shortest_text(d) + ": a diameter must be > 0");
    const double radius = plan.radius_fixed / d;
    if (radius < 1.5)
      throw std::invalid_argument("--d " + shortest_text(d) + ": R/d = " + shortest_text(radius) +
                                  " is below 1.5 (R = " + shortest_text(plan.radius_fixed) +
                                  "); raise --radius or use smaller beads");
    const double count = std::round(plan.count_fixed / (d * d * d));
    if (count < 10)
      throw std::invalid_argument("--d " + shortest_text(d) + ": only " + shortest_text(count) +
                                  " beads at fixed fill (--count " +
                                  shortest_text(plan.count_fixed) + " for d = 1); raise --count");
    sets.push_back(keys::silo_radius.set(radius));
    sets.push_back(keys::particle_count.set(static_cast<std::int64_t>(count)));
    sets.push_back(keys::seed.set(seed));
    if (options.scaling == Scaling::fixed_material && d != 1.0) {
      sets.push_back(keys::contact_k_n.set(contact.k_n / d));
      sets.push_back(keys::contact_k_t.set(contact.k_t / d));
      sets.push_back(keys::contact_gamma_n.set(contact.gamma_n / std::sqrt(d)));
      sets.push_back(keys::contact_gamma_t.set(contact.gamma_t / std::sqrt(d)));
    }
    return sets;
  };
  auto seed_label = [](double d, std::uint64_t seed) {
    return "d=" + shortest_text(d) + " seed=" + std::to_string(seed);
  };

  for (double d : options.diameters) {
    std::vector<std::size_t> packing_index;
    if (plan.shared_packing)
      for (int s = 0; s < options.seeds; ++s) {
        const std::uint64_t seed = options.first_seed + static_cast<std::uint64_t>(s);
        CaseSpec p{"packing " + seed_label(d, seed), geometry(d, seed)};
        p.sets.push_back(keys::mu_cylinder.set(packing_mu));
        p.sets.push_back(keys::motion_wall.set(dem::MovingWall::none));
        packing_index.push_back(plan.packings.size());
        plan.packings.push_back(std::move(p));
      }
    for (double mu : options.mu_w) {
      CasePoint point{mu, d, {}};
      for (int s = 0; s < options.seeds; ++s) {
        const std::uint64_t seed = options.first_seed + static_cast<std::uint64_t>(s);
        CaseSpec spec{"mu_w=" + shortest_text(mu) + " " + seed_label(d, seed), geometry(d, seed)};
        spec.sets.push_back(keys::mu_cylinder.set(mu));
        if (options.wall_velocity)
          spec.sets.push_back(keys::motion_velocity.set(*options.wall_velocity));
        // Analysed at the end of settle: a motion stage would only cost time, and without it a
        // case at the packing's mu_w is the same case as its shared packing (one cache entry).
        if (plan.stage == dem::Stage::settle)
          spec.sets.push_back(keys::motion_wall.set(dem::MovingWall::none));
        point.seeds.push_back(std::move(spec));
      }
      plan.points.push_back(std::move(point));
      plan.packing_of.push_back(packing_index);
    }
  }
  return plan;
}

void attach_packings(SweepPlan& plan, const std::vector<Case>& packings) {
  if (!plan.shared_packing) return;
  for (std::size_t i = 0; i < plan.points.size(); ++i)
    for (std::size_t s = 0; s < plan.points[i].seeds.size(); ++s)
      plan.points[i].seeds[s].sets.push_back(dem::scenario_keys::initial_packing.set(
          packings.at(plan.packing_of[i].at(s)).run_path().string()));
}

}  // namespace siloscope::compare

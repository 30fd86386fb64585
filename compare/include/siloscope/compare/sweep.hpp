// A sweep: the grid (mu_w x bead diameter x seed) turned into DEM cases, in the similarity units
// of docs/physics.md, optionally all started from one shared poured packing per (d, seed).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "siloscope/compare/case_cache.hpp"
#include "siloscope/dem/stage.hpp"

namespace siloscope::compare {

// How beads of different diameter d (at fixed silo radius) are made, docs/physics.md Units:
// similarity: every size uses the same contact parameters in its own units (k_n in m g/d of that
//   bead, ...), so only R/d changes;
// fixed_material: one material for all sizes: Hertz with the same Young's modulus gives
//   k_n, k_t proportional to 1/d in each bead's own units, and gamma_n, gamma_t proportional to
//   d^{-1/2} keep the restitution; dt stays as set (the contact time grows with d).
enum class Scaling { similarity, fixed_material };
std::string_view to_string(Scaling scaling);
Scaling parse_scaling(std::string_view name);

// shared: one poured packing per (d, seed) (dem key initial.packing), every mu_w case starts
//   from it (the paper's protocol); own: every case pours itself; automatic: shared when the
//   profile is taken after wall motion, otherwise own.
enum class PackingMode { automatic, shared, own };
std::string_view to_string(PackingMode mode);
PackingMode parse_packing_mode(std::string_view name);

struct SweepOptions {
  std::vector<double> mu_w{0.2, 0.4, 0.6, 0.8, 1.0};
  // Bead diameters in the fixed length unit; the silo radius stays radius_fixed in that unit.
  std::vector<double> diameters{1.0};
  int seeds = 2;
  std::uint64_t first_seed = 1;
  std::optional<double> radius_fixed;  // default: the base scenario's silo.radius (d = 1)
  std::optional<double> count_fixed;   // beads for d = 1; N(d) = round(count / d^3)
  std::optional<std::string> preset;
  std::optional<double> wall_velocity;  // motion.velocity
  bool before_motion = false;           // analyse the end of settle: no motion stage is run
  Scaling scaling = Scaling::similarity;
  PackingMode packing = PackingMode::automatic;
  std::optional<double> packing_mu_w;  // wall friction of the shared pour (default: the base's)
  std::vector<std::string> dem_sets;   // --dem-set passthrough (the sweep's own keys win)
};

// The (mu_w, d) point of the sweep and its seeds.
struct CasePoint {
  double mu_w = 0.0;
  double diameter = 1.0;  // in the fixed length unit
  std::vector<CaseSpec> seeds;
};

struct SweepPlan {
  bool shared_packing = false;
  std::string packing_note;  // why shared or own, for the report
  // The shared packings (empty unless shared_packing), one per (d, seed), and for each point
  // and seed the index of its packing.
  std::vector<CaseSpec> packings;
  std::vector<CasePoint> points;
  std::vector<std::vector<std::size_t>> packing_of;  // [point][seed]
  dem::Stage stage = dem::Stage::settle;             // the stage whose end is analysed
  double radius_fixed = 0.0, count_fixed = 0.0;
};

// Builds the specs (no DEM run): resolves the base scenario (with --preset and --dem-set) for
// the defaults.
// Throws std::invalid_argument for an empty mu_w or d list, seeds < 1, a d <= 0, an R/d below 1.5
// or a bead count below 10.
SweepPlan plan_sweep(const CaseCache& cache, const SweepOptions& options);

// Adds initial.packing = the packing's run file to each seed spec of a shared plan.
void attach_packings(SweepPlan& plan, const std::vector<Case>& packings);

// A value from a resolved scenario TOML ("silo", "radius"); throws naming the key.
double scenario_number(const std::string& toml, const std::string& table, const std::string& key);
// The same by dem's typed key (scenario_keys::contact_mu).
double scenario_number(const std::string& toml, const dem::ScenarioKey<double>& key);
std::string scenario_string(const std::string& toml, const std::string& table,
                            const std::string& key);

}  // namespace siloscope::compare

// The paper's experiments (its Figs. 2-5) as DEM cases on the sweep's case cache: the set-up of
// each scale, one case spec per (figure, mu_w, d, seed), and each case's estimated CPU time from
// the protocol's stages and the engine's measured speed. Planning runs no dem.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "siloscope/compare/case_cache.hpp"

namespace siloscope::compare {

// One scale of the paper's set-up. Lengths in the fixed unit (the smallest bead, d = 1); each
// bead size runs in its own units (similarity scaling, docs/physics.md), so a case of beads d has
// R/d = radius / d and N = 6 phi R^2 H / d^3 beads for a fill height H = fill_diameters 2 R.
struct PaperScale {
  std::string name;             // "paper" or "reduced"
  double radius = 10.0;         // silo radius R
  double fill_diameters = 6.0;  // fill height in silo diameters
  double phi_fill = 0.615;      // the paper's final volume fraction, for the bead count
  double drop_height = 280.0;   // top of the insertion region (pour.z_top)
  double pour_fraction = 0.13;  // pour.volume_fraction
  std::vector<double> diameters{1, 2, 3, 4};          // Fig. 2
  double mu_w_beads = 0.5;                            // Fig. 2's wall friction (= bead friction)
  std::vector<double> mu_w{0.2, 0.4, 0.6, 0.8, 1.0};  // Figs. 3 and 5
  double d_mu = 2.0;                                  // bead size of Figs. 3-5
  double packing_mu_w = 0.5;    // wall friction of the shared pour of Figs. 4 and 5
  int batches = 4;              // batch filling (Figs. 2, 3): batches per column
  double batch_settle = 5.0;    // settle.max_time of a batch-filled column, tau (each batch)
  double ke_threshold = 1e-6;   // settle.ke_threshold, m g d per bead
  double settle_time = 50.0;    // settle.max_time of a shared packing, tau
  double restart_settle = 5.0;  // settle.max_time of a case started from a packing, tau
  double travel = 0.05;         // wall travel, d
  double velocity = 0.001;      // wall speed, d/tau (Fig. 5)
  double velocity_fig4 = 0.01;  // wall speed of Fig. 4's time series, d/tau
  double relax_time = 10.0;     // after the wall stops, tau
  int fig4_profiles = 10;       // samples of Fig. 4's time series during the motion
  std::string rationale;        // what the scale is and why, for the plan's header
};

// "paper" or "reduced"; throws std::invalid_argument naming --scale for another name.
PaperScale paper_scale(const std::string& name);

// Part of a figure: the scale with only the listed bead sizes (Fig. 2) and wall frictions
// (Figs. 3 and 5), so that a machine can run a figure a part at a time into the shared cache;
// every case keeps the spec (and cache key) it has in the whole plan. An empty list keeps the
// scale's. Throws std::invalid_argument naming --d or --mu for a value the scale does not plan.
PaperScale restrict_scale(PaperScale scale, const std::vector<double>& diameters,
                          const std::vector<double>& mu_w);

// The engine's measured speed assumed by default: the reference work of bench/README.md (the
// sheared 20000-bead column) on one thread of the project's 2-core AMD EPYC with AVX-512,
// 2.0e7 particle-steps/s on 2026-12-24 (median of 5). A dry run takes another machine's (--rate).
inline constexpr double kParticleStepsPerCoreSecond = 2.0e7;
inline constexpr double kDtTau = 1e-4;  // the `paper` preset's dt, in each bead's tau

struct StageEstimate {
  std::string name;  // pour, settle, motion, relax
  double tau = 0.0;  // simulated time (upper bound where a stage may stop early)
  double particle_steps = 0.0;
};

struct PaperCase {
  std::string figure;  // "2", "3", "4", "5" or "packing" (a shared pour of Figs. 4 and 5)
  double mu_w = 0.0;
  double diameter = 1.0;  // fixed unit
  std::uint64_t seed = 1;
  long particles = 0;
  std::vector<StageEstimate> stages;
  double estimated_cpu_seconds = 0.0;
  CaseSpec spec;
  // Figs. 4 and 5: index (into PaperPlan::cases) of the packing whose run file it starts from.
  std::optional<std::size_t> packing;
};

struct PaperPlan {
  PaperScale scale;
  std::vector<std::string> figures;  // 2, 3, 4, 5 (claims needs all four)
  int seeds = 0;
  std::vector<PaperCase> cases;  // packings first
  double total_cpu_seconds = 0.0;
  double particle_steps_per_core_second = kParticleStepsPerCoreSecond;  // the estimates' speed
  int cores = 2;  // for the wall-time line
};

// figure: "2", "3", "4", "5", "claims" or "all" (claims and all plan every figure). Throws
// std::invalid_argument for another figure, seeds < 1, an R/d below 1.5, or a speed that is not
// a positive number (naming --rate). Each case's CPU time is its particle-steps over
// `particle_steps_per_core_second`.
PaperPlan plan_paper(const PaperScale& scale, const std::string& figure, int seeds,
                     std::uint64_t first_seed = 1,
                     double particle_steps_per_core_second = kParticleStepsPerCoreSecond);

// The beads of a case of bead size d (fixed unit) in the scale's silo.
long paper_particle_count(const PaperScale& scale, double d);

// The dry run: every case, its stages and estimate, and the total; "markdown" or "json".
std::string format_plan(const PaperPlan& plan, const std::string& format);

}  // namespace siloscope::compare

// The paper's figures as DEM cases, and their cost (see paper_plan.hpp).
#include "siloscope/compare/paper_plan.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "number_text.hpp"
#include "siloscope/dem/scenario.hpp"
#include "siloscope/dem/stage.hpp"

namespace siloscope::compare {
namespace {

namespace keys = dem::scenario_keys;
using dem::MovingWall;
using dem::Stage;

std::string stage_name(Stage stage) { return std::string(dem::to_string(stage)); }

// The geometry of one bead size, in that bead's own units (d = 1).
struct Geometry {
  double radius, fill_height, z_top, z_bottom;
  long count, capacity;
};

Geometry geometry_of(const PaperScale& s, double d) {
  Geometry g{};
  g.radius = s.radius / d;
  if (g.radius < 1.5)
    throw std::invalid_argument("--scale " + s.name + ": d = " + shortest_text(d) +
                                " gives R/d = " + shortest_text(g.radius) +
                                ", below 1.5; use a larger silo");
  g.fill_height = s.fill_diameters * 2.0 * s.radius / d;
  g.count = paper_particle_count(s, d);
  g.z_top = s.drop_height / d;
  // dem's default bottom of the insertion region: above the column expected at phi = 0.6.
  const double bead_volume = M_PI / 6.0;
  const double column = g.count * bead_volume / (0.6 * M_PI * g.radius * g.radius);
  g.z_bottom = 1.15 * column + 2.0;
  if (g.z_top < g.z_bottom + 1.0)
    throw std::invalid_argument("--scale " + s.name + ": the drop height " +
                                shortest_text(s.drop_height) +
                                " is below the column of d = " + shortest_text(d) + "; raise it");
  const double inner = g.radius - 0.5;
  g.capacity = static_cast<long>(s.pour_fraction * M_PI * inner * inner * (g.z_top - g.z_bottom) /
                                 bead_volume);
  if (g.capacity < 1)
    throw std::invalid_argument("--scale " + s.name +
                                ": the insertion region holds no bead of d = " + shortest_text(d));
  return g;
}

std::vector<std::string> common_sets(const PaperScale& s, const Geometry& g, std::uint64_t seed,
                                     double mu_w) {
  return {keys::preset.set("paper"),
          keys::silo_radius.set(g.radius),
          keys::particle_count.set(static_cast<std::int64_t>(g.count)),
          keys::seed.set(seed),
          keys::mu_cylinder.set(mu_w),
          keys::pour_volume_fraction.set(s.pour_fraction),
          keys::pour_z_top.set(g.z_top),
          keys::settle_ke_threshold.set(s.ke_threshold)};
}

double steps(double tau) { return std::ceil(tau / kDtTau); }

// What every case of a figure (or the shared packing) carries before its stages are costed.
PaperCase start_case(const Geometry& g, const std::string& figure, double mu_w, double d,
                     std::uint64_t seed) {
  PaperCase c;
  c.figure = figure;
  c.mu_w = mu_w;
  c.diameter = d;
  c.seed = seed;
  c.particles = g.count;
  return c;
}

std::string figure_label(const std::string& figure, double mu_w, double d, std::uint64_t seed) {
  return "fig" + figure + " mu_w=" + shortest_text(mu_w) + " d=" + shortest_text(d) +
         " seed=" + std::to_string(seed);
}

// Batch filling (pour.settle_batches): dem gives each batch two falls from the top of the
// insertion region plus settle.max_time, and moves on earlier only once the batch is clear of
// the region and the kinetic energy is below the threshold. Measured on the reduced scale, the
// batches used their whole budget (the threshold is not reached within settle.max_time of a
// landing), so the estimate is that budget.
PaperCase batch_case(const PaperScale& s, const std::string& figure, double mu_w, double d,
                     std::uint64_t seed) {
  const Geometry g = geometry_of(s, d);
  PaperCase c = start_case(g, figure, mu_w, d, seed);
  long batch = static_cast<long>(std::ceil(double(g.count) / s.batches));
  batch = std::max(1L, std::min(batch, static_cast<long>(0.95 * g.capacity)));
  const long n_batches = (g.count + batch - 1) / batch;
  const double fall = std::sqrt(2.0 * g.z_top);
  const double per_batch = 2.0 * fall + s.batch_settle;
  double pour_steps = 0.0;
  for (long k = 1; k <= n_batches; ++k)
    pour_steps += steps(per_batch) * static_cast<double>(std::min(g.count, k * batch));
  c.stages.push_back({stage_name(Stage::pour), per_batch * n_batches, pour_steps});
  c.stages.push_back({stage_name(Stage::settle), s.batch_settle, steps(s.batch_settle) * g.count});
  c.spec.label = figure_label(figure, mu_w, d, seed);
  c.spec.sets = common_sets(s, g, seed, mu_w);
  c.spec.sets.push_back(keys::pour_settle_batches.set(true));
  c.spec.sets.push_back(keys::pour_batch_size.set(static_cast<std::int64_t>(batch)));
  c.spec.sets.push_back(keys::settle_max_time.set(s.batch_settle));
  c.spec.sets.push_back(keys::motion_wall.set(MovingWall::none));
  return c;
}

// A shared pour: batches enter whenever the insertion region is clear (a batch clears it when
// its top has fallen from z_top to z_bottom), the last falls to the bed; the bead count grows
// about linearly, so the pour costs about half its steps times N. Then settle.max_time at most.
PaperCase packing_case(const PaperScale& s, double d, std::uint64_t seed) {
  const Geometry g = geometry_of(s, d);
  PaperCase c = start_case(g, "packing", s.packing_mu_w, d, seed);
  const long region_batches = (g.count + g.capacity - 1) / g.capacity;
  const double pour =
      (region_batches - 1) * std::sqrt(2.0 * (g.z_top - g.z_bottom)) + std::sqrt(2.0 * g.z_top);
  c.stages.push_back({stage_name(Stage::pour), pour, steps(pour) * 0.5 * g.count});
  c.stages.push_back({stage_name(Stage::settle), s.settle_time, steps(s.settle_time) * g.count});
  c.spec.label = "packing d=" + shortest_text(d) + " seed=" + std::to_string(seed);
  c.spec.sets = common_sets(s, g, seed, s.packing_mu_w);
  c.spec.sets.push_back(keys::settle_max_time.set(s.settle_time));
  c.spec.sets.push_back(keys::motion_wall.set(MovingWall::none));
  return c;
}

// Started from a shared packing: a short settle (the packing is settled already; the contacts'
// tangential springs start released), the wall dragged up by the travel, then the relaxation.
PaperCase motion_case(const PaperScale& s, const std::string& figure, double mu_w, double d,
                      std::uint64_t seed, double velocity, std::size_t packing) {
  const Geometry g = geometry_of(s, d);
  PaperCase c = start_case(g, figure, mu_w, d, seed);
  c.packing = packing;
  const double duration = s.travel / velocity;
  c.stages.push_back(
      {stage_name(Stage::settle), s.restart_settle, steps(s.restart_settle) * g.count});
  c.stages.push_back({stage_name(Stage::motion), duration, steps(duration) * g.count});
  c.stages.push_back({stage_name(Stage::relax), s.relax_time, steps(s.relax_time) * g.count});
  c.spec.label = figure_label(figure, mu_w, d, seed);
  c.spec.sets = common_sets(s, g, seed, mu_w);
  c.spec.sets.push_back(keys::settle_max_time.set(s.restart_settle));
  c.spec.sets.push_back(keys::motion_wall.set(MovingWall::cylinder));
  c.spec.sets.push_back(keys::motion_velocity.set(velocity));
  c.spec.sets.push_back(keys::motion_duration.set(duration));
  c.spec.sets.push_back(keys::relax_time.set(s.relax_time));
  if (figure == "4") c.spec.sets.push_back(keys::output_interval.set(duration / s.fig4_profiles));
  return c;
}

}  // namespace

long paper_particle_count(const PaperScale& s, double d) {
  const double r = s.radius / d, h = s.fill_diameters * 2.0 * s.radius / d;
  return std::lround(6.0 * s.phi_fill * r * r * h);
}

PaperScale paper_scale(const std::string& name) {
  PaperScale s;
  s.name = name;
  if (name == "paper") {
    s.rationale =
        "the paper's set-up: R = 10 (the smallest bead's diameter, as in Landry et al., whose "
        "methods the paper follows), filled to 6 silo diameters (44280 beads at d = 1), beads "
        "poured at volume fraction 0.13 from z = 280, contact preset paper, dt = 1e-4 tau, the "
        "wall dragged up at 0.001 d/tau by 0.05 d, then stopped for 10 tau; batch filling in 4 "
        "batches of "
        "at most 2 falls + 5 tau each (the falls from z = 280 are most of the cost)";
    return s;
  }
  if (name == "reduced") {
    // Same protocol; the silo is 0.5 of the paper's (R/d = 5, 2.5, 1.67 at d = 1, 2, 3: the
    // d = 4 bead does not fit, R/d would be 1.25) and the drop height shrinks with it. The wall
    // travel stays the paper scale's 0.05 d: measured on this silo (docs/convergence.md), M_app
    // is still falling at 0.02 d and levels off from 0.035-0.04 d.
    s.radius = 5.0;
    s.drop_height = 140.0;
    s.diameters = {1.0, 1.5, 2.0, 3.0};
    s.batches = 5;
    s.batch_settle = 5.0;
    s.ke_threshold = 1e-5;
    s.settle_time = 20.0;
    s.restart_settle = 2.0;
    s.travel = 0.05;
    s.relax_time = 10.0;
    s.rationale =
        "the paper's protocol in a silo half as wide: R = 5, filled to 6 silo diameters (5535 "
        "beads at d = 1), dropped from z = 140; bead sizes d = 1, 1.5, 2, 3 (R/d 5 to 1.67; d = 4 "
        "would give R/d = 1.25); the mu_w series at d = 2 has R/d = 2.5; 5 batches of at most 5 "
        "tau settling each, settling threshold 1e-5 m g d, wall travel 0.05 d, relaxation 10 tau";
    return s;
  }
  throw std::invalid_argument("--scale '" + name + "': use paper or reduced");
}

PaperScale restrict_scale(PaperScale scale, const std::vector<double>& diameters,
                          const std::vector<double>& mu_w) {
  const auto listed = [](const std::vector<double>& values, double v) {
    return std::any_of(values.begin(), values.end(),
                       [&](double x) { return std::fabs(x - v) <= 1e-9 * std::max(1.0, x); });
  };
  const auto keep = [&](std::vector<double>& planned, const std::vector<double>& wanted,
                        const char* option) {
    if (wanted.empty()) return;
    for (double v : wanted)
      if (!listed(planned, v)) {
        std::string list;
        for (double p : planned) {
          if (!list.empty()) list += ',';
          list += shortest_text(p);
        }
        throw std::invalid_argument(std::string(option) + " " + shortest_text(v) + ": the " +
                                    scale.name + " scale plans " + list + "; give some of these");
      }
    std::erase_if(planned, [&](double p) { return !listed(wanted, p); });
  };
  keep(scale.diameters, diameters, "--d");
  keep(scale.mu_w, mu_w, "--mu");
  return scale;
}

PaperPlan plan_paper(const PaperScale& scale, const std::string& figure, int seeds,
                     std::uint64_t first_seed, double particle_steps_per_core_second) {
  if (seeds < 1)
    throw std::invalid_argument("--seeds " + std::to_string(seeds) + ": need at least 1");
  if (!(particle_steps_per_core_second > 0.0) || !std::isfinite(particle_steps_per_core_second))
    throw std::invalid_argument("--rate " + shortest_text(particle_steps_per_core_second) +
                                ": give the particle-steps per second of one core, e.g. the "
                                "rate dem prints after a run ('stepping ... particle-steps/s')");
  PaperPlan plan;
  plan.particle_steps_per_core_second = particle_steps_per_core_second;
  plan.scale = scale;
  plan.seeds = seeds;
  if (figure == "all" || figure == "claims")
    plan.figures = {"2", "3", "4", "5"};
  else if (figure == "2" || figure == "3" || figure == "4" || figure == "5")
    plan.figures = {figure};
  else
    throw std::invalid_argument("--figure '" + figure + "': use 2, 3, 4, 5, claims or all");
  auto wants = [&](const char* f) {
    return std::find(plan.figures.begin(), plan.figures.end(), f) != plan.figures.end();
  };
  std::vector<PaperCase> packings, cases;
  std::vector<std::size_t> packing_of_seed;
  if (wants("4") || wants("5"))
    for (int k = 0; k < seeds; ++k) {
      packing_of_seed.push_back(packings.size());
      packings.push_back(packing_case(scale, scale.d_mu, first_seed + k));
    }
  for (int k = 0; k < seeds; ++k) {
    const std::uint64_t seed = first_seed + k;
    if (wants("2"))
      for (double d : scale.diameters)
        cases.push_back(batch_case(scale, "2", scale.mu_w_beads, d, seed));
    if (wants("3"))
      for (double mu : scale.mu_w) cases.push_back(batch_case(scale, "3", mu, scale.d_mu, seed));
    if (wants("4"))
      cases.push_back(motion_case(scale, "4", scale.packing_mu_w, scale.d_mu, seed,
                                  scale.velocity_fig4, packing_of_seed[k]));
    if (wants("5"))
      for (double mu : scale.mu_w)
        cases.push_back(
            motion_case(scale, "5", mu, scale.d_mu, seed, scale.velocity, packing_of_seed[k]));
  }
  plan.cases = std::move(packings);
  plan.cases.insert(plan.cases.end(), cases.begin(), cases.end());
  for (PaperCase& c : plan.cases) {
    c.estimated_cpu_seconds = 0.0;
    for (const StageEstimate& st : c.stages) c.estimated_cpu_seconds += st.particle_steps;
    c.estimated_cpu_seconds /= particle_steps_per_core_second;
    plan.total_cpu_seconds += c.estimated_cpu_seconds;
  }
  return plan;
}

namespace {

std::string hours(double seconds) {
  if (seconds < 120) return fixed_text(seconds, 0) + " s";
  if (seconds < 7200) return fixed_text(seconds / 60, 1) + " min";
  return fixed_text(seconds / 3600, 2) + " h";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string stage_text(const PaperCase& c) {
  std::string out;
  for (const StageEstimate& st : c.stages)
    out += (out.empty() ? "" : ", ") + st.name + " " + fixed_text(st.tau, st.tau < 10 ? 1 : 0) +
           " tau";
  return out;
}

}  // namespace

std::string format_plan(const PaperPlan& plan, const std::string& format) {
  std::ostringstream out;
  const double wall = plan.total_cpu_seconds / plan.cores;
  if (format == "json") {
    out << "{\n  \"scale\": " << json_string(plan.scale.name) << ",\n  \"seeds\": " << plan.seeds
        << ",\n  \"particle_steps_per_core_second\": "
        << shortest_text(plan.particle_steps_per_core_second)
        << ",\n  \"cases\": [";
    for (std::size_t i = 0; i < plan.cases.size(); ++i) {
      const PaperCase& c = plan.cases[i];
      out << (i ? "," : "") << "\n    {\"figure\": " << json_string(c.figure)
          << ", \"mu_w\": " << shortest_text(c.mu_w) << ", \"d\": " << shortest_text(c.diameter)
          << ", \"seed\": " << c.seed << ", \"particles\": " << c.particles << ", \"stages\": [";
      for (std::size_t k = 0; k < c.stages.size(); ++k)
        out << (k ? ", " : "") << "{\"name\": " << json_string(c.stages[k].name)
            << ", \"tau\": " << shortest_text(c.stages[k].tau)
            << ", \"particle_steps\": " << shortest_text(c.stages[k].particle_steps) << "}";
      out << "], \"estimated_cpu_seconds\": " << shortest_text(c.estimated_cpu_seconds) << "}";
    }
    out << "\n  ],\n  \"total_cpu_seconds\": " << shortest_text(plan.total_cpu_seconds)
        << ",\n  \"cores\": " << plan.cores
        << ",\n  \"estimated_wall_seconds\": " << shortest_text(wall) << "\n}\n";
    return out.str();
  }
  if (format != "markdown")
    throw std::invalid_argument("--format '" + format + "': use markdown or json");
  out << "# compare paper --scale " << plan.scale.name << ": " << plan.cases.size()
      << " DEM cases, " << plan.seeds << " seed(s)\n\n"
      << "Scale: " << plan.scale.rationale << ".\n\n"
      << "CPU time estimated from " << shortest_text(plan.particle_steps_per_core_second)
      << " particle-steps/s per core ("
      << (plan.particle_steps_per_core_second == kParticleStepsPerCoreSecond
              ? "bench/README.md; --rate for this machine's"
              : "--rate")
      << ") at dt = " << shortest_text(kDtTau)
      << " tau of each bead; a settle that reaches its threshold early costs less.\n\n"
      << "| figure | mu_w | d | seed | beads | stages | estimated CPU |\n"
      << "|---|---|---|---|---|---|---|\n";
  for (const PaperCase& c : plan.cases)
    out << "| " << c.figure << " | " << shortest_text(c.mu_w) << " | " << shortest_text(c.diameter)
        << " | " << c.seed << " | " << c.particles << " | " << stage_text(c) << " | "
        << hours(c.estimated_cpu_seconds) << " |\n";
  out << "\nTotal: " << hours(plan.total_cpu_seconds) << " of CPU, about " << hours(wall)
      << " of wall time on " << plan.cores << " cores (one dem per core).\n";
  return out.str();
}

}  // namespace siloscope::compare

// The run summary and the seed statistics of `dem analyze` (see analysis.hpp).
#include "siloscope/dem/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace siloscope::dem {

std::vector<double> slab_centres(const RunData& run) {
  std::vector<double> z;
  for (std::size_t k = 0; k + 1 < run.slab_edges.size(); ++k)
    z.push_back(0.5 * (run.slab_edges[k] + run.slab_edges[k + 1]));
  return z;
}

ProfileMassCurve run_mass_curve(const RunData& run, std::size_t sample) {
  const std::vector<double> z = slab_centres(run);
  const auto& phi = run.volume_fraction.at(sample);
  const double z_surface = free_surface(z, phi, kSurfaceFraction, run.diameter).z;
  return profile_mass_curve(z, phi, run.sigma_zz.at(sample), z_surface, run.silo_radius,
                            run.gravity, grain_density(run.bead_mass, run.diameter));
}

namespace {

// printf into a string.
template <class... Args>
std::string format(const char* pattern, Args... args) {
  char line[256];
  std::snprintf(line, sizeof line, pattern, args...);
  return line;
}

std::string stage_lines(const RunData& run) {
  std::string out;
  for (std::size_t s = 0; s < run.stage_names.size(); ++s) {
    std::size_t k;
    try {
      k = run.last_sample_of(run.stage_names[s]);
    } catch (const std::exception&) {
      continue;  // a stage that ended before its first sample
    }
    out += format(
        "%-7s t = %8.2f  M_app/M_fill = %.4f  KE/N = %.2e  Coulomb share: pair %.4f, "
        "wall %.4f  momentum residual %.3f rho g  (%s)\n",
        run.stage_names[s].c_str(), run.sample_time[k], run.apparent_mass[k] / run.filling_mass[k],
        run.kinetic_energy_per_bead[k], run.pair_coulomb_share[k], run.wall_coulomb_share[k],
        run.momentum_residual[k], run.stage_ended_by[s].c_str());
  }
  return out;
}

// About a dozen points of the final profile's curve, from the surface down.
std::string mass_curve_lines(const RunData& run, std::size_t sample) {
  const ProfileMassCurve c = run_mass_curve(run, sample);
  std::string out = "apparent mass read off the final profile (depth d, M_fill m, M_app m):\n";
  const std::size_t n = c.depth.size(), stride = std::max<std::size_t>(1, n / 12);
  for (std::size_t i = 0; i < n; i += stride) {
    const std::size_t j = n - 1 - i;
    out += format("  %7.2f %10.1f %10.1f\n", c.depth[j], c.filling_mass[j], c.apparent_mass[j]);
  }
  return out;
}

std::string batch_lines(const RunData& run) {
  if (run.batch_filling_mass.empty()) return "";
  std::string out = "batch filling (M_fill m, M_app m):\n";
  for (std::size_t i = 0; i < run.batch_filling_mass.size(); ++i)
    out += format("  %10.1f %10.1f\n", run.batch_filling_mass[i], run.batch_apparent_mass[i]);
  return out;
}

}  // namespace

std::string summarize(const RunData& run) {
  const std::size_t last = run.sample_step.size() - 1;
  return stage_lines(run) +
         format("floor stress: %.4f from the floor force, %.4f from the profile\n",
                run.floor_stress_force[last], run.floor_stress_profile[last]) +
         mass_curve_lines(run, last) + batch_lines(run);
}

namespace {

// Mean and standard error over seeds of value(r).
template <class Value>
MeanAndError over_seeds(std::size_t seeds, Value value) {
  std::vector<double> v;
  for (std::size_t r = 0; r < seeds; ++r) v.push_back(value(r));
  return mean_and_standard_error(v);
}

std::string seed_batch_lines(const std::vector<RunData>& runs,
                             const std::vector<std::string>& paths) {
  const std::size_t batches = runs.front().batch_filling_mass.size();
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (runs[r].batch_filling_mass.size() != batches)
      throw std::invalid_argument(
          paths.at(r) + " has " + std::to_string(runs[r].batch_filling_mass.size()) + " batches, " +
          paths.at(0) + " " + std::to_string(batches) + ": the runs are not seeds of one case");
  if (batches == 0) return "";
  std::string out = format(
      "batch filling, %zu seeds (mean +- standard error), masses in bead masses m\n", runs.size());
  out += "  M_fill    M_app            M_app/M_fill\n";
  for (std::size_t b = 0; b < batches; ++b) {
    const MeanAndError fill =
        over_seeds(runs.size(), [&](std::size_t r) { return runs[r].batch_filling_mass[b]; });
    const MeanAndError app =
        over_seeds(runs.size(), [&](std::size_t r) { return runs[r].batch_apparent_mass[b]; });
    const MeanAndError ratio = over_seeds(runs.size(), [&](std::size_t r) {
      return runs[r].batch_apparent_mass[b] / runs[r].batch_filling_mass[b];
    });
    out += format("  %6.0f  %7.1f +- %5.1f   %.3f +- %.3f\n", fill.mean, app.mean,
                  app.standard_error, ratio.mean, ratio.standard_error);
  }
  return out + "\n";
}

std::string seed_profile_lines(const std::vector<RunData>& runs) {
  std::vector<ProfileMassCurve> curves;
  for (const RunData& run : runs) curves.push_back(run_mass_curve(run, run.sample_step.size() - 1));
  // The slabs below every seed's surface: a curve holds the slabs from the floor up to its surface.
  std::size_t shared = curves.front().slab.size();
  for (const ProfileMassCurve& c : curves) shared = std::min(shared, c.slab.size());
  std::string out =
      format("from the final profile, the %zu slabs below all %zu seeds' free surfaces\n", shared,
             runs.size());
  out += "  depth/d        M_fill(h)          M_app(h)         M_app/M_fill\n";
  for (std::size_t i = shared; i-- > 0;) {
    auto at = [&](auto field) {
      return over_seeds(runs.size(), [&](std::size_t r) { return field(curves[r], i); });
    };
    const MeanAndError h = at([](const ProfileMassCurve& c, std::size_t i) { return c.depth[i]; });
    const MeanAndError fill =
        at([](const ProfileMassCurve& c, std::size_t i) { return c.filling_mass[i]; });
    const MeanAndError app =
        at([](const ProfileMassCurve& c, std::size_t i) { return c.apparent_mass[i]; });
    const MeanAndError ratio = at([](const ProfileMassCurve& c, std::size_t i) {
      return c.apparent_mass[i] / c.filling_mass[i];
    });
    out += format("  %6.2f +- %4.2f  %7.1f +- %5.1f  %7.1f +- %5.1f   %.3f +- %.3f\n", h.mean,
                  h.standard_error, fill.mean, fill.standard_error, app.mean, app.standard_error,
                  ratio.mean, ratio.standard_error);
  }
  return out;
}

}  // namespace

std::string summarize_seeds(const std::vector<RunData>& runs,
                            const std::vector<std::string>& paths) {
  if (runs.size() < 2) throw std::invalid_argument("seed statistics need at least two run files");
  for (std::size_t r = 1; r < runs.size(); ++r)
    if (runs[r].slab_edges != runs[0].slab_edges)
      throw std::invalid_argument(paths.at(r) + ": slab grid differs from " + paths.at(0) +
                                  "'s; seed statistics need the seeds of one case");
  return seed_batch_lines(runs, paths) + seed_profile_lines(runs);
}

}  // namespace siloscope::dem

// The ensemble of one sweep point: the seeds' run files at the end of a stage reduced to mean
// profiles with standard errors, the free surface, the bulk density and the apparent mass.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "siloscope/compare/profile_data.hpp"
#include "siloscope/dem/column_analysis.hpp"
#include "siloscope/dem/run_file_reader.hpp"

namespace siloscope::compare {

struct EnsembleOptions {
  // Whose last sample is analysed; empty: the sweep plan's (relax, motion or settle).
  std::string stage;
  double average_time = 0.0;    // also average the stage's samples this long before its end (tau)
  // Free surface: where phi(z), linear between slab centres, falls below this fraction of the
  // bulk volume fraction (dem/column_analysis.hpp, free_surface).
  double surface_fraction = dem::kSurfaceFraction;
};

// Everything in the case's own units (bead diameter d = 1, bead mass m = 1, stress m g/d^2).
struct Ensemble {
  std::size_t seeds = 0;
  std::vector<std::string> sources;  // run files
  std::string stage;
  double radius = 0.0, mu_w = 0.0, mu_pp = 0.0, gravity = 1.0, diameter = 1.0, bead_mass = 1.0;
  std::vector<double> z;                        // slab centres above the floor
  std::vector<double> sigma_zz, sigma_zz_se;    // mean and standard error over seeds (0 if 1 seed)
  std::vector<double> phi, sigma_rr, tau_rz;    // means
  // Mean |F_t|/(mu_w |F_n|) of the cylinder contacts per slab, as dem measures it (empty for run
  // files without it).
  std::vector<double> wall_mobilisation;
  std::vector<double> z_surface_seeds;          // per seed
  // Each seed's own profiles (seeds x slabs), for the bootstrap over seeds (docs/physics.md,
  // Verdict): the means above are their averages.
  std::vector<std::vector<double>> sigma_zz_seeds, sigma_rr_seeds, tau_rz_seeds;
  double z_surface = 0.0;                       // mean over seeds
  double phi_bulk = 0.0;                        // median phi of the filled slabs, floor excluded
  double rho = 0.0;                             // phi_bulk * bead mass / (pi d^3 / 6)
  double m_app = 0.0, m_app_se = 0.0, m_fill = 0.0;  // floor load / g and N m, means
  // Shares of cylinder and particle-particle contacts at the Coulomb limit: means and standard
  // errors over seeds.
  double wall_coulomb_share = 0.0, pair_coulomb_share = 0.0;
  double wall_coulomb_share_se = 0.0, pair_coulomb_share_se = 0.0;
  // Batch filling (pour.settle_batches): (M_fill, M_app) after each settled batch, mean and
  // standard error over seeds; empty when the runs have none or different batch counts.
  std::vector<double> batch_m_fill, batch_m_app, batch_m_app_se;
  // Momentum balance -d sigma_zz/dz = rho(z) g - (2/R) tau_rz integrated down from the surface,
  // against the measured sigma_zz: RMS of the difference over the mean sigma_zz in the column.
  double balance_rms = 0.0;

  // Depth h = z_surface - z of the slabs below the surface, with mean and standard errors (empty
  // sigma for one seed).
  ProfileData profile() const;
  // The apparent-mass curve from the column's own profile: M_fill(h) = pi R^2 integral_0^h rho,
  // M_app(h) = pi R^2 sigma_zz(h) (docs/physics.md), as ProfileData {M_fill, M_app, se}.
  ProfileData apparent_mass_curve() const;
  // M_fill(h) at the given depths (for converting a depth window).
  double filling_mass_at(double h) const;
  // The mean profile of the picked seeds (repeats allowed: a bootstrap resample) on the slabs
  // of profile(), at depths below the picks' mean free surface; no standard errors.
  ProfileData profile_of(const std::vector<std::size_t>& picks) const;
};

// Sets the means (sigma_zz, sigma_rr, tau_rz, z_surface) and sigma_zz_se from the per-seed
// profiles and surfaces, and seeds from their count: for ensembles built from other sources
// than run files (synthetic known-answer ensembles). Throws std::invalid_argument for no seed or
// profiles of unequal length.
void reduce_seeds(Ensemble& ensemble);

// Reduces the seeds; paths name the files in errors. Throws std::invalid_argument for no run,
// runs with different slab grids or silo, a missing stage, NaN/inf in a profile (naming file,
// sample and slab), or an empty column.
Ensemble make_ensemble(const std::vector<dem::RunData>& runs, const std::vector<std::string>& paths,
                       const EnsembleOptions& options);

}  // namespace siloscope::compare

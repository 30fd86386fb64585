// Post-run analysis of run files (`dem analyze`): a text summary of what one run measured, and
// the statistics over the seeds of one case. The numbers come from column_analysis.hpp.
#pragma once

#include <string>
#include <vector>

#include "siloscope/dem/column_analysis.hpp"
#include "siloscope/dem/run_file.hpp"

namespace siloscope::dem {

// The slab centres of a run's grid.
std::vector<double> slab_centres(const RunData& run);

// M_app(M_fill) read off one sample's profile, at the free surface of that profile
// (column_analysis.hpp, free_surface and profile_mass_curve).
ProfileMassCurve run_mass_curve(const RunData& run, std::size_t sample);

// Stages, M_app/M_fill, Coulomb shares, the momentum balance, the floor stress, the final
// profile's M_app(M_fill) and the batch-filling curve.
std::string summarize(const RunData& run);

// Over runs that are the seeds of one case (same slab grid): the batch-filling curve and the
// final profile's M_app(M_fill) as mean +- standard error over the seeds, the latter at the slabs
// below every seed's free surface. `paths` name the runs in errors. Throws std::invalid_argument
// for fewer than two runs, different slab grids, or batch curves of different lengths.
std::string summarize_seeds(const std::vector<RunData>& runs,
                            const std::vector<std::string>& paths);

}  // namespace siloscope::dem

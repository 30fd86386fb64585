// Figures of a sweep: data files and gnuplot scripts in DIR/plots, rendered to PNG by gnuplot
// when it is installed (pngcairo if available, else png).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "siloscope/compare/report.hpp"

namespace siloscope::compare {

struct PlotOutcome {
  std::vector<std::filesystem::path> scripts;  // .gp files written
  std::vector<std::filesystem::path> images;   // .png files rendered
  std::string notice;                          // e.g. "gnuplot not found: scripts only"
};

// Per point: case_NN.png (sigma_zz(h) with the fits and predictions, residuals below). For the
// sweep: profiles.png (all points), mapp.png (M_app(M_fill)), k_mu.png (fitted k and l/R against
// mu_w, one line per d, with the k(mu) predictions), k_d.png (against d, when several d),
// verdict_map.png. Everything in the fixed length unit.
// The residual panels' numbers, shared by the gnuplot figures and the HTML report: at each depth
// of the window (own units), (data - fit) / s for Janssen and Vanel-Clement, s the fit's weight
// there (the standard error, raised to its floor), or |data| without weights (relative).
struct FitResiduals {
  bool relative = false;
  std::vector<double> h, janssen, vanel_clement;
};
FitResiduals fit_residuals(const CaseAnalysis& analysis);

PlotOutcome write_plots(const std::filesystem::path& dir, const std::vector<PointResult>& rows,
                        const std::string& gnuplot = "gnuplot");

}  // namespace siloscope::compare

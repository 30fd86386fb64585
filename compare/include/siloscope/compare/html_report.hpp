// RESULTS/report.html: one self-contained page (inline CSS and SVG, no network) with what made
// it, the verdict rule in words, the table, and each point's profile with its fits and residuals.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "siloscope/compare/report.hpp"
#include "siloscope/compare/svg_chart.hpp"

namespace siloscope::compare {

// What made a report: the command as typed, and the build that ran it.
struct Provenance {
  std::string command_line;
  std::string version;       // Siloscope's
  int results_revision = 0;  // the DEM engine's (dem/version.hpp)
  std::string compiler;      // that compiled compare
};
// This build's versions, with the command line quoted as a POSIX shell would take it back.
Provenance this_build(int argc, const char* const* argv);

// A point's figure: sigma_zz(h) (mean over the seeds with standard-error bars, the Janssen and
// Vanel-Clement fits, the defined k(mu) predictions, rho g h, the fit window), and below it the
// residuals of both fits in units of the fit weights (relative without them). Fixed length unit.
Chart profile_chart(const PointResult& point, std::size_t index);

// One judged claim as the page shows it: plain text, escaped on the page.
struct ClaimRow {
  std::string claim;    // the claim in a sentence
  std::string numbers;  // what was measured, with error bars
  std::string verdict;  // e.g. holds, contradicted, undecided
  std::string why;      // what the verdict rests on
};

// With claims, the page opens (after its provenance) with a section "The paper's claims" holding
// them as a table; without rows, it has no table or profile sections.
std::string html_report(const std::vector<PointResult>& rows, const ReportContext& context,
                        const Provenance& provenance, const std::vector<ClaimRow>& claims = {});

// Throws std::runtime_error naming --force when path exists and overwrite is false, or naming
// the path when it is a directory: checked before a sweep starts, and again when writing.
void check_report_path(const std::filesystem::path& path, bool overwrite);

// Writes the page to a temporary name beside path, then renames it into place.
void write_html_report(const std::filesystem::path& path, const std::vector<PointResult>& rows,
                       const ReportContext& context, const Provenance& provenance, bool overwrite,
                       const std::vector<ClaimRow>& claims = {});

}  // namespace siloscope::compare

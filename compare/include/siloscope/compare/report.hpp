// The fit-quality table (Markdown, CSV, JSON) and the HDF5 summary of a sweep's analyses.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "siloscope/compare/analysis.hpp"

namespace siloscope::compare {

enum class Format { markdown, csv, json };
Format parse_format(std::string_view name);  // throws for another name
std::string_view extension(Format format);   // "md", "csv", "json"

// One row of the table: a sweep point and its analysis. Lengths and stresses of the analysis are
// in the case's own units; the table reports them in the fixed length unit (x diameter), stress
// x diameter, mass x diameter^3 (docs/physics.md, Units).
struct PointResult {
  double mu_w = 0.0;
  double diameter = 1.0;
  std::vector<std::string> case_keys;  // cache keys of the seeds (empty for --from)
  CaseAnalysis analysis;
};

// What the table header states: how the numbers were made.
struct ReportContext {
  std::string stage;          // analysed stage
  double average_time = 0.0;  // averaging before the stage end
  WindowOptions window;
  VerdictRule rule;
  double se_floor_fraction = 0.01;
  std::string packing_note;
  std::string scaling;         // "similarity", "fixed-material", or "own units (--from)"
  double surface_fraction = 0.5;
  bool free_rho = false;
  bool density_profile = false;
  std::vector<std::string> notes;  // further header lines (e.g. the agreement with a reference)
};

std::string format_table(const std::vector<PointResult>& rows, const ReportContext& context,
                         Format format);

// How the table's numbers were made, one sentence each (stage, window, weights, the verdict rule
// in words, units): the header of every table format and of the HTML report.
std::vector<std::string> context_lines(const std::vector<PointResult>& rows,
                                       const ReportContext& context);

// The Markdown table as cells, for other renderings of the same table (the HTML report): the
// verdicts with what they rest on, then the fitted and measured values; one row per point.
struct TextTable {
  std::vector<std::string> header;
  std::vector<bool> right_aligned;  // numbers, one per column
  std::vector<std::vector<std::string>> rows;
};
std::vector<TextTable> table_cells(const std::vector<PointResult>& rows);

// DIR/summary.h5 (written to a temporary name, then renamed): /context attributes, one group per
// row /points/NN with attributes (mu_w, d, verdict, fitted values with errors, chi2/dof, AIC, BIC,
// status, iterations) and datasets (h, sigma_zz, sigma_zz_se, each model's prediction).
void write_summary(const std::filesystem::path& path, const std::vector<PointResult>& rows,
                   const ReportContext& context);

}  // namespace siloscope::compare

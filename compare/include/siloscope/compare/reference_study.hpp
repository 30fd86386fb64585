// The reduced-scale study of the paper's protocol (`compare paper --scale reduced`, Fig. 5: the
// mu_w series after the wall motion), as committed in data/paper/reduced/fig5/table.csv and
// embedded at build time, so that the fast default sweep can say where its verdicts agree with
// the slower, more faithful protocol and where they differ, and how the two set-ups differ.
#pragma once

#include <string>
#include <vector>

#include "siloscope/compare/report.hpp"

namespace siloscope::compare {

struct ReferenceVerdict {
  double mu_w = 0.0;
  int seeds = 0;
  std::string verdict;  // "Janssen holds", "hydrostatic zone", "breaks down", "undecided"
  std::string leaning;  // for "undecided"
  Interval deviation_rms;
};

// Parses compare's CSV table format (the rows of table.csv); throws std::invalid_argument naming
// the missing column or the bad row.
std::vector<ReferenceVerdict> parse_reference_table(const std::string& csv_text);

// The embedded data/paper/reduced/fig5/table.csv, parsed (empty if it was absent at build time).
const std::vector<ReferenceVerdict>& reduced_scale_verdicts();

// How a sweep's verdict stands against the reference's: "agrees" (same verdict), "leans the same
// way" (undecided here or there, leaning to the other's verdict), or "differs".
std::string agreement(const Assessment& here, const ReferenceVerdict& there);

// The header lines of a sweep on compare's embedded base scenario: per mu_w, the agreement with
// the reference at the same mu_w, and the set-up differences that may cause a disagreement
// (`setup_differences`, one phrase each). No line when no mu_w of `rows` is in the reference.
std::vector<std::string> reference_lines(const std::vector<PointResult>& rows,
                                         const std::vector<ReferenceVerdict>& reference,
                                         const std::vector<std::string>& setup_differences);

// The differences between compare's embedded base scenario and the reduced-scale paper protocol
// of Fig. 5, in words ("R/d 3 against 2.5", "contact preset landry against paper", ...).
std::vector<std::string> embedded_default_against_reduced_scale();

}  // namespace siloscope::compare

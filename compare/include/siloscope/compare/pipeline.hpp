// The compare CLI's work, as library calls: run (or find cached) the DEM cases of a sweep, reduce
// and analyse them, or analyse given run files; write the table, the HDF5 summary and the plots.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "siloscope/compare/analysis.hpp"
#include "siloscope/compare/case_cache.hpp"
#include "siloscope/compare/ensemble.hpp"
#include "siloscope/compare/report.hpp"
#include "siloscope/compare/sweep.hpp"

namespace siloscope::compare {

struct SweepRun {
  std::vector<Case> packings;               // shared packings (empty unless shared)
  std::vector<std::vector<Case>> cases;     // [point][seed]
  SweepPlan plan;
  std::size_t started = 0;                  // DEM runs started by this call
  std::size_t total = 0;                    // distinct DEM cases of the sweep, packings included
  // Cases still queued or running (an executor that returns after submitting); the sweep can
  // be analysed only when this is 0. With shared packings still pending, cases is empty.
  std::size_t pending = 0;
};

// Plans the sweep, runs the missing packings, then the missing cases (runner.parallel at a time).
SweepRun run_sweep(const CaseCache& cache, const SweepOptions& options, const RunnerOptions& runner);
// The same through an executor (local processes or a batch queue).
SweepRun run_sweep(const CaseCache& cache, const SweepOptions& options, Executor& executor,
                   const RunnerOptions& runner);

// Reads the runs of every point and analyses them. The stage is the plan's unless overridden.
std::vector<PointResult> analyze_sweep(const SweepRun& run, EnsembleOptions ensemble,
                                       const AnalysisOptions& analysis);

// What seeds of one case share: the resolved scenario TOML without `seed`, `threads` and
// `initial.packing` (each seed of a shared-packing sweep starts from its own seed's packing).
std::string seed_group_key(const std::string& scenario_toml);

// Given run files: seeds of one case (the same seed_group_key) form one point, in own units (d = 1). The stage: ensemble.stage if set, else relax, motion or settle,
// the latest the runs have (settle with before_motion). Throws naming a file that cannot be read.
std::vector<PointResult> analyze_files(const std::vector<std::string>& paths,
                                       EnsembleOptions ensemble, bool before_motion,
                                       const AnalysisOptions& analysis, std::string* stage_used);

// run_file_reader.hpp's reader with the file named in every error.
dem::RunData read_run(const std::string& path);

struct OutputFiles {
  std::vector<std::filesystem::path> written;
  std::string plot_notice;
};
// DIR/table.{md,csv,json}, DIR/summary.h5 and DIR/plots/ (unless plots is false).
OutputFiles write_outputs(const std::filesystem::path& dir, const std::vector<PointResult>& rows,
                          const ReportContext& context, bool plots, const std::string& gnuplot);

}  // namespace siloscope::compare

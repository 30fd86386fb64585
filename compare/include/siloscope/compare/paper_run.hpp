// Running a paper plan on the case cache: the shared packings first, then every case started
// from its packing's run file, the cheapest first (so an interrupted set leaves whole figures of
// small cases behind). Then the figures, their tables and PNGs, and the claims.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "siloscope/compare/case_cache.hpp"
#include "siloscope/compare/executor.hpp"
#include "siloscope/compare/paper_claims.hpp"
#include "siloscope/compare/paper_plan.hpp"
#include "siloscope/compare/report.hpp"

namespace siloscope::compare {

struct PaperRun {
  PaperPlan plan;
  std::vector<Case> cases;  // resolved, in plan order
  std::size_t started = 0;  // DEM runs started by this call
  std::size_t pending = 0;  // cases left queued or running (Slurm --submit-only)
};

// Resolves every case (through `dem show`) and makes the missing run files through the executor;
// with cached_only, runs nothing (the figures then use the cases already in the cache).
PaperRun run_paper(const CaseCache& cache, const PaperPlan& plan, Executor& executor,
                   const RunnerOptions& runner, bool cached_only = false);

// What the HTML report shows of a paper run: the claims (when judged) and Fig. 5's rows after
// the wall motion (when Fig. 5 ran), with their context.
struct PaperReport {
  std::vector<ClaimResult> claims;
  std::vector<PointResult> fig5;
  ReportContext fig5_context;
};

// The figures of the plan into results/figN/ (table.md, data files, gnuplot scripts, PNGs when
// gnuplot runs) and, for the claims, results/claims.md. Returns the markdown printed to stdout;
// fills *report when given.
std::string write_paper_results(const PaperRun& run, const std::filesystem::path& results,
                                const std::string& gnuplot, bool claims,
                                PaperReport* report = nullptr);

}  // namespace siloscope::compare

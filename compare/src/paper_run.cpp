// Running a paper plan (see paper_run.hpp).
#include "siloscope/compare/paper_run.hpp"

#include <algorithm>
#include <numeric>

namespace siloscope::compare {

PaperRun run_paper(const CaseCache& cache, const PaperPlan& plan, Executor& executor,
                   const RunnerOptions& runner, bool cached_only) {
  PaperRun run;
  run.plan = plan;
  run.cases.resize(plan.cases.size());
  std::vector<Case> packings;
  std::vector<std::size_t> packing_index;
  for (std::size_t i = 0; i < plan.cases.size(); ++i)
    if (plan.cases[i].figure == "packing") {
      run.cases[i] = cache.resolve(plan.cases[i].spec);
      packings.push_back(run.cases[i]);
      packing_index.push_back(i);
    }
  RunnerOptions r = runner;
  if (!packings.empty() && !cached_only) {
    r.noun = "packings";
    run.started += cache.ensure(packings, executor, r);
    for (const Case& c : packings) run.pending += !c.done();
    if (run.pending > 0) return run;  // the cases name their packing's run file
  }
  for (const Case& c : packings) run.pending += cached_only && !c.done();
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    const PaperCase& c = plan.cases[i];
    if (c.figure == "packing") continue;
    // A case whose packing is not made yet cannot be resolved (dem checks the file).
    if (c.packing && !run.cases.at(*c.packing).done()) continue;
    CaseSpec spec = c.spec;
    if (c.packing)
      spec.sets.push_back("initial.packing=" + run.cases.at(*c.packing).run_path().string());
    run.cases[i] = cache.resolve(spec);
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return plan.cases[a].estimated_cpu_seconds < plan.cases[b].estimated_cpu_seconds;
  });
  std::vector<Case> rest;
  for (std::size_t i : order) rest.push_back(run.cases[i]);
  r.noun = "DEM cases";
  if (!cached_only) run.started += cache.ensure(rest, executor, r);
  for (const Case& c : rest) run.pending += !c.done();
  return run;
}

}  // namespace siloscope::compare

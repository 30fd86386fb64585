// The paper's six claims judged on measured numbers with error bars over seeds. Every verdict is
// "holds", "contradicted" or "undecided"; the rules (docs/convergence.md and compare/README.md):
// a difference or a bound is decisive when its 95 % Student-t interval over seeds, mean
// +- t_{n-1} se, lies on one side; otherwise the claim is undecided.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "siloscope/compare/html_report.hpp"
#include "siloscope/compare/statistics.hpp"

namespace siloscope::compare {

// A mean over n seeds with its standard error.
struct SeedMean {
  double mean = 0.0, se = 0.0;
  int n = 0;
  // Half-width of the 95 % interval, t_{n-1, 0.975} se (infinite for one seed).
  double half_width() const;
  double low() const { return mean - half_width(); }
  double high() const { return mean + half_width(); }
};
SeedMean seed_mean(const std::vector<double>& values);
// a - b of independent means; its degrees of freedom are the smaller sample's.
SeedMean difference(const SeedMean& a, const SeedMean& b);

struct ClaimResult {
  int number = 0;
  std::string claim;    // the paper's claim in a sentence
  std::string numbers;  // what was measured, with error bars
  std::string verdict;  // holds, contradicted, undecided
  std::string why;      // the rule's outcome in words
};

// Claim 1 (Fig. 2): M_app grows like the hydrostatic weight for small fills, then saturates.
// Per curve: r1 = M_app/M_fill after the first batch, s = dM_app/dM_fill over the last quarter of
// the fill. A curve holds when r1's interval is above 0.5, s's below 0.5 and r1 - s's above 0; it
// contradicts when s's interval is above 0.8 (no saturation) or r1's below 0.3 (no hydrostatic
// start). The claim holds when every curve holds, is contradicted when one contradicts.
struct BatchCurve {
  std::string label;  // e.g. "d = 2"
  SeedMean first_ratio, last_slope, final_ratio;
  double value = 0.0;  // the curve's d (Fig. 2) or mu_w (Fig. 3): claims 2 and 3 order by it
};
ClaimResult judge_saturation(const std::vector<BatchCurve>& curves);

// The batch samples of one batch-filling run (Figs. 2 and 3): how many were taken at rest (the
// kinetic energy per bead of the sample at the batch's step below ke_threshold; the others ran
// out of the batch's time budget while the column still moved), and the largest M_app/M_fill
// among them (above 1: the wall pulls the column down, an overshoot of the hydrostatic weight).
// A batch whose step has no sample is not counted at rest.
struct BatchRest {
  std::size_t at_rest = 0, batches = 0;
  double peak_ratio = 0.0;
};
BatchRest batch_rest(const std::vector<std::int64_t>& batch_step,
                     const std::vector<double>& batch_filling_mass,
                     const std::vector<double>& batch_apparent_mass,
                     const std::vector<std::int64_t>& sample_step,
                     const std::vector<double>& kinetic_energy_per_bead, double ke_threshold);

// Claim 2 (Fig. 2): larger beads, larger M_app/M_fill at full fill: the largest bead's final
// ratio minus the smallest's (curves in any order: they are sorted by value).
ClaimResult judge_bead_size(const std::vector<BatchCurve>& by_diameter);
// Claim 3 (Fig. 3): larger mu_w, smaller M_app: the smallest mu_w's final ratio minus the
// largest's (curves in any order: they are sorted by value).
ClaimResult judge_wall_friction(const std::vector<BatchCurve>& by_mu);

// One Fig. 5 point after (or before) the wall motion: the fit verdict and its numbers.
struct ProfilePoint {
  double mu_w = 0.0;
  std::string verdict;  // analysis verdict: "Janssen holds", "hydrostatic zone", "breaks down", ...
  Interval deviation;   // Janssen's RMS relative deviation
  Interval zone_a;      // Vanel-Clement's a, in d
};
// Claim 4: Janssen at mu_w >= 0.6, deviations at mu_w <= 0.4. Holds when every high-friction
// point is "Janssen holds" and every low one deviates ("breaks down" or "hydrostatic zone");
// contradicted when a high point deviates or a low point is "Janssen holds".
ClaimResult judge_janssen_by_friction(const std::vector<ProfilePoint>& after);
// Claim 5: a hydrostatic zone in the poured packing (before) that the wall motion removes
// (after). A zone is seen when a's interval starts at zone_min or deeper, absent when it ends
// above zone_min. Holds when it is seen before at more than half the points and nowhere after;
// contradicted when it is absent before at every point, or seen after at least as often as
// before (and somewhere).
ClaimResult judge_zone_removed(const std::vector<ProfilePoint>& before,
                               const std::vector<ProfilePoint>& after, double zone_min);
// Claim 6: the wall motion raises the shares of wall and pair contacts at the Coulomb limit:
// per seed, the share at the end of the motion minus at the end of the settle (averaged over
// the mu_w of the seed). Holds when both intervals are above 0, contradicted when one is below.
ClaimResult judge_coulomb_shares(const SeedMean& wall_gain, const SeedMean& pair_gain,
                                 const SeedMean& wall_before, const SeedMean& pair_before);

// The claims table (markdown), with the rule stated above it.
std::string format_claims(const std::vector<ClaimResult>& claims, const std::string& header);
// The same claims as the HTML report's rows.
std::vector<ClaimRow> claim_rows(const std::vector<ClaimResult>& claims);

}  // namespace siloscope::compare

// The six claims' verdicts (see paper_claims.hpp).
#include "siloscope/compare/paper_claims.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace siloscope::compare {
namespace {

std::string pm(const SeedMean& m, int digits = 3) {
  char buffer[96];
  if (m.n == 0) return "none";
  if (m.n < 2)
    std::snprintf(buffer, sizeof buffer, "%.*f (1 seed)", digits, m.mean);
  else
    std::snprintf(buffer, sizeof buffer, "%.*f +- %.*f [%.*f, %.*f]", digits, m.mean, digits, m.se,
                  digits, m.low(), digits, m.high());
  return buffer;
}

std::string interval(const Interval& i, double scale = 1.0, int digits = 1) {
  char buffer[96];
  if (i.has_interval())
    std::snprintf(buffer, sizeof buffer, "%.*f [%.*f, %.*f]", digits, scale * i.value, digits,
                  scale * i.low, digits, scale * i.high);
  else
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, scale * i.value);
  return buffer;
}

std::string g(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

bool deviates(const std::string& verdict) {
  return verdict == "breaks down" || verdict == "hydrostatic zone";
}

// The claim from per-part outcomes: contradicted if any part contradicts, holds if all hold.
std::string combine(int holds, int contradicted, int parts) {
  if (contradicted > 0) return "contradicted";
  if (parts > 0 && holds == parts) return "holds";
  return "undecided";
}

// Sign of an interval: +1 above 0, -1 below, 0 across.
int sign_of(const SeedMean& m) {
  if (m.n < 2) return 0;
  if (m.low() > 0) return 1;
  if (m.high() < 0) return -1;
  return 0;
}

ClaimResult judge_ordering(int number, const std::string& claim, const std::string& what,
                           std::vector<BatchCurve> curves, bool first_minus_last) {
  ClaimResult r{number, claim, "", "undecided", ""};
  // The figure lists its curves as their cases finished; the claim compares the extremes of d or
  // mu_w, whatever that order.
  std::stable_sort(curves.begin(), curves.end(),
                   [](const BatchCurve& x, const BatchCurve& y) { return x.value < y.value; });
  if (curves.size() < 2) {
    r.why = "fewer than two curves ran";
    return r;
  }
  std::string list;
  for (const BatchCurve& c : curves)
    list += (list.empty() ? "" : "; ") + c.label + ": " + pm(c.final_ratio);
  const BatchCurve& a = first_minus_last ? curves.front() : curves.back();
  const BatchCurve& b = first_minus_last ? curves.back() : curves.front();
  const SeedMean diff = difference(a.final_ratio, b.final_ratio);
  r.numbers = "M_app/M_fill at full fill: " + list + ". " + what + " (" + a.label + " minus " +
              b.label + "): " + pm(diff);
  switch (sign_of(diff)) {
    case 1:
      r.verdict = "holds";
      r.why = "the difference's 95% interval is above 0";
      break;
    case -1:
      r.verdict = "contradicted";
      r.why = "the difference's 95% interval is below 0: the opposite order";
      break;
    default:
      r.why = diff.n < 2 ? "one seed: no interval" : "the difference's 95% interval contains 0";
  }
  return r;
}

}  // namespace

double SeedMean::half_width() const {
  if (n < 2) return std::numeric_limits<double>::infinity();
  return gsl_cdf_tdist_Pinv(0.975, n - 1) * se;
}

SeedMean seed_mean(const std::vector<double>& values) {
  SeedMean m;
  m.n = static_cast<int>(values.size());
  if (m.n == 0) return m;
  for (double v : values) m.mean += v;
  m.mean /= m.n;
  if (m.n > 1) {
    double ss = 0;
    for (double v : values) ss += (v - m.mean) * (v - m.mean);
    m.se = std::sqrt(ss / (m.n - 1) / m.n);
  }
  return m;
}

SeedMean difference(const SeedMean& a, const SeedMean& b) {
  return {a.mean - b.mean, std::hypot(a.se, b.se), std::min(a.n, b.n)};
}

BatchRest batch_rest(const std::vector<std::int64_t>& batch_step,
                     const std::vector<double>& batch_filling_mass,
                     const std::vector<double>& batch_apparent_mass,
                     const std::vector<std::int64_t>& sample_step,
                     const std::vector<double>& kinetic_energy_per_bead, double ke_threshold) {
  BatchRest rest;
  const std::size_t n = std::min(batch_filling_mass.size(), batch_apparent_mass.size());
  rest.batches = n;
  for (std::size_t b = 0; b < n; ++b) {
    if (batch_filling_mass[b] > 0.0)
      rest.peak_ratio = std::max(rest.peak_ratio, batch_apparent_mass[b] / batch_filling_mass[b]);
    if (b >= batch_step.size()) continue;
    const auto sample = std::find(sample_step.begin(), sample_step.end(), batch_step[b]);
    const auto k = static_cast<std::size_t>(sample - sample_step.begin());
    if (sample != sample_step.end() && k < kinetic_energy_per_bead.size() &&
        kinetic_energy_per_bead[k] < ke_threshold)
      ++rest.at_rest;
  }
  return rest;
}

ClaimResult judge_saturation(const std::vector<BatchCurve>& curves) {
  ClaimResult r{1,
                "M_app grows like the hydrostatic weight for small fills, then saturates (Fig. 2)",
                "", "undecided", ""};
  int holds = 0, contradicted = 0;
  std::string why;
  for (const BatchCurve& c : curves) {
    const SeedMean gap = difference(c.first_ratio, c.last_slope);
    r.numbers += (r.numbers.empty() ? "" : "; ") + c.label + ": first batch M_app/M_fill " +
                 pm(c.first_ratio) + ", dM_app/dM_fill over the last quarter of the fill " +
                 pm(c.last_slope);
    const bool two = c.first_ratio.n >= 2 && c.last_slope.n >= 2;
    if (two && (c.last_slope.low() > 0.8 || c.first_ratio.high() < 0.3)) {
      ++contradicted;
      why += (why.empty() ? "" : "; ") + c.label +
             (c.last_slope.low() > 0.8 ? " does not saturate" : " has no hydrostatic start");
    } else if (two && c.first_ratio.low() > 0.5 && c.last_slope.high() < 0.5 && gap.low() > 0) {
      ++holds;
    } else {
      why += (why.empty() ? "" : "; ") + c.label + " within error bars";
    }
  }
  r.verdict = combine(holds, contradicted, static_cast<int>(curves.size()));
  r.why = curves.empty() ? "no curve ran"
          : r.verdict == "holds"
              ? "every curve starts above 0.5 of the hydrostatic load and its last quarter of "
                "fill adds below 0.5 of its weight (95% intervals)"
              : why;
  return r;
}

ClaimResult judge_bead_size(const std::vector<BatchCurve>& by_diameter) {
  return judge_ordering(2, "larger beads give a larger apparent mass at fixed silo size (Fig. 2)",
                        "largest minus smallest bead", by_diameter, false);
}

ClaimResult judge_wall_friction(const std::vector<BatchCurve>& by_mu) {
  return judge_ordering(3,
                        "larger mu_w gives a smaller apparent mass; mu_w = 0.2 closest to "
                        "hydrostatic (Fig. 3)",
                        "smallest minus largest mu_w", by_mu, true);
}

ClaimResult judge_janssen_by_friction(const std::vector<ProfilePoint>& after) {
  ClaimResult r{
      4, "after the motion, Janssen fits for mu_w = 0.6-1.0 and deviates for 0.2-0.4 (Fig. 5)", "",
      "undecided", ""};
  int holds = 0, contradicted = 0;
  std::string why;
  for (const ProfilePoint& p : after) {
    const bool high = p.mu_w >= 0.6 - 1e-9;
    r.numbers += (r.numbers.empty() ? "" : "; ") + std::string("mu_w ") + g(p.mu_w) + ": " +
                 p.verdict + ", RMS deviation " + interval(p.deviation, 100.0) + "%";
    const bool fits = p.verdict == "Janssen holds";
    if ((high && fits) || (!high && deviates(p.verdict))) {
      ++holds;
    } else if ((high && deviates(p.verdict)) || (!high && fits)) {
      ++contradicted;
      why += (why.empty() ? "" : "; ") + std::string("mu_w ") + g(p.mu_w) + " " + p.verdict;
    } else {
      why += (why.empty() ? "" : "; ") + std::string("mu_w ") + g(p.mu_w) + " " + p.verdict;
    }
  }
  auto high = [](const ProfilePoint& p) { return p.mu_w >= 0.6 - 1e-9; };
  const bool both = std::any_of(after.begin(), after.end(), high) &&
                    !std::all_of(after.begin(), after.end(), high);
  r.verdict = combine(both ? holds : -1, contradicted, static_cast<int>(after.size()));
  if (!both && contradicted == 0)
    why += std::string(why.empty() ? "" : "; ") + "only one side of mu_w = 0.6 has run";
  r.why = after.empty()          ? "no Fig. 5 point ran"
          : r.verdict == "holds" ? "every point's verdict is the one the paper reports"
                                 : why;
  return r;
}

ClaimResult judge_zone_removed(const std::vector<ProfilePoint>& before,
                               const std::vector<ProfilePoint>& after, double zone_min) {
  ClaimResult r{5,
                "a poured column has a hydrostatic zone (Vanel-Clement) that wall motion removes",
                "", "undecided", ""};
  auto seen = [&](const ProfilePoint& p) {
    return p.zone_a.has_interval() && p.zone_a.low >= zone_min;
  };
  auto absent = [&](const ProfilePoint& p) {
    return p.zone_a.has_interval() && p.zone_a.high < zone_min;
  };
  int seen_before = 0, absent_before = 0, seen_after = 0;
  for (const ProfilePoint& p : before) {
    seen_before += seen(p);
    absent_before += absent(p);
    r.numbers += (r.numbers.empty() ? "before: " : "; ") + std::string("mu_w ") + g(p.mu_w) +
                 " a = " + interval(p.zone_a, 1.0, 2) + " d";
  }
  std::string after_text;
  for (const ProfilePoint& p : after) {
    seen_after += seen(p);
    after_text += (after_text.empty() ? "after: " : "; ") + std::string("mu_w ") + g(p.mu_w) +
                  " a = " + interval(p.zone_a, 1.0, 2) + " d";
  }
  r.numbers += ". " + after_text + " (zone seen: a's interval from " + g(zone_min) + " d down)";
  const int n = static_cast<int>(before.size());
  char counts[128];
  std::snprintf(counts, sizeof counts, "zone seen at %d of %d points before, %d of %zu after",
                seen_before, n, seen_after, after.size());
  r.why = counts;
  if (before.empty() || after.empty()) {
    r.numbers = "-";
    r.why = "the Fig. 5 points did not run";
  } else if ((absent_before == n) || (seen_after > 0 && seen_after >= seen_before)) {
    r.verdict = "contradicted";
    r.why += absent_before == n ? " (absent before at every point)" : " (not removed)";
  } else if (2 * seen_before > n && seen_after == 0) {
    r.verdict = "holds";
  }
  return r;
}

ClaimResult judge_coulomb_shares(const SeedMean& wall_gain, const SeedMean& pair_gain,
                                 const SeedMean& wall_before, const SeedMean& pair_before) {
  ClaimResult r{6, "wall motion raises the share of wall and pair contacts at the Coulomb limit",
                "", "undecided", ""};
  r.numbers = "wall contacts: " + pm(wall_before, 4) + " before, change " + pm(wall_gain, 4) +
              "; pair contacts: " + pm(pair_before, 4) + " before, change " + pm(pair_gain, 4) +
              " (end of motion minus end of settle, per seed)";
  const int w = sign_of(wall_gain), p = sign_of(pair_gain);
  if (wall_gain.n == 0 || pair_gain.n == 0) {
    r.numbers.clear();
    r.why = "no Fig. 5 case ran";
  } else if (w < 0 || p < 0) {
    r.verdict = "contradicted";
    r.why = w < 0 ? "the wall share falls (95% interval below 0)"
                  : "the pair share falls (95% interval below 0)";
  } else if (w > 0 && p > 0) {
    r.verdict = "holds";
    r.why = "both rises' 95% intervals are above 0";
  } else if (wall_gain.n < 2 || pair_gain.n < 2) {
    r.why = "one seed: no interval";
  } else {
    r.why = w == 0 ? "the wall share's change is within its error bars"
                   : "the pair share's change is within its error bars";
  }
  return r;
}

std::string format_claims(const std::vector<ClaimResult>& claims, const std::string& header) {
  std::ostringstream out;
  out << header
      << "\n\n| # | claim | numbers (mean +- se over seeds [95% interval]) | verdict | why |\n"
      << "|---|---|---|---|---|\n";
  for (const ClaimResult& c : claims)
    out << "| " << c.number << " | " << c.claim << " | " << c.numbers << " | **" << c.verdict
        << "** | " << c.why << " |\n";
  return out.str();
}

std::vector<ClaimRow> claim_rows(const std::vector<ClaimResult>& claims) {
  std::vector<ClaimRow> rows;
  for (const ClaimResult& c : claims) rows.push_back({c.claim, c.numbers, c.verdict, c.why});
  return rows;
}

}  // namespace siloscope::compare

#include "siloscope/dem/thread_balance.hpp"

#include <algorithm>
#include <cmath>

namespace siloscope::dem {

void ThreadBalance::prepare(std::size_t threads, std::size_t blocks) {
  if (threads == this->threads() && blocks == blocks_) return;
  blocks_ = blocks;
  split_.assign(threads + 1, 0);
  for (std::size_t t = 0; t <= threads; ++t) split_[t] = blocks * t / threads;
  busy_.assign(threads, 0.0);
  steps_ = 0;
}

void ThreadBalance::end_step() {
  if (++steps_ < interval_) return;
  steps_ = 0;
  const std::size_t team = threads();
  if (team < 2 || blocks_ < 2 * team) {
    std::fill(busy_.begin(), busy_.end(), 0.0);
    return;
  }
  // Rate of each thread over the interval; a thread with no blocks or no measurable time keeps
  // the mean rate (it cannot be judged).
  std::vector<double> rate(team, 0.0);
  double known = 0.0;
  std::size_t known_count = 0;
  for (std::size_t t = 0; t < team; ++t) {
    const double blocks = static_cast<double>(end(t) - begin(t));
    if (blocks > 0 && busy_[t] > 0) {
      rate[t] = blocks / busy_[t];
      known += rate[t];
      ++known_count;
    }
  }
  std::fill(busy_.begin(), busy_.end(), 0.0);
  if (known_count == 0) return;
  for (std::size_t t = 0; t < team; ++t)
    if (rate[t] == 0.0) rate[t] = known / static_cast<double>(known_count);
  double total_rate = 0.0;
  for (double r : rate) total_rate += r;
  // New shares, half way from the old ones (damps the timer's noise); every thread keeps at
  // least one block.
  std::vector<std::size_t> next(team + 1, 0);
  double cumulative = 0.0;
  for (std::size_t t = 0; t + 1 < team; ++t) {
    const double old_share = static_cast<double>(end(t) - begin(t)) / static_cast<double>(blocks_);
    cumulative += 0.5 * (old_share + rate[t] / total_rate);
    const auto boundary = static_cast<std::size_t>(std::llround(cumulative * static_cast<double>(blocks_)));
    next[t + 1] = std::clamp(boundary, next[t] + 1, blocks_ - (team - 1 - t));
  }
  next[team] = blocks_;
  split_ = std::move(next);
}

}  // namespace siloscope::dem

// The force loop's split of row blocks among threads follows the threads' measured speed.
#include "siloscope/dem/thread_balance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using siloscope::dem::ThreadBalance;

namespace {
// One step in which thread t needs seconds_per_block[t] per block.
void run_step(ThreadBalance& balance, const std::vector<double>& seconds_per_block) {
  for (std::size_t t = 0; t < balance.threads(); ++t)
    balance.record(t, seconds_per_block[t] * static_cast<double>(balance.end(t) - balance.begin(t)));
  balance.end_step();
}
double slowest(const ThreadBalance& balance, const std::vector<double>& seconds_per_block) {
  double worst = 0;
  for (std::size_t t = 0; t < balance.threads(); ++t)
    worst = std::max(worst, seconds_per_block[t] * static_cast<double>(balance.end(t) - balance.begin(t)));
  return worst;
}
}  // namespace

TEST(ThreadBalance, StartsEvenAndCoversEveryBlockOnce) {
  ThreadBalance balance;
  balance.prepare(3, 10);
  ASSERT_EQ(balance.threads(), 3u);
  EXPECT_EQ(balance.begin(0), 0u);
  EXPECT_EQ(balance.end(0), 3u);
  EXPECT_EQ(balance.begin(1), 3u);
  EXPECT_EQ(balance.end(1), 6u);
  EXPECT_EQ(balance.begin(2), 6u);
  EXPECT_EQ(balance.end(2), 10u);
}

TEST(ThreadBalance, ASlowerThreadGetsFewerBlocksUntilBothFinishTogether) {
  // Thread 0 a quarter slower per block, as vCPU 0 here when both are busy (bench/README.md).
  const std::vector<double> cost{1.25e-6, 1.0e-6};
  ThreadBalance balance(50);
  balance.prepare(2, 1000);
  const double even = slowest(balance, cost);
  for (int step = 0; step < 49; ++step) run_step(balance, cost);
  EXPECT_EQ(balance.end(0), 500u) << "moved before the interval was over";
  for (int step = 0; step < 50 * 20; ++step) run_step(balance, cost);
  // Equal times: thread 0 takes 1000 * (1/1.25) / (1/1.25 + 1) = 444.4 blocks.
  EXPECT_NEAR(static_cast<double>(balance.end(0)), 444.4, 1.0);
  EXPECT_EQ(balance.begin(1), balance.end(0));
  EXPECT_EQ(balance.end(1), 1000u);
  // The step takes as long as the slowest thread: 625 us split evenly, 556 us balanced.
  EXPECT_LT(slowest(balance, cost), 0.9 * even);
  EXPECT_NEAR(slowest(balance, cost), 1000 / (1 / 1.25e-6 + 1 / 1.0e-6), 1e-6);
}

TEST(ThreadBalance, EveryThreadKeepsABlockHoweverSlow) {
  const std::vector<double> cost{1.0, 1e-9, 1e-9};
  ThreadBalance balance(1);
  balance.prepare(3, 30);
  for (int step = 0; step < 100; ++step) run_step(balance, cost);
  for (std::size_t t = 0; t < 3; ++t) EXPECT_GE(balance.end(t) - balance.begin(t), 1u) << t;
  EXPECT_EQ(balance.end(2), 30u);
}

TEST(ThreadBalance, ANewBlockCountOrTeamStartsEvenAgain) {
  const std::vector<double> cost{2.0, 1.0};
  ThreadBalance balance(1);
  balance.prepare(2, 100);
  for (int step = 0; step < 20; ++step) run_step(balance, cost);
  ASSERT_LT(balance.end(0), 40u);
  balance.prepare(2, 100);  // unchanged: the split stays
  EXPECT_LT(balance.end(0), 40u);
  balance.prepare(2, 120);  // beads added
  EXPECT_EQ(balance.end(0), 60u);
  balance.prepare(4, 120);
  EXPECT_EQ(balance.end(0), 30u);
  EXPECT_EQ(balance.threads(), 4u);
}

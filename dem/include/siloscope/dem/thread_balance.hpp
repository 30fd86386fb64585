// The split of the force loop's row blocks among threads, moved by the threads' measured busy
// time (as LAMMPS's `fix balance ... weight time` moves rank boundaries). A static even split
// waits for the slowest thread; on a virtual machine one vCPU may run a quarter slower than its
// sibling while both are busy (bench/README.md), and wall contacts make some rows dearer.
// The split changes only who computes what: every sum the force loop makes has the same order
// for any split, so the results are bit for bit the same.
#pragma once

#include <cstddef>
#include <vector>

namespace siloscope::dem {

class ThreadBalance {
 public:
  // Each thread reports its busy time every step; every `interval` steps the split moves.
  explicit ThreadBalance(int interval = 50) : interval_(interval) {}

  // Makes the split fit `threads` threads over `blocks` blocks: even, if either changed.
  void prepare(std::size_t threads, std::size_t blocks);
  // Thread t takes blocks [begin(t), end(t)).
  std::size_t begin(std::size_t t) const { return split_[t]; }
  std::size_t end(std::size_t t) const { return split_[t + 1]; }
  std::size_t threads() const { return split_.empty() ? 0 : split_.size() - 1; }

  // Thread t spent `seconds` on its blocks this step (each thread writes only its own entry).
  void record(std::size_t t, double seconds) { busy_[t] += seconds; }
  // Called once per step, outside the parallel region: every `interval` steps each thread gets
  // blocks in proportion to its measured rate (blocks per second), moving half the way there.
  void end_step();

 private:
  int interval_;
  int steps_ = 0;
  std::size_t blocks_ = 0;
  std::vector<std::size_t> split_;  // threads + 1 boundaries
  std::vector<double> busy_;        // seconds since the last move, per thread
};

}  // namespace siloscope::dem

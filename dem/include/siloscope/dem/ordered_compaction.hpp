// Order-preserving parallel compaction: what a serial loop over items [0, n) appending each
// item's outputs to one array produces, written by all the threads at once.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace siloscope::dem {

// Pass 1 counts each chunk of `chunk` items' outputs (count(i): how many item i gives), then
// `allocate(total)` sizes the output, and pass 2 writes item i's outputs from offset `at` on
// (write(i, at) returns the offset after them). Each chunk is written by one thread at the offset
// of the chunks before it, so the output is the serial loop's for any team. Call it outside a
// parallel region.
template <class Count, class Allocate, class Write>
void ordered_compaction(std::size_t n, std::size_t chunk, Count&& count, Allocate&& allocate,
                        Write&& write) {
  const std::size_t chunks = (n + chunk - 1) / chunk;
  std::vector<std::size_t> chunk_start(chunks + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    std::size_t outputs = 0;
    for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) outputs += count(i);
    chunk_start[c + 1] = outputs;
  }
  for (std::size_t c = 0; c < chunks; ++c) chunk_start[c + 1] += chunk_start[c];
  allocate(chunk_start[chunks]);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    std::size_t at = chunk_start[c];
    for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) at = write(i, at);
  }
}

}  // namespace siloscope::dem

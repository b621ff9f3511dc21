// The basin Monte Carlo (issue 13): seeded initial states drawn uniformly in
// a box, one run each, and what converges, what diverges and how fast. The
// density criterion promises convergence for almost every initial state
// (Theorem 6); this measures the promise, and where convergence is slow.
#pragma once

#include "state/run.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace tfgen::rt::state {

// The states drawn (index into x) and their intervals; every other state
// keeps its value in `base`.
struct Box {
  std::vector<int> index;
  std::vector<double> lo, hi;
  std::vector<double> base;  // n values
};

// Sample k of the sweep: a function of (seed, k) only, so that the samples
// do not depend on the number of threads (or of shards).
std::vector<double> draw(const Box& box, std::uint64_t seed, long long k);

struct BasinSample {
  std::vector<double> x0;
  RunStats stats;
};

struct BasinResult {
  std::vector<BasinSample> samples;  // in draw order
  long long converged = 0, diverged = 0, slow = 0;
  double t_median = kNaN, t_p95 = kNaN;  // time to converge, over the converged samples
  std::vector<long long> worst;          // diverged first, then slow, then the slowest converged (at most 10)
};

// Runs samples 0 .. count-1 on `threads` threads (each run stops when it
// converges or diverges); `done` is called now and then with the samples
// finished. With `only` (a shard, sim/shard.hpp): just those samples, the
// others left empty and the result not summarised.
BasinResult basin(const System& sys, const std::vector<double>& p, const Box& box, long long count, std::uint64_t seed,
                  RunSettings settings, int threads, const std::function<void(long long)>& done = {},
                  const std::vector<long long>* only = nullptr);

// The counts, quantiles and worst samples of r.samples (basin() does this).
void summarise(BasinResult& r);

}  // namespace tfgen::rt::state

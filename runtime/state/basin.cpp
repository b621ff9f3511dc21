#include "state/basin.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

namespace tfgen::rt::state {

namespace {

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The p-quantile of sorted values (linear interpolation between order statistics).
double quantile(const std::vector<double>& v, double p) {
  if (v.empty()) return kNaN;
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// Diverged before slow before converged; the slowest converged first.
int rank(const RunStats& s) { return s.outcome == Outcome::Diverged ? 0 : s.outcome == Outcome::Slow ? 1 : 2; }

}  // namespace

void summarise(BasinResult& r) {
  std::vector<double> times;
  for (const auto& s : r.samples) {
    if (s.stats.outcome == Outcome::Converged) ++r.converged, times.push_back(s.stats.t_converge);
    else if (s.stats.outcome == Outcome::Diverged) ++r.diverged;
    else ++r.slow;
  }
  std::sort(times.begin(), times.end());
  r.t_median = quantile(times, 0.5);
  r.t_p95 = quantile(times, 0.95);
  std::vector<long long> idx(r.samples.size());
  for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = static_cast<long long>(k);
  auto key = [&](long long k) { return r.samples[static_cast<std::size_t>(k)].stats; };
  std::stable_sort(idx.begin(), idx.end(), [&](long long a, long long b) {
    const RunStats sa = key(a), sb = key(b);
    if (rank(sa) != rank(sb)) return rank(sa) < rank(sb);
    return rank(sa) == 2 && sa.t_converge > sb.t_converge;
  });
  idx.resize(std::min<std::size_t>(idx.size(), 10));
  r.worst = idx;
}

std::vector<double> draw(const Box& box, std::uint64_t seed, long long k) {
  std::vector<double> x = box.base;
  for (std::size_t d = 0; d < box.index.size(); ++d) {
    const std::uint64_t h = splitmix64(splitmix64(seed) ^ splitmix64(static_cast<std::uint64_t>(k) * 64 + d));
    const double u = static_cast<double>(h >> 11) * 0x1.0p-53;  // uniform in [0, 1)
    x[static_cast<std::size_t>(box.index[d])] = box.lo[d] + u * (box.hi[d] - box.lo[d]);
  }
  return x;
}

BasinResult basin(const System& sys, const std::vector<double>& p, const Box& box, long long count, std::uint64_t seed,
                  RunSettings settings, int threads, const std::function<void(long long)>& done,
                  const std::vector<long long>* only) {
  settings.stop_when_converged = true;
  settings.integ.progress = nullptr;
  BasinResult r;
  r.samples.resize(static_cast<std::size_t>(count));
  std::atomic<long long> next{0}, finished{0};
  const long long todo = only ? static_cast<long long>(only->size()) : count;
  auto work = [&](bool report) {  // the calling thread also reports
    for (long long j; (j = next++) < todo;) {
      const long long k = only ? (*only)[static_cast<std::size_t>(j)] : j;
      BasinSample& s = r.samples[static_cast<std::size_t>(k)];
      s.x0 = draw(box, seed, k);
      s.stats = run(sys, s.x0, p, settings);
      const long long f = ++finished;
      if (report && done) done(f);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(work, false);
  work(true);
  for (auto& t : pool) t.join();
  if (done) done(finished);
  if (!only) summarise(r);
  return r;
}

}  // namespace tfgen::rt::state

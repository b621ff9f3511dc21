// ns per eval() call of generated controllers (Google Benchmark, -O2).
// Inputs are a fixed seeded point; the output is kept alive so the call is
// not optimised away, and the first input is nudged per iteration so the
// compiler cannot hoist the call out of the loop.
#include "tf_n3_m0_a0.hpp"
#include "tf_n3_m0_a0_sens_eta_1.hpp"
#include "tf_n4_m0.hpp"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

template <int N_IN, int N_PAR, int N_OUT, void (*Eval)(const double*, const double*, double*) noexcept>
static void BM_eval(benchmark::State& state) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  std::vector<double> in(N_IN), par(N_PAR), out(N_OUT);
  for (auto& x : in) x = u(rng);
  for (auto& x : par) x = u(rng);
  double nudge = 0.0;
  for (auto _ : state) {
    in[0] = 0.25 + nudge;
    Eval(in.data(), par.data(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    nudge = out[0] * 1e-300;
  }
}

BENCHMARK(BM_eval<tf_n3_m0_a0::N_IN, tf_n3_m0_a0::N_PAR, tf_n3_m0_a0::N_OUT, tf_n3_m0_a0::eval>)
    ->Name("eval/n3_rho3_a0_known");
BENCHMARK(BM_eval<tf_n4_m0::N_IN, tf_n4_m0::N_PAR, tf_n4_m0::N_OUT, tf_n4_m0::eval>)
    ->Name("eval/n4_rho4");
// Every ν_ij of (5.20) for x = η_1 at 4000 points (issue 4's goal: under
// 5 s), one Google Benchmark iteration per 4000 points.
static void BM_nu_4000(benchmark::State& state) {
  namespace s = tf_n3_m0_a0_sens_eta_1;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> in(s::N_IN * 4000), par{3.0, 3.0, 1.0, 1.0}, out(s::N_OUT);
  for (auto& x : in) x = u(rng);
  for (auto _ : state) {
    for (int p = 0; p < 4000; ++p) {
      s::eval(in.data() + p * s::N_IN, par.data(), out.data());
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
  }
}
BENCHMARK(BM_nu_4000)->Name("eval/nu_all_n3_eta1_4000_points")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

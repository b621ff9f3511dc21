// ns per firmware step (issue 6): step_euler (1 eval) and step_rk4 (4
// evals) of the n = ρ = 3, a0-known controller, double and float, the C++
// variant inlined here and the C variant compiled as C99 (bench/embedded_c.c),
// both at -O2 (Google Benchmark). The state is the closed loop's at t = 2 s
// (κ = 0.5, Chapter 5 plant), restored before every step, so every
// iteration does the same work; y is nudged so the call cannot be hoisted.
#include "bench_emb_c_d_step.h"
#include "bench_emb_c_f_step.h"
#include "bench_emb_d_step.hpp"
#include "bench_emb_f_step.hpp"

#include "../tests/embedded_loop.hpp"

#include <benchmark/benchmark.h>

extern "C" {
double bench_c_d_euler(bench_emb_c_d_state* s, double y, const double* yr, const double* par, double dt);
double bench_c_d_rk4(bench_emb_c_d_state* s, double y, const double* yr, const double* par, double dt);
float bench_c_f_euler(bench_emb_c_f_state* s, float y, const float* yr, const float* par, float dt);
float bench_c_f_rk4(bench_emb_c_f_state* s, float y, const float* yr, const float* par, float dt);
}

namespace {

// The loop's state at t = 2 s and the inputs of the next period.
template <class T>
struct Point {
  bench_emb_d::State s;
  T y, yr[4], par[20];
  Point() {
    emb::Setup su;
    su.t_end = 2.0;
    emb::run<double>(
        su, [](bench_emb_d::State& x) { bench_emb_d::init(x, nullptr, 1.0); },
        [](bench_emb_d::State& x, double yy, const double* r, const double* p, double h) {
          return bench_emb_d::step_rk4(x, yy, r, p, h);
        },
        [](const bench_emb_d::State& x) { return x.status; }, s);
    y = static_cast<T>(s.z[0] + 1.0);
    const double r[4] = {1.0, 1e-3, -1e-3, 1e-3};
    for (int j = 0; j < 4; ++j) yr[j] = static_cast<T>(r[j]);
    emb::ch5_params(par, 0.5);
  }
  template <class S>
  void load(S& x) const {
    for (int i = 0; i < 3; ++i) {
      x.eta[i] = static_cast<T>(s.eta[i]);
      x.lambda[i] = static_cast<T>(s.lambda[i]);
      x.theta_hat[i] = static_cast<T>(s.theta_hat[i]);
    }
    x.rho_hat = static_cast<T>(s.rho_hat);
    for (auto& c : x.carry) c = 0;
    x.status = 0;
  }
};

template <class T, class S, class F>
void run(benchmark::State& state, F step) {
  const Point<T> p;
  S x{};
  T nudge = 0;
  for (auto _ : state) {
    p.load(x);
    const T u = step(x, p.y + nudge, p.yr, p.par, static_cast<T>(1e-3));
    benchmark::DoNotOptimize(u);
    benchmark::ClobberMemory();
    nudge = u * static_cast<T>(1e-30);
  }
  if (x.status != 0) state.SkipWithError("step did not return STATUS_OK");
}

}  // namespace

static void BM_cpp_d_euler(benchmark::State& st) { run<double, bench_emb_d::State>(st, [](auto& x, double y, const double* r, const double* p, double h) { return bench_emb_d::step_euler(x, y, r, p, h); }); }
static void BM_cpp_d_rk4(benchmark::State& st) { run<double, bench_emb_d::State>(st, [](auto& x, double y, const double* r, const double* p, double h) { return bench_emb_d::step_rk4(x, y, r, p, h); }); }
static void BM_cpp_f_euler(benchmark::State& st) { run<float, bench_emb_f::State>(st, [](auto& x, float y, const float* r, const float* p, float h) { return bench_emb_f::step_euler(x, y, r, p, h); }); }
static void BM_cpp_f_rk4(benchmark::State& st) { run<float, bench_emb_f::State>(st, [](auto& x, float y, const float* r, const float* p, float h) { return bench_emb_f::step_rk4(x, y, r, p, h); }); }
static void BM_c_d_euler(benchmark::State& st) { run<double, bench_emb_c_d_state>(st, [](auto& x, double y, const double* r, const double* p, double h) { return bench_c_d_euler(&x, y, r, p, h); }); }
static void BM_c_d_rk4(benchmark::State& st) { run<double, bench_emb_c_d_state>(st, [](auto& x, double y, const double* r, const double* p, double h) { return bench_c_d_rk4(&x, y, r, p, h); }); }
static void BM_c_f_euler(benchmark::State& st) { run<float, bench_emb_c_f_state>(st, [](auto& x, float y, const float* r, const float* p, float h) { return bench_c_f_euler(&x, y, r, p, h); }); }
static void BM_c_f_rk4(benchmark::State& st) { run<float, bench_emb_c_f_state>(st, [](auto& x, float y, const float* r, const float* p, float h) { return bench_c_f_rk4(&x, y, r, p, h); }); }
BENCHMARK(BM_cpp_d_euler)->Name("step/cpp_double_euler");
BENCHMARK(BM_cpp_d_rk4)->Name("step/cpp_double_rk4");
BENCHMARK(BM_cpp_f_euler)->Name("step/cpp_float_euler");
BENCHMARK(BM_cpp_f_rk4)->Name("step/cpp_float_rk4");
BENCHMARK(BM_c_d_euler)->Name("step/c_double_euler");
BENCHMARK(BM_c_d_rk4)->Name("step/c_double_rk4");
BENCHMARK(BM_c_f_euler)->Name("step/c_float_euler");
BENCHMARK(BM_c_f_rk4)->Name("step/c_float_rk4");

BENCHMARK_MAIN();

// Eval time of a `tfgen strict` controller beside the SymPy peer's C
// (bench/strict.sh, issue 15): both compiled into this one driver with the same
// compiler and flags, called over the same seeded points (x, yr, theta_hat in
// [-1, 1], c in [0.5, 3], kappa in [0, 1], Gamma = A A' + I/2), tfgen and
// peer alternating, the minimum over 15 rounds.
// Build: g++ -O2 -std=c++17 -DCTL_HEADER='"NAME.hpp"' -DCTL_NS=NAME
//        -DPEER_HEADER='"peer.h"' strict_eval.cpp
// Prints one JSON line {"tfgen_ns", "peer_ns", "max_rel_diff"}.
// strict_eval ctl|peer: one sweep of the points through run_ctl / run_peer
// only, for `valgrind --tool=callgrind --toggle-collect=run_ctl` (the
// instructions per call are the count / 256; they do not depend on the load).
#include CTL_HEADER
#include PEER_HEADER

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr int kPoints = 256;

struct Points {
  std::vector<double> in, par;
};

// Slots of spec section 5: c[1..n] first, Gamma last (p x p, row-major).
Points make_points(int n, int p) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> box(-1.0, 1.0), gain(0.5, 3.0), unit(0.0, 1.0), a(-1.0, 1.0);
  Points pts;
  for (int k = 0; k < kPoints; ++k) {
    for (int i = 0; i < CTL_NS::N_IN; ++i) pts.in.push_back(box(rng));
    const int scalars = CTL_NS::N_PAR - p * p;  // c[1..n], then kappa[1..n] (damping only)
    for (int i = 0; i < scalars; ++i) pts.par.push_back(i < n ? gain(rng) : unit(rng));
    std::vector<double> A(p * p);
    for (double& v : A) v = a(rng);
    for (int i = 0; i < p; ++i)
      for (int j = 0; j < p; ++j) {
        double g = i == j ? 0.5 : 0.0;
        for (int m = 0; m < p; ++m) g += A[i * p + m] * A[j * p + m];
        pts.par.push_back(g);
      }
  }
  return pts;
}

using Eval = void (*)(const double*, const double*, double*);

// ns per call over `passes` sweeps of the points; the outputs go into a sink.
double time_eval(Eval f, const Points& pts, int passes, double& sink) {
  double out[CTL_NS::N_OUT];
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < passes; ++r)
    for (int k = 0; k < kPoints; ++k) {
      f(&pts.in[k * CTL_NS::N_IN], &pts.par[k * CTL_NS::N_PAR], out);
      sink += out[0];
    }
  const std::chrono::duration<double, std::nano> dt = std::chrono::steady_clock::now() - t0;
  return dt.count() / (double(passes) * kPoints);
}

volatile double g_sink;  // a side effect: the compiler may not merge repeated sweeps

double sweep(Eval f, const Points& pts) {
  double out[CTL_NS::N_OUT], sink = 0.0;
  for (int k = 0; k < kPoints; ++k) {
    f(&pts.in[k * CTL_NS::N_IN], &pts.par[k * CTL_NS::N_PAR], out);
    sink += out[0];
  }
  g_sink = sink;
  return sink;
}

}  // namespace

extern "C" __attribute__((noinline)) double run_ctl(const Points& pts) {
  return sweep([](const double* i, const double* q, double* o) { CTL_NS::eval(i, q, o); }, pts);
}
extern "C" __attribute__((noinline)) double run_peer(const Points& pts) {
  return sweep([](const double* i, const double* q, double* o) { peer_eval(i, q, o); }, pts);
}

int main(int argc, char** argv) {
  // N_IN = n + (n + 1) + p, N_OUT = 1 + p + n (spec section 5)
  constexpr int n = CTL_NS::N_IN - CTL_NS::N_OUT, p = CTL_NS::N_OUT - 1 - n;
  const Points pts = make_points(n, p);
  if (argc > 1) {  // one sweep, for callgrind
    std::printf("%g\n", std::string(argv[1]) == "ctl" ? run_ctl(pts) : run_peer(pts));
    return 0;
  }
  const Eval ctl = [](const double* i, const double* q, double* o) { CTL_NS::eval(i, q, o); };
  const Eval peer = [](const double* i, const double* q, double* o) { peer_eval(i, q, o); };
  double worst = 0.0;
  for (int k = 0; k < kPoints; ++k) {
    double a[CTL_NS::N_OUT], b[CTL_NS::N_OUT];
    ctl(&pts.in[k * CTL_NS::N_IN], &pts.par[k * CTL_NS::N_PAR], a);
    peer(&pts.in[k * CTL_NS::N_IN], &pts.par[k * CTL_NS::N_PAR], b);
    for (int j = 0; j < CTL_NS::N_OUT; ++j)  // where the values overflow (n = 7) there is nothing to compare
      if (std::isfinite(b[j])) worst = std::max(worst, std::abs(a[j] - b[j]) / std::max(std::abs(b[j]), 1e-300));
  }
  double sink = 0.0;
  int passes = 1;  // calibrate: one measurement takes at least 50 ms
  while (time_eval(ctl, pts, passes, sink) * passes * kPoints < 5e7 && passes < (1 << 20)) passes *= 2;
  double best_ctl = 1e300, best_peer = 1e300;
  for (int round = 0; round < 15; ++round) {
    best_ctl = std::min(best_ctl, time_eval(ctl, pts, passes, sink));
    best_peer = std::min(best_peer, time_eval(peer, pts, passes, sink));
  }
  std::printf("{\"tfgen_ns\": %.2f, \"peer_ns\": %.2f, \"max_rel_diff\": %.3g, \"sink\": %.3g}\n", best_ctl, best_peer,
              worst, sink);
}

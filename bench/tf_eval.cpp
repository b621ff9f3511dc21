// Eval cost of a tfgen tuning-functions controller beside its SymPy-CSE peer
// (bench/tf.sh, bench/tf_peer.py): both compiled into this one driver with
// the same compiler and flags and called over the same seeded points (inputs
// in [-1, 1], rho_hat in [0.5, 1.5]; parameters in [0.5, 2], sgn_b = 1,
// Gamma = A A' + I/2).
//   tf_eval          ns per call, tfgen and peer alternating, the minimum of
//                    15 rounds; one JSON line {"tfgen_ns", "peer_ns", "max_rel_diff"}
//   tf_eval ctl|peer one sweep of the points through run_ctl / run_peer only,
//                    for `valgrind --tool=callgrind --toggle-collect=run_ctl`
//                    (instructions per call = the count / 256)
// Build: g++ -O2 -std=c++17 -DCTL_HEADER='"NAME.hpp"' -DCTL_NS=NAME
//        -DPEER_HEADER='"peer.h"' tf_eval.cpp
#include CTL_HEADER
#include PEER_HEADER

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr int kPoints = 256;

struct Points {
  std::vector<double> in, par;
};

Points make_points() {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> box(-1.0, 1.0), pos(0.5, 1.5), gain(0.5, 2.0), a(-1.0, 1.0);
  const int q = CTL_NS::Q;
  Points pts;
  for (int k = 0; k < kPoints; ++k) {
    for (int i = 0; i < CTL_NS::N_IN; ++i)
      pts.in.push_back(std::string(CTL_NS::IN_NAMES[i]) == "rho_hat" ? pos(rng) : box(rng));
    std::vector<double> A(q * q);
    for (double& v : A) v = a(rng);
    for (int j = 0; j < CTL_NS::N_PAR; ++j) {
      const std::string name = CTL_NS::PAR_NAMES[j];
      double v = gain(rng);
      if (name == "sgn_b") v = 1.0;
      int r = 0, c = 0;
      if (std::sscanf(name.c_str(), "Gamma[%d][%d]", &r, &c) == 2) {
        v = r == c ? 0.5 : 0.0;
        for (int m = 0; m < q; ++m) v += A[(r - 1) * q + m] * A[(c - 1) * q + m];
      }
      pts.par.push_back(v);
    }
  }
  return pts;
}

using Eval = void (*)(const double*, const double*, double*);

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
  const Points pts = make_points();
  if (argc > 1) {  // one sweep, for callgrind
    const double s = std::strcmp(argv[1], "ctl") == 0 ? run_ctl(pts) : run_peer(pts);
    std::printf("%g\n", s);
    return 0;
  }
  double worst = 0.0;
  for (int k = 0; k < kPoints; ++k) {
    double a[CTL_NS::N_OUT], b[CTL_NS::N_OUT];
    CTL_NS::eval(&pts.in[k * CTL_NS::N_IN], &pts.par[k * CTL_NS::N_PAR], a);
    peer_eval(&pts.in[k * CTL_NS::N_IN], &pts.par[k * CTL_NS::N_PAR], b);
    for (int j = 0; j < CTL_NS::N_OUT; ++j)
      if (std::isfinite(b[j])) worst = std::max(worst, std::abs(a[j] - b[j]) / std::max(std::abs(b[j]), 1e-300));
  }
  const auto ns = [&](double (*run)(const Points&), int passes, double& sink) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < passes; ++r) sink += run(pts);
    const std::chrono::duration<double, std::nano> dt = std::chrono::steady_clock::now() - t0;
    return dt.count() / (double(passes) * kPoints);
  };
  double sink = 0.0;
  int passes = 1;  // calibrate: one measurement takes at least 50 ms
  while (ns(run_ctl, passes, sink) * passes * kPoints < 5e7 && passes < (1 << 20)) passes *= 2;
  double best_ctl = 1e300, best_peer = 1e300;
  for (int round = 0; round < 15; ++round) {
    best_ctl = std::min(best_ctl, ns(run_ctl, passes, sink));
    best_peer = std::min(best_peer, ns(run_peer, passes, sink));
  }
  std::printf("{\"tfgen_ns\": %.2f, \"peer_ns\": %.2f, \"max_rel_diff\": %.3g, \"sink\": %.3g}\n", best_ctl, best_peer,
              worst, sink);
}

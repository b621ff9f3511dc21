// Sampling limits of the firmware step (issue 6, docs/embedded.md): the
// largest control period dt at which the loop of tests/embedded_loop.hpp
// (Chapter 5 plant, n = ρ = 3, a0 = 0 known, κ = c_i = d_i = γ, Γ = κI)
// stays stable, for step_euler and step_rk4 in double and float, and for
// the runtime's RK4 (plant and controller integrated together, u continuous
// inside the step) at the same dt.
//
// "Stable at dt": 20 s without a status other than OK, |u| and |y| below
// 1e6, and max |y − y_r| over t ≥ 15 s below 1e-2. The limit is found by
// bisection in log dt between a stable and an unstable period (assuming one
// crossing; the program checks 0.5x and 0.9x the limit as well), to 0.5 %.
//
// Also: max |y − y_r| over t ≥ 15 s at dt = 1e-3 s, κ = 0.5, for every
// method (the tracking test of tests/embedded_test.cpp), and the float
// variant against double over a κ sweep.
//
// Usage: embedded_limits [a1 ...]   (default: 5 -1), prints markdown tables
// (about 4 minutes).
#include "bench_emb_d_step.hpp"
#include "bench_emb_f_step.hpp"
#include "embedded_loop.hpp"

#include "tfloop/closed_loop.hpp"
#include "tfloop/options.hpp"
#include "tfloop/sampling.hpp"
#include "tfloop/record.hpp"
#include "tfloop/simulate.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace {

struct Outcome {
  bool stable = false;
  double tail = 0;
  double t_stop = 0;
};

constexpr double kTailLimit = 1e-2;

Outcome firmware(double a1, double kappa, double dt, bool euler, bool single) {
  emb::Setup su;
  su.a1 = a1;
  su.kappa = kappa;
  su.dt = dt;
  emb::Run r;
  if (single) {
    bench_emb_f::State s;
    r = emb::run<float>(
        su, [](bench_emb_f::State& x) { bench_emb_f::init(x, nullptr, 1.0f); },
        [euler](bench_emb_f::State& x, float y, const float* yr, const float* p, float h) {
          return euler ? bench_emb_f::step_euler(x, y, yr, p, h) : bench_emb_f::step_rk4(x, y, yr, p, h);
        },
        [](const bench_emb_f::State& x) { return x.status; }, s);
  } else {
    bench_emb_d::State s;
    r = emb::run<double>(
        su, [](bench_emb_d::State& x) { bench_emb_d::init(x, nullptr, 1.0); },
        [euler](bench_emb_d::State& x, double y, const double* yr, const double* p, double h) {
          return euler ? bench_emb_d::step_euler(x, y, yr, p, h) : bench_emb_d::step_rk4(x, y, yr, p, h);
        },
        [](const bench_emb_d::State& x) { return x.status; }, s);
  }
  return {r.finished && r.tail < kTailLimit, r.tail, r.t_stop};
}

Outcome runtime_rk4(double a1, double kappa, double dt) {
  using namespace tfgen::rt;
  const Controller ctl = TFGEN_LINKED_CONTROLLER(bench_emb_d);
  char plant_text[64];
  std::snprintf(plant_text, sizeof plant_text, "b0=1,a2=1,a1=%.17g", a1);
  const Plant plant = parse_plant(plant_text, 3, 0, {{3, 0.0}});
  Reference ref;
  ref.D = thesis_reference_filter(3);
  ref.r = parse_signal("step");
  ClosedLoop loop(ctl, plant, {0, 1, 2}, kappa_gains(default_filter_gains(3), 3, 3, kappa), ref);
  SimOptions so;
  so.method = Method::RK4;
  so.dt = dt;
  so.sample = dt * std::max(1.0, std::round(0.01 / dt));  // a whole number of steps: h = dt
  so.t_end = 20.0;
  RunStats stats;
  stats.tail_from = 15.0;
  const SimResult res = simulate(loop, loop.default_state(), so, [&](const double* s, const Signals& g) { stats.add(loop, s, g); });
  return {res.finished && stats.e_inf_tail >= 0 && stats.e_inf_tail < kTailLimit, stats.e_inf_tail, res.t_stop};
}

struct Limit {
  double dt = 0;      // largest stable period found
  double tail = 0;    // tracking error there
  bool checked = true;  // 0.5x and 0.9x also stable
};

Limit find_limit(const std::function<Outcome(double)>& f, double lo, double hi) {
  Limit L;
  if (!f(lo).stable) {
    std::fprintf(stderr, "unstable at the smallest period %g\n", lo);
    return L;
  }
  if (f(hi).stable) {
    std::fprintf(stderr, "stable at the largest period %g\n", hi);
    return {hi, f(hi).tail, true};
  }
  while (hi / lo > 1.005) {
    const double mid = std::sqrt(lo * hi);
    (f(mid).stable ? lo : hi) = mid;
  }
  L.dt = lo;
  L.tail = f(lo).tail;
  L.checked = f(0.5 * lo).stable && f(0.9 * lo).stable;
  return L;
}

// Float against double along the loop at period dt (RK4 step, a1 given):
// u and y of the two runs, and the float eval's own rounding (the double
// eval at the float run's inputs, converted exactly).
struct FloatError {
  double du = 0, du_eval = 0, dy = 0, tail_d = 0, tail_f = 0;
  bool ok = false;
};

FloatError float_error(double a1, double kappa, double dt) {
  emb::Setup su;
  su.a1 = a1;
  su.kappa = kappa;
  su.dt = dt;
  su.record = true;
  bench_emb_d::State sd;
  const emb::Run d = emb::run<double>(
      su, [](bench_emb_d::State& x) { bench_emb_d::init(x, nullptr, 1.0); },
      [](bench_emb_d::State& x, double y, const double* yr, const double* p, double h) { return bench_emb_d::step_rk4(x, y, yr, p, h); },
      [](const bench_emb_d::State& x) { return x.status; }, sd);
  double du_eval = 0;
  double par_d[20];
  emb::ch5_params(par_d, kappa);
  bench_emb_f::State sf;
  const emb::Run f = emb::run<float>(
      su, [](bench_emb_f::State& x) { bench_emb_f::init(x, nullptr, 1.0f); },
      [&](bench_emb_f::State& x, float y, const float* yr, const float* p, float h) {
        // The double eval at exactly this step's float inputs.
        double in[bench_emb_d::N_IN], out[bench_emb_d::N_OUT];
        in[0] = y;
        for (int j = 0; j < 4; ++j) in[1 + j] = yr[j];
        for (int i = 0; i < 3; ++i) in[5 + i] = x.eta[i], in[8 + i] = x.lambda[i], in[11 + i] = x.theta_hat[i];
        in[14] = x.rho_hat;
        bench_emb_d::eval(in, par_d, out);
        const float u = bench_emb_f::step_rk4(x, y, yr, p, h);
        du_eval = std::max(du_eval, std::fabs(static_cast<double>(u) - out[0]));
        return u;
      },
      [](const bench_emb_f::State& x) { return x.status; }, sf);
  FloatError e;
  e.ok = d.finished && f.finished;
  if (!e.ok) return e;
  for (std::size_t k = 0; k < d.u.size(); ++k) {
    e.du = std::max(e.du, std::fabs(f.u[k] - d.u[k]));
    e.dy = std::max(e.dy, std::fabs(f.y[k] - d.y[k]));
  }
  e.du /= d.u_inf;
  e.du_eval = du_eval / d.u_inf;
  e.tail_d = d.tail;
  e.tail_f = f.tail;
  return e;
}

// The limit predicted from the Jacobian (tfloop/sampling.hpp): one 20 s run of
// the continuous loop (auto), its states every 0.05 s, the one-period map.
double predicted(double a1, double kappa, tfgen::rt::FirmwareStep step) {
  using namespace tfgen::rt;
  const Controller ctl = TFGEN_LINKED_CONTROLLER(bench_emb_d);
  char plant_text[64];
  std::snprintf(plant_text, sizeof plant_text, "b0=1,a2=1,a1=%.17g", a1);
  Reference ref;
  ref.D = thesis_reference_filter(3);
  ref.r = parse_signal("step");
  ClosedLoop loop(ctl, parse_plant(plant_text, 3, 0, {{3, 0.0}}), {0, 1, 2},
                  kappa_gains(default_filter_gains(3), 3, 3, kappa), ref);
  SimOptions so;
  so.method = Method::Auto;
  so.jacobian = [&loop](const double* x, double t, double* J, double* d) { loop.jacobian(x, t, J, d); };
  so.t_end = 20.0, so.sample = 0.05, so.rtol = 1e-7, so.atol = 1e-10;
  std::vector<std::pair<double, std::vector<double>>> states;
  simulate(loop, loop.default_state(), so, [&](const double* x, const Signals& g) {
    states.emplace_back(g.t, std::vector<double>(x, x + loop.size()));
  });
  return sampling_limit(loop, states, step);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> a1s;
  for (int i = 1; i < argc; ++i) a1s.push_back(std::atof(argv[i]));
  if (a1s.empty()) a1s = {5.0, -1.0};
  // Tracking at the runtime's default period, κ = 0.5.
  std::printf("| plant | runtime RK4 | step_euler, double | step_rk4, double | step_euler, float | step_rk4, float |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (double a1 : a1s) {
    std::printf("| a1 = %g | %.3e | %.3e | %.3e | %.3e | %.3e |\n", a1, runtime_rk4(a1, 0.5, 1e-3).tail,
                firmware(a1, 0.5, 1e-3, true, false).tail, firmware(a1, 0.5, 1e-3, false, false).tail,
                firmware(a1, 0.5, 1e-3, true, true).tail, firmware(a1, 0.5, 1e-3, false, true).tail);
  }
  std::printf("\n| plant | kappa | method | largest stable dt [s] | max abs(y - yr), t >= 15 s, there | 0.5x, 0.9x stable |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (double a1 : a1s) {
    for (double kappa : {0.5, 2.0}) {
      const double lo = kappa < 1 ? 1e-4 : 2e-6, hi = kappa < 1 ? 2e-2 : 1e-3;
      struct M {
        const char* name;
        std::function<Outcome(double)> f;
      };
      const std::vector<M> methods = {
          {"step_euler, double", [&](double dt) { return firmware(a1, kappa, dt, true, false); }},
          {"step_rk4, double", [&](double dt) { return firmware(a1, kappa, dt, false, false); }},
          {"step_euler, float", [&](double dt) { return firmware(a1, kappa, dt, true, true); }},
          {"step_rk4, float", [&](double dt) { return firmware(a1, kappa, dt, false, true); }},
          {"runtime RK4 (u continuous)", [&](double dt) { return runtime_rk4(a1, kappa, dt); }},
      };
      for (const auto& m : methods) {
        const Limit L = find_limit(m.f, lo, hi);
        std::printf("| a1 = %g | %g | %s | %.3g | %.3g | %s |\n", a1, kappa, m.name, L.dt, L.tail,
                    L.checked ? "yes" : "no");
        std::fflush(stdout);
      }
    }
  }
  // The limit predicted from the Jacobian against the bisection, with the time each takes.
  std::printf("\n| plant | kappa | step | predicted (Jacobian) | time | bisection | time | predicted / bisection | time ratio |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (double a1 : a1s)
    for (double kappa : {0.5, 1.0, 2.0})
      for (bool euler : {true, false}) {
        auto t0 = std::chrono::steady_clock::now();
        const double p = predicted(a1, kappa, euler ? tfgen::rt::FirmwareStep::Euler : tfgen::rt::FirmwareStep::Rk4);
        const double tp = seconds_since(t0);
        t0 = std::chrono::steady_clock::now();
        const Limit L = find_limit([&](double dt) { return firmware(a1, kappa, dt, euler, false); }, 2e-6, 2e-2);
        const double tb = seconds_since(t0);
        std::printf("| a1 = %g | %g | %s | %.3g s | %.2f s | %.3g s | %.1f s | %.3f | %.0fx |\n", a1, kappa,
                    euler ? "step_euler" : "step_rk4", p, tp, L.dt, tb, p / L.dt, tb / tp);
        std::fflush(stdout);
      }
  // Float against double, κ sweep, at half the double RK4 step's limit.
  std::printf("\n| plant | kappa | dt [s] | max abs(u_f - u_d) / max abs(u_d) | float eval alone | max abs(y_f - y_d) |"
              " max abs(y - yr), t >= 15 s: double | float |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (double a1 : a1s) {
    for (double kappa : {0.25, 0.5, 1.0, 1.5, 2.0}) {
      const Limit L = find_limit([&](double dt) { return firmware(a1, kappa, dt, false, false); }, 2e-6, 2e-2);
      // Half the limit, rounded down to 1, 2 or 5 times a power of ten.
      const double half = 0.5 * L.dt, p10 = std::pow(10.0, std::floor(std::log10(half)));
      const double dt = half >= 5 * p10 ? 5 * p10 : half >= 2 * p10 ? 2 * p10 : p10;
      const FloatError e = float_error(a1, kappa, dt);
      if (!e.ok) {
        std::printf("| a1 = %g | %g | %.3g | run failed | | | | |\n", a1, kappa, dt);
        continue;
      }
      std::printf("| a1 = %g | %g | %.3g | %.2e | %.2e | %.2e | %.2e | %.2e |\n", a1, kappa, dt, e.du, e.du_eval, e.dy,
                  e.tail_d, e.tail_f);
      std::fflush(stdout);
    }
  }
  return 0;
}

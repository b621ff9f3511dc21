#include "simulate.hpp"

#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace tfgen::rt {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

const char* method_name(Method m) { return m == Method::RK4 ? "rk4" : "adaptive"; }

namespace {

// The first signal that is not finite or out of bound, or empty.
std::string check(const ClosedLoop& loop, const double* s, const Signals& g, double bound) {
  const auto& names = loop.state_names();
  auto bad = [bound](double v) { return !std::isfinite(v) || std::fabs(v) > bound; };
  auto what = [bound](double v) { return std::isfinite(v) ? fmt::format("|{}| exceeds the bound {}", v, bound) : std::string("is not finite"); };
  for (int i = 0; i < loop.size(); ++i)
    if (bad(s[i]) && i != loop.int_z2()) return names[i] + " " + what(s[i]);
  if (bad(g.u)) return "u " + what(g.u);
  if (!std::isfinite(g.V)) return "V is not finite";
  for (int i = 0; i < g.z.size(); ++i)
    if (!std::isfinite(g.z[i])) return fmt::format("z[{}] is not finite", i + 1);
  return {};
}

// Flush-to-zero and denormals-are-zero for the duration of a run: decaying
// signals (the reference filter's derivatives, ε) otherwise reach subnormal
// numbers after a few hundred seconds and every operation on them costs
// ~100 cycles. Values below 2.2e-308 become 0; nothing else changes.
class FlushDenormals {
 public:
#if defined(__SSE__)
  FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040); }
  ~FlushDenormals() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#endif
};

bool all_finite(const State& x) {
  for (double v : x)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

SimResult simulate(ClosedLoop& loop, State s, const SimOptions& opt, const Observer& observe) {
  const auto t0 = std::chrono::steady_clock::now();
  const FlushDenormals ftz;
  SimResult res;
  auto system = [&loop](const State& x, State& dx, double t) { loop.rhs(x.data(), t, dx.data()); };
  const long long n_samples = std::llround(opt.t_end / opt.sample);
  Signals g;  // reused: no allocation per sample
  auto visit = [&](const State& x, long long k, double t_actual = -1) {
    const double t = t_actual >= 0 ? t_actual : k * opt.sample;
    loop.observe_into(x.data(), t, g);
    res.t_stop = t;
    const std::string bad = check(loop, x.data(), g, opt.bound);
    if (!bad.empty()) {
      res.finished = false;
      res.failed_signal = bad.substr(0, bad.find(' '));
      res.failed_time = t;
      res.failure = fmt::format("{} at t = {} s", bad, t);
      return false;
    }
    observe(x.data(), g);
    return true;
  };

  if (!visit(s, 0)) goto done;
  if (opt.method == Method::RK4) {
    odeint::runge_kutta4<State> stepper;
    const long long per_sample = std::max(1LL, std::llround(opt.sample / opt.dt));
    const double h = opt.sample / per_sample;
    for (long long k = 1; k <= n_samples; ++k) {
      for (long long j = 0; j < per_sample; ++j) {
        stepper.do_step(system, s, ((k - 1) * per_sample + j) * h, h);
        ++res.steps;
        if (!all_finite(s)) break;  // reported by the visit below, at this step's time
      }
      if (!visit(s, k, res.steps * h)) break;
    }
  } else {
    auto dense = odeint::make_dense_output(opt.atol, opt.rtol, odeint::runge_kutta_dopri5<State>());
    dense.initialize(s, 0.0, opt.dt);
    State x(s.size());
    long long k = 1;
    try {
      while (k <= n_samples) {
        dense.do_step(system);
        ++res.steps;
        const bool ok = all_finite(dense.current_state());
        // Visit every sample the step covered (all of them if the step blew up:
        // the first visit reports it).
        while (k <= n_samples && (k * opt.sample <= dense.current_time() || !ok)) {
          dense.calc_state(std::min(k * opt.sample, dense.current_time()), x);
          if (!ok) x = dense.current_state();
          if (!visit(x, k, ok ? -1.0 : dense.current_time())) goto done;
          ++k;
        }
      }
    } catch (const odeint::step_adjustment_error& e) {
      res.finished = false;
      res.failed_signal = "step";
      res.failed_time = dense.current_time();
      res.failure = fmt::format("the adaptive step size collapsed at t = {} s ({})", dense.current_time(), e.what());
    }
  }
done:
  res.evaluations = loop.evaluations();
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace tfgen::rt

#include "sim/integrate.hpp"

#include "linalg/linalg.hpp"

#include <Eigen/Dense>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_controller.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_dense_output.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace tfgen::rt {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

const char* method_name(Method m) {
  switch (m) {
    case Method::RK4: return "rk4";
    case Method::Adaptive: return "adaptive";
    case Method::Rosenbrock: return "rosenbrock";
    case Method::Auto: return "auto";
  }
  return "?";
}

SampleGrid::SampleGrid(double sample, double t_end) : sample_(sample), t_end_(t_end) {
  // Times within 1e-9 of a sample of t_end count as that sample.
  const double ratio = t_end / sample;
  const long long whole = std::llround(std::floor(ratio + 1e-9));
  partial_ = ratio - static_cast<double>(whole) > 1e-9;
  last_ = whole + (partial_ ? 1 : 0);
  if (!partial_) t_end_ = whole * sample;
}

std::string rk4_sample_mismatch(double sample, double dt) {
  const double r = sample / dt, whole = std::max(1.0, std::round(r));
  if (std::fabs(r - whole) <= 1e-9 * whole) return "";
  return fmt::format("--sample {} is not a whole number of RK4 steps of --dt {}: give --sample {} or a --dt that "
                     "divides it",
                     sample, dt, whole * dt);
}

namespace {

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

// --max-steps and --max-wall. The steps are counted after every step; the
// wall clock is read after every step and after every sample (a read costs
// tens of nanoseconds, a step microseconds), so neither long steps nor a
// dense sampling can carry a run past --max-wall.
class Limits {
 public:
  explicit Limits(const IntegratorOptions& opt) : opt_(opt), start_(std::chrono::steady_clock::now()) {}
  // After a step: true when the run must stop; records where in res.
  bool reached(IntegrationResult& res, double t, double h, const State& x) const {
    if (opt_.max_steps > 0 && res.steps >= opt_.max_steps) return record(res, "max_steps", t, h, x);
    return wall(res, t, h, x);
  }
  // After a sample: --max-wall alone.
  bool wall(IntegrationResult& res, double t, double h, const State& x) const {
    if (!(opt_.max_wall > 0) ||
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() <= opt_.max_wall)
      return false;
    return record(res, "max_wall", t, h, x);
  }

 private:
  static bool record(IntegrationResult& res, const char* which, double t, double h, const State& x) {
    res.limit_reached = true;
    res.limit = which;
    res.t_limit = t, res.h_limit = h, res.x_limit = x;
    return true;
  }
  const IntegratorOptions& opt_;
  std::chrono::steady_clock::time_point start_;
};

// How an RK4 segment ended: at its target, at a non-finite state (visited
// by the caller), or stopped (a limit or the step observer).
enum class Segment { Done, Blown, Stopped };

// What follows every accepted step: progress, the step observer, the limits.
Segment after_step(const IntegratorOptions& opt, IntegrationResult& res, const Limits& limits, const State& s,
                   double t, double h, int progress_every) {
  if (opt.progress && (res.steps % progress_every) == 0) opt.progress(t, res.steps, h);
  if (!all_finite(s)) return Segment::Blown;
  if (opt.on_step && !opt.on_step(s, t)) return Segment::Stopped;
  return limits.reached(res, t, h, s) ? Segment::Stopped : Segment::Done;
}

// RK4 from `t` to `target`: steps of dt, the last one shortened to land on
// target (the grid's segments are whole numbers of dt but for the last).
// `t` becomes the time reached.
template <class System>
Segment rk4_segment(odeint::runge_kutta4<State>& stepper, System& system, State& s, double& t, double target,
                    const IntegratorOptions& opt, IntegrationResult& res, const Limits& limits) {
  const double t_seg = t, dt = opt.dt;
  const long long full = std::llround(std::floor((target - t_seg) / dt + 1e-9));
  for (long long j = 0; j < full; ++j) {
    stepper.do_step(system, s, t_seg + j * dt, dt);
    ++res.steps;
    t = j + 1 == full && target - (t_seg + full * dt) <= 1e-9 * dt ? target : t_seg + (j + 1) * dt;
    if (const Segment e = after_step(opt, res, limits, s, t, dt, 256); e != Segment::Done) return e;
  }
  const double rest = target - (t_seg + full * dt);
  if (rest > 1e-9 * dt) {
    stepper.do_step(system, s, t_seg + full * dt, rest);
    ++res.steps;
    res.last_step = rest;
    t = target;
    return after_step(opt, res, limits, s, t, rest, 256);
  }
  t = target;
  return Segment::Done;
}

template <class System>
void integrate_rk4(System& system, State& s, const IntegratorOptions& opt, const SampleGrid& grid, const Visit& visit,
                   IntegrationResult& res, const Limits& limits) {
  odeint::runge_kutta4<State> stepper;
  for (long long k = 1; k <= grid.last(); ++k) {
    double t = grid.time(k - 1);
    const Segment e = rk4_segment(stepper, system, s, t, grid.time(k), opt, res, limits);
    if (e == Segment::Stopped) return;
    if (!visit(s, t) || e == Segment::Blown) return;  // a non-finite state is visited at the step's time
  }
}

// |λ|max of the Jacobian at (x, t).
double spectral_radius(const IntegratorOptions& opt, const State& x, double t) {
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(n, n);
  State dfdt(x.size());
  opt.jacobian(x.data(), t, J.data(), dfdt.data());
  if (!J.allFinite()) return 0;
  return linalg::eigenvalues(J).cwiseAbs().maxCoeff();
}

// Auto's test: Dormand–Prince is held by stability when h |λ|max stays near
// the edge of its stability region (three checks in a row, every 256 steps).
class StiffnessTest {
 public:
  explicit StiffnessTest(const IntegratorOptions& opt) : opt_(opt) {}
  bool stiff(IntegrationResult& res, const State& x, double t, double h) {
    if (opt_.method != Method::Auto || !opt_.jacobian) return false;
    if (res.steps != 64 && (res.steps & 255) != 0) return false;
    const double lambda = spectral_radius(opt_, x, t);
    held_ = h * lambda > kStiffRatio ? held_ + 1 : 0;
    if (held_ < (res.steps == 64 ? 1 : 3)) return false;
    res.t_switch = t, res.h_switch = h, res.lambda_switch = lambda;
    return true;
  }

 private:
  const IntegratorOptions& opt_;
  int held_ = 0;
};

// Dormand–Prince from (t0, s) and grid index k; returns true when Auto asks
// for the stiff method (s, t0, k are then where to go on from).
template <class System>
bool integrate_adaptive(System& system, State& s, double& t0, long long& k, const IntegratorOptions& opt,
                        const SampleGrid& grid, const Visit& visit, IntegrationResult& res, const Limits& limits) {
  auto dense = odeint::make_dense_output(opt.atol, opt.rtol, odeint::runge_kutta_dopri5<State>());
  dense.initialize(s, t0, opt.dt);
  StiffnessTest test(opt);
  State x(s.size());
  try {
    while (k <= grid.last()) {
      dense.do_step(system);
      ++res.steps;
      const double t = dense.current_time(), h = dense.current_time_step();
      const bool ok = all_finite(dense.current_state());
      // Visit every grid time the step covered (a blown-up step: its own time).
      while (k <= grid.last() && (grid.time(k) <= t || !ok)) {
        if (ok) dense.calc_state(grid.time(k), x);
        else x = dense.current_state();
        if (!visit(x, ok ? grid.time(k) : t)) return false;
        if (limits.wall(res, grid.time(k), h, x)) return false;
        ++k;
      }
      // The step itself, when it ends within the run (the last one may overshoot t_end).
      if (t <= grid.time(grid.last()) && after_step(opt, res, limits, dense.current_state(), t, h, 256) != Segment::Done)
        return false;
      if (t > grid.time(grid.last()) && limits.reached(res, t, h, dense.current_state())) return false;
      if (ok && test.stiff(res, dense.current_state(), dense.current_time(), dense.current_time_step())) {
        s = dense.current_state(), t0 = dense.current_time();
        return true;
      }
    }
  } catch (const odeint::step_adjustment_error& e) {
    res.step_collapsed = true;
    res.t_collapse = dense.current_time();
    res.h_limit = dense.current_time_step(), res.x_limit = dense.current_state();
    res.collapse_message =
        fmt::format("the adaptive step size collapsed at t = {} s ({})", dense.current_time(), e.what());
  }
  return false;
}

namespace ublas = boost::numeric::ublas;
using UVec = ublas::vector<double>;
using UMat = ublas::matrix<double>;

// Rosenbrock 4(3) with dense output from (t0, s) and grid index k, fed the
// exact Jacobian.
void integrate_rosenbrock(const Rhs& f, State& s, double t0, long long k, const IntegratorOptions& opt,
                          const SampleGrid& grid, const Visit& visit, IntegrationResult& res, const Limits& limits) {
  const std::size_t n = s.size();
  State J(n * n), dfdt(n);
  auto sys = [&f](const UVec& x, UVec& dx, double t) { f(&x[0], t, &dx[0]); };
  auto jac = [&](const UVec& x, UMat& M, const double& t, UVec& dt) {
    opt.jacobian(&x[0], t, J.data(), dfdt.data());
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) M(i, j) = J[i * n + j];
      dt[i] = dfdt[i];
    }
  };
  auto dense = odeint::make_dense_output(opt.atol, opt.rtol, odeint::rosenbrock4<double>());
  UVec x0(n), xs(n);
  std::copy(s.begin(), s.end(), x0.begin());
  dense.initialize(x0, t0, res.h_switch > 0 ? res.h_switch : opt.dt);
  State x(n);
  auto to_state = [&](const UVec& v) { std::copy(v.begin(), v.end(), x.begin()); };
  try {
    while (k <= grid.last()) {
      dense.do_step(std::make_pair(sys, jac));
      ++res.steps, ++res.stiff_steps;
      const double t = dense.current_time(), h = dense.current_time_step();
      to_state(dense.current_state());
      const bool ok = all_finite(x);
      while (k <= grid.last() && (grid.time(k) <= t || !ok)) {
        if (ok) dense.calc_state(grid.time(k), xs), to_state(xs);
        if (!visit(x, ok ? grid.time(k) : t)) return;
        if (limits.wall(res, grid.time(k), h, x)) return;
        ++k;
      }
      to_state(dense.current_state());
      if (t <= grid.time(grid.last()) && after_step(opt, res, limits, x, t, h, 16) != Segment::Done) return;
      if (t > grid.time(grid.last()) && limits.reached(res, t, h, x)) return;
    }
  } catch (const odeint::step_adjustment_error& e) {
    res.step_collapsed = true;
    res.t_collapse = dense.current_time();
    res.h_limit = dense.current_time_step();
    res.x_limit.assign(dense.current_state().begin(), dense.current_state().end());
    res.collapse_message =
        fmt::format("the Rosenbrock step size collapsed at t = {} s ({})", dense.current_time(), e.what());
  }
}

}  // namespace

IntegrationResult integrate(const Rhs& f, State s, const IntegratorOptions& opt, const Visit& visit) {
  const FlushDenormals ftz;
  IntegrationResult res;
  auto system = [&f](const State& x, State& dx, double t) { f(x.data(), t, dx.data()); };
  const SampleGrid grid(opt.sample, opt.t_end);
  if ((opt.method == Method::Rosenbrock || opt.method == Method::Auto) && !opt.jacobian)
    throw std::invalid_argument(std::string("integrate: the ") + method_name(opt.method) + " method needs the Jacobian");
  res.used = opt.method == Method::Auto ? Method::Adaptive : opt.method;
  const Limits limits(opt);
  if (!visit(s, 0.0)) return res;
  double t0 = 0;
  long long k = 1;
  if (opt.method == Method::RK4) integrate_rk4(system, s, opt, grid, visit, res, limits);
  else if (opt.method == Method::Rosenbrock) integrate_rosenbrock(f, s, t0, k, opt, grid, visit, res, limits);
  else if (integrate_adaptive(system, s, t0, k, opt, grid, visit, res, limits)) {
    res.used = Method::Rosenbrock;  // Auto: the rest of the run is stiff
    integrate_rosenbrock(f, s, t0, k, opt, grid, visit, res, limits);
  }
  return res;
}

}  // namespace tfgen::rt

#include "sim/integrate.hpp"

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

// RK4 from `t` to `target`: steps of dt, the last one shortened to land on
// target (the grid's segments are whole numbers of dt but for the last).
// Stops early at the first non-finite state; returns the time reached.
template <class System>
double rk4_segment(odeint::runge_kutta4<State>& stepper, System& system, State& s, double t, double target, double dt,
                   IntegrationResult& res, const ProgressFn& progress) {
  const double t_seg = t;
  const long long full = std::llround(std::floor((target - t_seg) / dt + 1e-9));
  for (long long j = 0; j < full; ++j) {
    stepper.do_step(system, s, t_seg + j * dt, dt);
    ++res.steps;
    if (progress && (res.steps & 255) == 0) progress(t_seg + (j + 1) * dt, res.steps, dt);
    if (!all_finite(s)) return t_seg + (j + 1) * dt;
  }
  const double rest = target - (t_seg + full * dt);
  if (rest > 1e-9 * dt) {
    stepper.do_step(system, s, t_seg + full * dt, rest);
    ++res.steps;
    res.last_step = rest;
  }
  return target;
}

// --max-steps and --max-wall: checked after every step (the clock every 64th time).
class Limits {
 public:
  explicit Limits(const IntegratorOptions& opt) : opt_(opt), start_(std::chrono::steady_clock::now()) {}
  // True when the run must stop; records where in res.
  bool reached(IntegrationResult& res, double t, double h, const State& x) {
    const char* which = nullptr;
    if (opt_.max_steps > 0 && res.steps >= opt_.max_steps) which = "max_steps";
    else if (opt_.max_wall > 0 && (++calls_ & 63) == 0 &&
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() > opt_.max_wall)
      which = "max_wall";
    if (!which) return false;
    res.limit_reached = true;
    res.limit = which;
    res.t_limit = t, res.h_limit = h, res.x_limit = x;
    return true;
  }

 private:
  const IntegratorOptions& opt_;
  std::chrono::steady_clock::time_point start_;
  long long calls_ = 0;
};

template <class System>
void integrate_rk4(System& system, State& s, const IntegratorOptions& opt, const SampleGrid& grid, const Visit& visit,
                   IntegrationResult& res, Limits& limits) {
  odeint::runge_kutta4<State> stepper;
  for (long long k = 1; k <= grid.last(); ++k) {
    const double t = rk4_segment(stepper, system, s, grid.time(k - 1), grid.time(k), opt.dt, res, opt.progress);
    if (!visit(s, t)) return;  // a non-finite state is visited at the step's time
    if (limits.reached(res, t, opt.dt, s)) return;
  }
}

// |λ|max of the Jacobian at (x, t).
double spectral_radius(const IntegratorOptions& opt, const State& x, double t) {
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(n, n);
  State dfdt(x.size());
  opt.jacobian(x.data(), t, J.data(), dfdt.data());
  if (!J.allFinite()) return 0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues().cwiseAbs().maxCoeff();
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
                        const SampleGrid& grid, const Visit& visit, IntegrationResult& res, Limits& limits) {
  auto dense = odeint::make_dense_output(opt.atol, opt.rtol, odeint::runge_kutta_dopri5<State>());
  dense.initialize(s, t0, opt.dt);
  StiffnessTest test(opt);
  State x(s.size());
  try {
    while (k <= grid.last()) {
      dense.do_step(system);
      ++res.steps;
      if (opt.progress && (res.steps & 255) == 0)
        opt.progress(dense.current_time(), res.steps, dense.current_time_step());
      const bool ok = all_finite(dense.current_state());
      // Visit every grid time the step covered (a blown-up step: its own time).
      while (k <= grid.last() && (grid.time(k) <= dense.current_time() || !ok)) {
        if (ok) dense.calc_state(grid.time(k), x);
        else x = dense.current_state();
        if (!visit(x, ok ? grid.time(k) : dense.current_time())) return false;
        ++k;
      }
      if (limits.reached(res, dense.current_time(), dense.current_time_step(), dense.current_state())) return false;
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
                          const SampleGrid& grid, const Visit& visit, IntegrationResult& res, Limits& limits) {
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
      if (opt.progress && (res.steps & 15) == 0)
        opt.progress(dense.current_time(), res.steps, dense.current_time_step());
      to_state(dense.current_state());
      const bool ok = all_finite(x);
      while (k <= grid.last() && (grid.time(k) <= dense.current_time() || !ok)) {
        if (ok) dense.calc_state(grid.time(k), xs), to_state(xs);
        if (!visit(x, ok ? grid.time(k) : dense.current_time())) return;
        ++k;
      }
      to_state(dense.current_state());
      if (limits.reached(res, dense.current_time(), dense.current_time_step(), x)) return;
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
  if (!visit(s, 0.0)) return res;
  Limits limits(opt);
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

// Integration of an ODE system sampled on a time grid, for every runtime:
// fixed-step classical RK4 (what firmware does), an adaptive,
// error-controlled Dormand–Prince 5(4) with dense output, the stiff
// Rosenbrock 4(3) (Kaps–Rentrop, odeint's rosenbrock4, with the exact
// Jacobian of the caller) with dense output, and Auto: Dormand–Prince until
// its step is held by stability rather than accuracy (h·|λ|max of the
// Jacobian near the edge of its stability region, 3.3 on the negative real
// axis), then Rosenbrock (Boost Odeint). The step is the step (RK4 takes
// exactly dt, and shortens only the step that lands on t_end) and t_end is
// honoured exactly.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace tfgen::rt {

enum class Method { RK4, Adaptive, Rosenbrock, Auto };

const char* method_name(Method m);

// Called now and then during a run (every few hundred steps) with the time
// reached, the steps taken and the current step size.
using ProgressFn = std::function<void(double t, long long steps, double h)>;

// Called after every accepted step that ends at or before t_end, with the
// state and the time it reached, so that norms and bounds see every step,
// not only the samples; returns false to stop the run.
using StepFn = std::function<bool(const std::vector<double>& x, double t)>;

// J = ∂f/∂x (row-major, n × n) and dfdt = ∂f/∂t at (x, t).
using JacobianFn = std::function<void(const double* x, double t, double* J, double* dfdt)>;

struct IntegratorOptions {
  Method method = Method::Adaptive;
  JacobianFn jacobian;   // Rosenbrock and Auto need it
  long long max_steps = 0;  // stop after this many steps (0: no limit)
  double max_wall = 0;      // stop after this many seconds of wall time (0: no limit), read on the
                            // clock after every step and every sample

  double t_end = 20.0;   // honoured exactly
  double dt = 1e-3;      // RK4 step; initial step of the adaptive method
  double rtol = 1e-9, atol = 1e-12;
  double sample = 0.01;  // visit interval (for RK4 a whole number of steps: the caller checks)
  ProgressFn progress;   // optional
  StepFn on_step;        // optional: every accepted step
};

// The visit times: 0, sample, 2 sample, ... up to t_end, and t_end itself
// when it is not a multiple of the sample.
struct SampleGrid {
  SampleGrid(double sample, double t_end);
  long long last() const { return last_; }  // index of t_end
  double time(long long k) const { return k < last_ || !partial_ ? k * sample_ : t_end_; }

 private:
  double sample_, t_end_;
  long long last_;
  bool partial_;
};

// RK4 takes steps of exactly dt, so the sample must be a whole number of
// them: the one-line refusal naming --sample and --dt, or "" when it is.
std::string rk4_sample_mismatch(double sample, double dt);

// dx = f(x, t).
using Rhs = std::function<void(const double* x, double t, double* dx)>;
// Called at every grid time with the state, and once at the time a state
// stops being finite; returns false to stop the run.
using Visit = std::function<bool(const std::vector<double>& x, double t)>;

struct IntegrationResult {
  long long steps = 0;
  double last_step = 0;          // RK4: the shortened step that ends at t_end (0: none)
  bool step_collapsed = false;   // the adaptive step size went to zero
  double t_collapse = 0;
  std::string collapse_message;
  bool limit_reached = false;    // --max-steps or --max-wall stopped the run
  std::string limit;             // "max_steps" or "max_wall"
  double t_limit = 0, h_limit = 0;  // the time reached and the step size then (also at a collapse)
  std::vector<double> x_limit;   // the state then (also at a collapse)
  Method used = Method::Adaptive;   // Auto: the method it ended with
  double t_switch = -1;          // Auto: when it switched to Rosenbrock (-1: never)
  double h_switch = 0, lambda_switch = 0;  // its step size and |λ|max then
  long long stiff_steps = 0;     // steps taken by Rosenbrock
};

// The stability limit of Dormand–Prince 5(4) on the negative real axis:
// h |λ| ≲ 3.3. Auto switches when h |λ|max stays above kStiffRatio.
constexpr double kStiffRatio = 2.5;

// Integrates from x(0) = x to t_end. Flush-to-zero is on during the run.
IntegrationResult integrate(const Rhs& f, std::vector<double> x, const IntegratorOptions& opt, const Visit& visit);

}  // namespace tfgen::rt

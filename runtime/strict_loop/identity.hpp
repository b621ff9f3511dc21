// The tolerance of the identity of spec section 3 along a computed run.
//
// H(X, t) = V(X, t) + Q. Along the true closed loop H is constant (V' =
// -sum c_i z_i^2 = -Q'); along the computed one it also moves by the
// integration error, and that error adds up over the steps: step k adds the
// error in H of its own step. The tolerance is an estimate of that sum, from
// the integrator's own steps:
//   at every sample, the error in H of one step of the run's method from the
//   sample state (Dormand-Prince, Rosenbrock 4(3) with the loop's Jacobian,
//   or RK4), by step doubling: |H(one step of h) - H(two steps of h/2)|;
//   h is --dt for rk4, else the mean step since the last sample (the steps
//   counted as evaluations of X' / 6, each step takes at least 6);
//   between two samples, 10 times the larger of the errors at both ends (for
//   their variation between samples), times the steps taken there;
//   Auto: Dormand-Prince's sum up to its switch to Rosenbrock, Rosenbrock's
//   after it.
// Plus the rounding of H itself, 64 eps (V(0) + |V| + Q). Step doubling
// measures the step's error, not the change of H along the flow, so a plant
// other than the designed one (H not conserved) does not raise it. The
// identity holds when the largest |V(t) - V(0) + Q(t)| (damping: of its
// positive part) is at most the tolerance at the end of the run.
#pragma once

#include "sim/integrate.hpp"
#include "strict_loop/loop.hpp"

namespace tfgen::rt::strict {

class IdentityBound {
 public:
  IdentityBound(const Loop& loop, const IntegratorOptions& integ) : loop_(loop), integ_(integ) {}

  // At every sample, in order: t, X and V there, the evaluations of X' so far.
  void sample(double t, const double* X, double V, long long evaluations);
  // At the end of the run (Auto: t_switch when it went over to Rosenbrock, < 0 if never).
  double tolerance(double t_switch) const;

 private:
  std::vector<double> step(Method method, const double* X, double t, double h) const;
  double defect(Method method, const double* X, double t, double h) const;
  double H(const double* X, double t) const;

  const Loop& loop_;
  const IntegratorOptions& integ_;
  double rounding_ = 0, V0_ = 0, b_exp_prev_ = 0, b_imp_prev_ = 0, carried_ = 0;
  long long evals_prev_ = 0;
  std::vector<double> times_, sum_exp_, sum_imp_;  // per sample: t and the sums of both methods up to t
};

}  // namespace tfgen::rt::strict

// Closed-loop poles (issue 14): the eigenvalues of the loop's Jacobian
// (closed_loop.hpp, jacobian()) without the quadrature ∫|z|² (a pure
// integrator, always 0), at the final state and along a run, and what they
// say when a run cannot go on: the fast pole that holds the step.
#pragma once

#include "tfloop/closed_loop.hpp"

#include <nlohmann/json.hpp>

#include <complex>
#include <string>
#include <vector>

namespace tfgen::rt {

using Poles = std::vector<std::complex<double>>;

// Sorted by real part, then imaginary part.
Poles closed_loop_poles(ClosedLoop& loop, const double* s, double t);
// The pole of largest modulus.
std::complex<double> fastest(const Poles& p);

// The stability limits on the negative real axis: h |λ| below this.
constexpr double kEulerLimit = 2.0, kRk4Limit = 2.785, kDopri5Limit = 3.3;

// The poles at (at most) `count` + 1 evenly spaced sample times of a run and
// at its end.
class PoleRecorder {
 public:
  PoleRecorder(double t_end = 1, double sample = 1, int count = 100);
  void observe(ClosedLoop& loop, const double* s, double t);  // every sample; keeps the chosen ones
  void finish(ClosedLoop& loop, const double* s, double t);   // the final state
  nlohmann::json to_json() const;
  // The fastest pole seen and when.
  std::complex<double> fastest_pole() const { return fastest_; }
  double fastest_time() const { return t_fastest_; }
  // The states at which the poles were taken (for the sampling limits).
  const std::vector<std::pair<double, std::vector<double>>>& states() const { return states_; }

 private:
  long long every_ = 1, k_ = 0;
  nlohmann::json along_ = nlohmann::json::array();
  Poles final_;
  double t_final_ = 0;
  std::complex<double> fastest_{0, 0};
  double t_fastest_ = 0;
  std::vector<std::pair<double, std::vector<double>>> states_;
  void note(const Poles& p, double t);
};

// The message of a run that stopped (step collapse, --max-steps, --max-wall)
// at (t, s) with step h: the fastest pole there, the step and sampling
// period it needs, and what to try (`stiff_method`: Rosenbrock was running).
std::string stiffness_diagnosis(ClosedLoop& loop, const double* s, double t, double h, const std::string& why,
                                bool stiff_method);
// Its one short line (the message on stderr; the diagnosis goes into summary.json).
std::string stiffness_line(ClosedLoop& loop, const double* s, double t, double h, const std::string& why,
                           bool stiff_method);

}  // namespace tfgen::rt

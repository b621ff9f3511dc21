// One run of a Part II closed loop from x(0) for one parameter value: the
// integrators of sim/integrate, the divergence bound, and what summary.json
// reports of it (issue 13).
#pragma once

#include "sim/integrate.hpp"
#include "state/system.hpp"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace tfgen::rt::state {

struct RunSettings {
  IntegratorOptions integ;  // method, t_end, dt, tolerances, sample interval
  double bound = 1e6;       // |x| above this (or not finite): diverged, the run stops
  double tol = 1e-3;        // |x| below this: converged
  bool stop_when_converged = false;  // the basin's runs stop there; a trajectory goes on to t_end
};

enum class Outcome { Converged, Diverged, Slow };  // Slow: neither by t_end
const char* outcome_name(Outcome o);

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct RunStats {
  Outcome outcome = Outcome::Slow;
  double t_stop = 0;         // the last time visited
  double final_norm = 0;     // |x(t_stop)|
  double t_converge = kNaN;  // first sample time with |x| < tol
  double t_settle = kNaN;    // first sample time with |x| <= 1e-3 |x(0)|
  double max_u = 0;          // max over the samples of max_k |u_k|
  double min_G = kNaN;       // density certificate: min G over the samples with |x| >= tol
  double max_Vdot = kNaN;    // LMI certificate: max dV/dt over the samples with |x| >= tol
  long long steps = 0;       // integrator steps
  bool stopped = false;      // --max-wall ended the run at t_stop (its outcome: slow)
};

// Called at every sample with t, x (n), u (m) and the certificate columns.
using SampleFn = std::function<void(double t, const double* x, const double* u, const double* cert)>;

RunStats run(const System& sys, const std::vector<double>& x0, const std::vector<double>& p, const RunSettings& s,
             const SampleFn& sample = {});

// Euclidean norm.
double norm(const double* x, int n);

}  // namespace tfgen::rt::state

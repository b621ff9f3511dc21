// One run of the strict-feedback loop (loop.hpp) on sim/integrate, the
// divergence check (a finite escape, KKK95's point about certainty
// equivalence, must stop the run with its time), and what summary.json
// says of it: only what was computed.
#pragma once

#include "sim/integrate.hpp"
#include "strict_loop/loop.hpp"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace tfgen::rt::strict {

struct RunSettings {
  IntegratorOptions integ;  // method, t_end, dt, tolerances, sample, limits
  double bound = 1e6;       // |x_i| or |θ̂_j| above this (or not finite): diverged, the run stops
  double transient = -1;    // max |e| is taken over t >= transient (< 0: t_end / 2)
  double v_tol = 1e-6;      // V non-increasing: every rise between samples below v_tol (1 + V(0))
};

// Completed: t_end reached (the identity is judged apart: identity_holds).
enum class Status { Completed, Diverged, Limit };
const char* status_name(Status s);

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct RunStats {
  Status status = Status::Completed;
  std::string message;       // diverged / limit: what and where
  double t_reached = 0;      // the last time visited (diverged: the time of the escape)
  long long steps = 0;        // integrator steps (unknown when the run stopped inside the integrator: escaped)
  bool escaped = false;
  long long evaluations = 0;  // of the right-hand side
  IntegrationResult integration;
  double transient = 0;      // the time max_e_after is taken from
  double max_e_after = kNaN, final_e = kNaN, max_e = 0, max_u = 0;
  double V0 = kNaN, V_end = kNaN, max_V_rise = 0;  // max over samples of V(t_k) − V(t_{k−1})
  bool V_non_increasing = true;   // over the samples visited
  double max_identity_error = 0;  // max |V(t) − V(0) + Q(t)| (damping: of its positive part)
  double identity_tolerance = kNaN;  // from the integrator's (identity.hpp); NaN: no sample
  bool identity_holds = false;       // max_identity_error <= identity_tolerance
  double max_theta_hat = 0;       // max over samples and j of |θ̂_j|
  std::vector<double> theta_hat_end;
};

// Called at every sample with t, X = (x, θ̂, Q) and the sample.
using SampleFn = std::function<void(double t, const double* X, const Sample& s)>;

// X0 = (x0, θ̂0); Q(0) = 0.
RunStats run(const Loop& loop, const std::vector<double>& x0, const std::vector<double>& theta_hat0,
             const RunSettings& s, const SampleFn& sample = {});

}  // namespace tfgen::rt::strict

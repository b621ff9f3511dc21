// Simulation of the closed loop on the integrators of sim/integrate.hpp.
// The observer sees the loop at every sample time, the step observer at
// every accepted integration step (norms and bounds over every step, not
// only the samples); the run stops at the first non-finite value or when a
// signal leaves the user's bound, at a sample or at a step.
#pragma once

#include "sim/integrate.hpp"
#include "tfloop/closed_loop.hpp"

#include <functional>
#include <string>
#include <vector>

namespace tfgen::rt {

struct SimOptions : IntegratorOptions {
  double bound = 1e6;  // |state| and |u| above this count as divergence
};

struct SimResult {
  bool finished = true;     // reached t_end
  double t_stop = 0;        // last time observed
  std::vector<double> x_fail;  // the state that failed the check (empty: none did)
  std::string failure;      // e.g. "u is not finite at t = 1.234 s"
  std::string failed_signal;
  double failed_time = 0;
  long long steps = 0, rejected = 0;
  double last_step = 0;     // RK4: the shortened step that ends at t_end (0: none)
  std::size_t evaluations = 0;
  double wall_seconds = 0;
  IntegrationResult integration;  // the integrator's own account (method used, limits)
};

// Called at every time of the SampleGrid with the state and signals.
using Observer = std::function<void(const double* s, const Signals& g)>;

SimResult simulate(ClosedLoop& loop, std::vector<double> s, const SimOptions& opt, const Observer& observe,
                   const Observer& observe_step = {});

}  // namespace tfgen::rt

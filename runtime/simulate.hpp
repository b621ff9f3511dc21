// Integration of the closed loop: fixed-step RK4 (what firmware does) or an
// adaptive, error-controlled Dormand–Prince 5(4) with dense output (Boost
// Odeint). The observer sees the loop at every sample time; the run stops at
// the first non-finite value or when a signal leaves the user's bound.
#pragma once

#include "closed_loop.hpp"

#include <functional>
#include <string>
#include <vector>

namespace tfgen::rt {

enum class Method { RK4, Adaptive };

struct SimOptions {
  Method method = Method::Adaptive;
  double t_end = 20.0;
  double dt = 1e-3;      // RK4 step; initial step of the adaptive method
  double rtol = 1e-9, atol = 1e-12;
  double sample = 0.01;  // observer interval (a multiple of dt for RK4)
  double bound = 1e6;    // |state| and |u| above this count as divergence
};

struct SimResult {
  bool finished = true;     // reached t_end
  double t_stop = 0;        // last time observed
  std::string failure;      // e.g. "u is not finite at t = 1.234 s"
  std::string failed_signal;
  double failed_time = 0;
  long long steps = 0, rejected = 0;
  std::size_t evaluations = 0;
  double wall_seconds = 0;
};

// Called at t = 0, sample, 2 sample, ..., t_end with the state and signals.
using Observer = std::function<void(const double* s, const Signals& g)>;

SimResult simulate(ClosedLoop& loop, std::vector<double> s, const SimOptions& opt, const Observer& observe);

const char* method_name(Method m);

}  // namespace tfgen::rt

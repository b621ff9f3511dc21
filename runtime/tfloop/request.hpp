// What a tfsim command asks of the tuning-functions closed loop: the
// controller, the plants, gains, initial state, reference, integrator and
// outputs (docs/runtime.md, Options). Validated by the command line's rules
// and by prepare() (tfloop/setup.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace tfgen::rt {

struct SimRequest {
  // The controller: generated from (n, rho or m, known, name), or a header.
  int n = 0, rho = 0, m = -1;
  std::string known, name, header;
  std::vector<std::string> plants;  // --plant, once or several times
  std::string gains, k, init, perturb, reference = "step", disturbance;
  bool trajectory_init = false, allow_nmp = false, no_plots = false, quiet = false;
  std::string integrator = "auto";   // rk4, adaptive, rosenbrock, auto
  long long max_steps = 5000000;     // a run that needs more stops with a diagnosis (0: no limit)
  double max_wall = 60;              // seconds of wall time per run (0: no limit)
  double max_output = 2e9;           // bytes the command may write, estimated before it runs (0: no limit)
  double dt = 1e-3, rtol = 1e-9, atol = 1e-12, t_end = 20, sample = 0.01, bound = 1e6;
  std::optional<double> tail_from;  // default 0.75 t_end
  double ref_xi = 0.7, ref_omega = 4.9;
  long long seed = 1;
  std::string out, cache, cxx;
};

}  // namespace tfgen::rt

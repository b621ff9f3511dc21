// The sampling limits of a tfsim run, for the banner of NAME_step.hpp
// (`tfgen --step rk4 --sampling-from RUN/summary.json`, issue 14). The
// largest stable control period depends on the plant and the gains, which
// the generator does not know: tfsim computes it from the closed loop's
// one-period maps along a run (runtime/tfloop/sampling.hpp, summary.json
// "sampling_limits"), and the step file quotes it with the run's setting.
#pragma once

#include "tf/spec.hpp"

#include <string>

namespace tfgen {

struct SamplingLimits {
  double step_euler = 0, step_rk4 = 0;  // the largest stable period of each step (s)
  std::string source;                   // the file, as given
  std::string setting;                  // plant, gains, filter gains, time span of the run
};

// Reads a tfsim summary.json. SpecError (one line, naming --sampling-from)
// when it is not one, belongs to another controller (n, rho, known
// coefficients) or has no sampling limits (a run that did not finish).
SamplingLimits read_sampling_limits(const std::string& path, const Spec& spec);

// The banner lines of the step file (C++ "//" or C " *" comments).
std::string sampling_banner(const SamplingLimits* limits, bool c_comment);

}  // namespace tfgen

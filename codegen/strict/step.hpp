// NAME_step.{hpp,h}: the firmware step of a strict-feedback controller
// (templates/strict_step.*.in): theta_hat integrated over one period by
// Euler or RK4, x and yr held.
#pragma once

#include "strict/generate.hpp"

#include <string>

namespace tfgen::strict {

std::string render_step(const Problem& pr, const Options& options);

}  // namespace tfgen::strict

// The MATLAB/Octave MEX gateway of a generated C99 eval (issue 16, part 1;
// docs/matlab.md): a service of the emission core, generic over the slots,
// so every front end gets it by one call after writing its C header.
//
//   NAME_mex.c    mexFunction around NAME_eval(in, par, out) of NAME.h:
//                 [g_1, g_2, ...] = NAME(in, par), one column vector per
//                 output group (consecutive out slots with one base name,
//                 "theta_hat_dot[1..q]" → theta_hat_dot), argument checks
//                 raising MATLAB errors with identifiers NAME:...
//   NAME_slots.m  s = NAME_slots(): struct of cell arrays in, par, out, groups
#pragma once

#include "emit/slots.hpp"

#include <string>
#include <utility>
#include <vector>

namespace tfgen {

// One output of the MEX function: out[first .. first + count - 1].
struct OutputGroup {
  std::string name;  // the slot base name, "u", "theta_hat_dot"
  std::size_t first = 0, count = 0;
};

// Consecutive out slots with the same base name (the name before '['), in
// slot order. Throws std::logic_error when a base name comes back after
// another one (it would be two outputs of one name).
std::vector<OutputGroup> output_groups(const std::vector<std::string>& out);

struct MexRequest {
  std::string name;       // the C prefix of NAME_eval, NAME_N_IN, ... (a C identifier)
  std::string header;     // the C99 header's file name, included by the gateway ("NAME.h")
  std::string generator;  // "tfgen 0.16.0", for the banners
  std::string command;    // the command that regenerates the files
};

// (file name, contents) of NAME_mex.c and NAME_slots.m; deterministic bytes.
// InputError when NAME cannot be a MATLAB/Octave function (emit/names.hpp).
std::vector<std::pair<std::string, std::string>> mex_files(const MexRequest& request, const Slots& slots);

}  // namespace tfgen

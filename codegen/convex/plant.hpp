// The plant of a problem file as generated code, for the closed loops of
// `tfsim state` (issue 13): the vector field x' = (f + g u)/h of (7.4) and
// (6.3.6), and the controller's certificate along a run, through the same
// emission core as the controller (no interpreter in the loop).
//
//   in:  the states, then the inputs      par: the parameters
//   out: x1_dot ... xn_dot, then
//        G            density controller: G(x, p) of (6.18)/(6.31) for its a, c
//        G            no inputs, a given density (tfgen analyze): G of ρ f
//        V, Vdot      LMI controller: V = x'Px and dV/dt = 2 x'P x' on the true plant
#pragma once

#include "convex/problem.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tfgen::convex {

// What the certificate columns of a run are.
enum class Certificate { None, Density, Lmi };

struct PlantCode {
  std::string name;     // NAME_plant, the namespace
  std::string header;   // NAME_plant.hpp, C++ double
  Certificate certificate = Certificate::None;
  std::vector<std::string> outputs;  // slot names of out
};

// The plant of `pr` with the certificate of the controller whose manifest
// (NAME.json beside the header) is `controller`; a null `controller` for a
// system without inputs. InputError when the manifest does not belong to
// the problem (kind, states, inputs) or lacks what the certificate needs.
PlantCode plant_code(const Problem& pr, const nlohmann::json& controller);

// The problem with f, g replaced by their linearisation at 0 (A x, B of
// lmi.hpp's linearize, h = 1), named NAME_linear: Figure 6.2's plant.
Problem linearised(const Problem& pr);

}  // namespace tfgen::convex

// The true plant of a problem (spec section 1) as generated code, for the
// closed loop of `tfsim strict`: NAME_plant.hpp, namespace NAME_plant, C++
// double, through the same emission core as the controller.
//   in:  x[1] .. x[n], u      par: theta[1] .. theta[p]      out: x_dot[1] .. x_dot[n]
#pragma once

#include "strict/problem.hpp"

#include <string>

namespace tfgen::strict {

struct PlantCode {
  std::string name;    // NAME_plant, the namespace
  std::string header;  // NAME_plant.hpp
};

PlantCode plant_code(const Problem& pr);

}  // namespace tfgen::strict

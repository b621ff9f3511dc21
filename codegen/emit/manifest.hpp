// The part of a manifest the emission core knows, as JSON text for a
// template: the slot names and the statistics of the emitted code.
//   in, par, out  arrays of slot names, in slot order
//   stats         {"dag_nodes": nodes the outputs use, "temporaries": ...,
//                  "ops": {"add", "mul", "div", "pow", "func" (when nonzero), "total"}}
#pragma once

#include "emit/slots.hpp"
#include "emit/unit.hpp"

#include <map>
#include <string>

namespace tfgen {

std::map<std::string, std::string> manifest_values(const Slots& slots, const Emitted& emitted);

}  // namespace tfgen

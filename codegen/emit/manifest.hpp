// The part of a manifest the emission core knows, as JSON text for a
// template: the slot names and the statistics of the emitted code.
//   in, par, out  arrays of slot names, in slot order
//   stats         {"dag_nodes": nodes the outputs use, "temporaries": ...,
//                  "ops": {"add", "mul", "div", "pow", "func" (when nonzero), "total"}}
// and, for tfgen --jacobian, the sparsity pattern of the Jacobian.
#pragma once

#include "emit/slots.hpp"
#include "emit/unit.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <string>

namespace tfgen {

std::map<std::string, std::string> manifest_values(const Slots& slots, const Emitted& emitted);

// The manifest's "jacobian" of an emit_jacobian result:
//   {"rows": output names, "cols": input names, "nonzeros": [[k, i], ...], "ops": total}
// where [k, i] are the entries jac[k * N_IN + i] that are not identically zero.
nlohmann::ordered_json jacobian_json(const Slots& slots, const Emitted& jacobian);

}  // namespace tfgen

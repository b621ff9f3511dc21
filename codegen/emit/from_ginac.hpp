// A GiNaC expression as a DAG node (temporary: rational functions only).
#pragma once

#include "emit/dag.hpp"

#include <ginac/ginac.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace tfgen {

NodeId from_ginac(Dag& dag, const GiNaC::ex& e, const std::vector<std::pair<GiNaC::symbol, std::uint32_t>>& vars);

}  // namespace tfgen

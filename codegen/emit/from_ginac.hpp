// Converts a GiNaC expression to a DAG node, exactly: sums, products,
// integer and rational powers, rational numbers, and sin, cos, exp, log,
// tanh, sqrt. Anything else (another function, a floating-point number, a
// symbol not in `vars`) throws InputError naming it. The same expression
// gives the same node ids in any process: sums and products are read in an
// order and with signs of their own, not GiNaC's (which vary, from_ginac.cpp).
#pragma once

#include "emit/dag.hpp"

#include <ginac/ginac.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace tfgen {

// vars: each symbol with its DAG variable (an input i < 64 is
// differentiable, a parameter is Slots::kParamBase + j).
NodeId from_ginac(Dag& dag, const GiNaC::ex& e,
                  const std::vector<std::pair<GiNaC::symbol, std::uint32_t>>& vars);

}  // namespace tfgen

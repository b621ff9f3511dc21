// Flat assignment list: which DAG nodes become temporaries (one per shared
// node), in a deterministic topological order. Language-independent;
// printers read it.
#pragma once

#include "emit/dag.hpp"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace tfgen {

struct Program {
  const Dag* dag = nullptr;
  std::vector<NodeId> outputs;                    // in slot order
  std::vector<NodeId> temps;                      // materialised nodes, topological
  std::unordered_map<NodeId, std::size_t> temp_of;
  std::vector<std::uint32_t> used_vars;           // sorted variable indices
  // Products rewritten by the sub-product pass: factor list to print instead
  // of the node's own (coefficient unchanged).
  std::unordered_map<NodeId, std::vector<std::pair<NodeId, int>>> factors_override;

  const std::vector<std::pair<NodeId, int>>& factors(NodeId id) const {
    const auto it = factors_override.find(id);
    return it != factors_override.end() ? it->second : dag->node(id).factors;
  }
};

// 1. Common sub-products: a pair of factors that occurs in two or more
//    products becomes one product node (x·y·z and x·y·w share x·y), greedily,
//    most frequent pair first, until no pair repeats.
// 2. A non-leaf node becomes a temporary when it is referenced twice or more
//    (counting outputs) or raised to a power ≥ 2, and every function call
//    (Func node) does; others are inlined.
// New product nodes are added to `dag` (never flattened, see raw_product).
Program lower(Dag& dag, const std::vector<NodeId>& outputs);

}  // namespace tfgen

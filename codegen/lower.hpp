// Flat assignment list: which DAG nodes become temporaries (one per shared
// node), in topological order. Language-independent; printers read it.
#pragma once

#include "dag.hpp"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace tfgen {

struct Program {
  const Dag* dag = nullptr;
  std::vector<NodeId> outputs;                    // in slot order
  std::vector<NodeId> temps;                      // materialised nodes, by id
  std::unordered_map<NodeId, std::size_t> temp_of;
  std::vector<std::uint32_t> used_vars;           // sorted variable indices

  bool is_temp(NodeId id) const { return temp_of.count(id) != 0; }
};

// A node becomes a temporary when it is not a leaf and is referenced twice
// or more (counting outputs), or raised to a power ≥ 2 (so its value is
// computed once and multiplied).
Program lower(const Dag& dag, const std::vector<NodeId>& outputs);

}  // namespace tfgen

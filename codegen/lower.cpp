#include "lower.hpp"

#include <algorithm>

namespace tfgen {

Program lower(const Dag& dag, const std::vector<NodeId>& outputs) {
  Program p;
  p.dag = &dag;
  p.outputs = outputs;
  const std::vector<NodeId> nodes = dag.reachable(outputs);
  std::unordered_map<NodeId, int> uses;
  for (NodeId id : outputs) ++uses[id];
  for (NodeId id : nodes) {
    const Node& n = dag.node(id);
    for (const auto& t : n.terms) ++uses[t.first];
    for (const auto& [b, e] : n.factors) uses[b] += (e >= 2 || e <= -2) ? 2 : 1;
  }
  for (NodeId id : nodes) {
    const Node& n = dag.node(id);
    if (n.kind == Kind::Var) {
      p.used_vars.push_back(n.var);
      continue;
    }
    if (n.kind == Kind::Const) continue;
    if (uses[id] >= 2) {
      p.temp_of.emplace(id, p.temps.size());
      p.temps.push_back(id);
    }
  }
  std::sort(p.used_vars.begin(), p.used_vars.end());
  return p;
}

}  // namespace tfgen

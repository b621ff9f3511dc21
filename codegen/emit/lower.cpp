#include "emit/lower.hpp"

#include <algorithm>
#include <map>

namespace tfgen {
namespace {

using Factors = std::vector<std::pair<NodeId, int>>;

// Rewrites products to share repeated pairs of factors. Each product's
// factors become "keys" with exponent 1 (x^e is the canonical node x^e).
void share_subproducts(Dag& dag, const std::vector<NodeId>& nodes, Program& p) {
  std::map<NodeId, std::vector<NodeId>> keys;  // product → sorted factor keys
  for (NodeId id : nodes) {
    if (dag.node(id).kind != Kind::Mul || dag.node(id).factors.size() < 2)
      continue;
    const Factors factors = dag.node(id).factors;  // copy: product() may reallocate the nodes
    std::vector<NodeId> k;
    for (const auto& [b, e] : factors) k.push_back(e == 1 ? b : dag.product({{b, e}}));
    std::sort(k.begin(), k.end());
    keys.emplace(id, std::move(k));
  }
  for (bool changed = true; changed;) {
    changed = false;
    std::map<std::pair<NodeId, NodeId>, int> count;
    for (const auto& [id, k] : keys)
      for (std::size_t i = 0; i < k.size(); ++i)
        for (std::size_t j = i + 1; j < k.size(); ++j) ++count[{k[i], k[j]}];
    std::vector<std::pair<int, std::pair<NodeId, NodeId>>> pairs;
    for (const auto& [pr, c] : count)
      if (c >= 2) pairs.push_back({-c, pr});
    std::sort(pairs.begin(), pairs.end());
    // Inverted index: key → products holding it.
    std::map<NodeId, std::vector<NodeId>> holders;
    for (const auto& [id, k] : keys)
      for (NodeId x : k) holders[x].push_back(id);
    for (const auto& [negc, pr] : pairs) {
      const auto& ha = holders[pr.first];
      const auto& hb = holders[pr.second];
      std::vector<NodeId> both;
      std::set_intersection(ha.begin(), ha.end(), hb.begin(), hb.end(), std::back_inserter(both));
      if (both.size() < 2) continue;
      const NodeId prod = dag.raw_product(pr.first, pr.second);
      // x·y may already exist as a product node: it keeps its own factors.
      both.erase(std::remove(both.begin(), both.end(), prod), both.end());
      if (both.empty()) continue;
      for (NodeId id : both) {
        auto& k = keys[id];
        k.erase(std::find(k.begin(), k.end(), pr.first));
        k.erase(std::find(k.begin(), k.end(), pr.second));
        k.insert(std::lower_bound(k.begin(), k.end(), prod), prod);
        for (NodeId x : {pr.first, pr.second}) {
          auto& h = holders[x];
          h.erase(std::lower_bound(h.begin(), h.end(), id));
        }
        auto& hp = holders[prod];
        hp.insert(std::lower_bound(hp.begin(), hp.end(), id), id);
      }
      changed = true;
    }
  }
  for (auto& [id, k] : keys) {
    Factors f;
    for (NodeId x : k) f.emplace_back(x, 1);
    if (f != dag.node(id).factors) p.factors_override.emplace(id, std::move(f));
  }
}

}  // namespace

Program lower(Dag& dag, const std::vector<NodeId>& outputs) {
  Program p;
  p.dag = &dag;
  p.outputs = outputs;
  share_subproducts(dag, dag.reachable(outputs), p);

  // Post-order DFS over the (rewritten) graph: a deterministic topological order.
  std::vector<NodeId> order;
  std::unordered_map<NodeId, int> uses;
  std::unordered_map<NodeId, char> state;  // 1 = open, 2 = done
  // Children with their use weight (a power ≥ 2 counts as two uses).
  const auto children = [&](NodeId id) {
    std::vector<std::pair<NodeId, int>> c;
    const Node& n = dag.node(id);
    for (const auto& t : n.terms) c.emplace_back(t.first, 1);
    if (n.kind == Kind::Mul)
      for (const auto& [b, e] : p.factors(id)) c.emplace_back(b, (e >= 2 || e <= -2) ? 2 : 1);
    if (n.kind == Kind::Func) c.emplace_back(n.arg, 1);
    return c;
  };
  struct Frame {
    NodeId id;
    std::vector<std::pair<NodeId, int>> children;
    std::size_t next = 0;
  };
  std::vector<Frame> stack;
  for (NodeId root : outputs) {
    ++uses[root];
    if (state[root]) continue;
    state[root] = 1;
    stack.push_back({root, children(root)});
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.next < f.children.size()) {
        const NodeId ch = f.children[f.next++].first;
        if (!state[ch]) {
          state[ch] = 1;
          stack.push_back({ch, children(ch)});  // invalidates f
        }
        continue;
      }
      state[f.id] = 2;
      order.push_back(f.id);
      for (const auto& [ch, w] : f.children) uses[ch] += w;
      stack.pop_back();
    }
  }
  for (NodeId id : order) {
    const Node& n = dag.node(id);
    if (n.kind == Kind::Var) {
      p.used_vars.push_back(n.var);
      continue;
    }
    if (n.kind == Kind::Const) continue;
    if (uses[id] >= 2 || n.kind == Kind::Func) {
      p.temp_of.emplace(id, p.temps.size());
      p.temps.push_back(id);
    }
  }
  std::sort(p.used_vars.begin(), p.used_vars.end());
  return p;
}

}  // namespace tfgen

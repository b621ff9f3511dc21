#include "emit/lower.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>
#include <unordered_set>

namespace tfgen {
namespace {

using Factors = std::vector<std::pair<NodeId, int>>;
using Terms = std::vector<std::pair<NodeId, Rational>>;

// b^k (k ≥ 2), the DAG's own node, printed by repeated squaring from k = 4
// on: b^k = h·h (·b for an odd k) with h = b^⌊k/2⌋; b^3 = b²·b when b² is
// computed anyway (in `present`), else b·b·b like b² = b·b.
NodeId power(Dag& dag, Program& p, const std::unordered_set<NodeId>& present, NodeId b, int k) {
  const NodeId id = dag.product({{b, k}});
  if (k < 3 || p.factors_override.count(id)) return id;
  if (k == 3) {
    const NodeId sq = dag.product({{b, 2}});
    if (present.count(sq)) p.factors_override.emplace(id, Factors{{sq, 1}, {b, 1}});
    return id;
  }
  const NodeId h = k / 2 == 1 ? b : power(dag, p, present, b, k / 2);
  Factors f{{h, 1}, {h, 1}};
  if (k % 2) f.emplace_back(b, 1);
  p.factors_override.emplace(id, std::move(f));
  return id;
}

// How often each node is referenced in the graph of `nodes` (outputs count).
std::unordered_map<NodeId, int> references(const Dag& dag, const std::vector<NodeId>& nodes,
                                           const std::vector<NodeId>& outputs) {
  std::unordered_map<NodeId, int> refs;
  for (NodeId id : outputs) ++refs[id];
  for (NodeId id : nodes) {
    const Node& n = dag.node(id);
    for (const auto& t : n.terms) ++refs[t.first];
    for (const auto& f : n.factors) ++refs[f.first];
    if (n.kind == Kind::Func) ++refs[n.arg];
  }
  return refs;
}

// c·X as a sum's term (X, c): the DAG's sums hold products of coefficient 1.
std::pair<NodeId, Rational> as_term(Dag& dag, NodeId x) {
  const Node& n = dag.node(x);
  if (n.kind != Kind::Mul || n.coef == 1) return {x, 1};
  const Rational c = n.coef;
  const Factors f = n.factors;
  return {dag.product(f), c};
}

// The base to pull out of `t` (pass 0 of lower.hpp): the one in the most
// products of `t` that only this sum uses (ties: the least id), or none if no
// base is in two of them.
std::optional<NodeId> common_base(const Dag& dag, const Terms& t, const std::unordered_map<NodeId, int>& refs) {
  std::map<NodeId, int> count;
  for (const auto& [u, a] : t) {
    const Node& n = dag.node(u);
    const auto r = refs.find(u);
    if (n.kind != Kind::Mul || (r != refs.end() && r->second > 1)) continue;
    for (const auto& [b, e] : n.factors)
      if (e >= 1) ++count[b];
  }
  std::optional<NodeId> best;
  int most = 1;
  for (const auto& [b, c] : count)
    if (c > most) best = b, most = c;
  return best;
}

// Pass 0 of lower.hpp on the sum `id`: its terms become b·Q + the rest, for
// the common bases b in turn; returns the new inner sums Q (to factor too).
std::vector<NodeId> factor_sum(Dag& dag, Program& p, NodeId id, const std::unordered_map<NodeId, int>& refs) {
  Terms rest = dag.node(id).terms, out;
  std::vector<NodeId> inner;
  while (const std::optional<NodeId> b = common_base(dag, rest, refs)) {
    Terms q, keep;
    for (const auto& [u, a] : rest) {
      const Node& n = dag.node(u);
      const auto r = refs.find(u);
      const bool mine = n.kind == Kind::Mul && (r == refs.end() || r->second <= 1);
      const auto it = std::find_if(n.factors.begin(), n.factors.end(), [&](const auto& f) { return f.first == *b; });
      if (mine && it != n.factors.end() && it->second >= 1) {
        Factors f = n.factors;
        f[it - n.factors.begin()].second -= 1;
        q.emplace_back(dag.product(f), a);
      } else {
        keep.emplace_back(u, a);
      }
    }
    const NodeId qs = dag.sum(q);
    if (dag.node(qs).kind == Kind::Add) inner.push_back(qs);
    out.push_back(as_term(dag, dag.product({{*b, 1}, {qs, 1}})));
    rest = std::move(keep);
  }
  if (out.empty()) return inner;
  out.insert(out.end(), rest.begin(), rest.end());
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  p.terms_override.emplace(id, std::move(out));
  return inner;
}

// Pass 0 on every sum of `nodes`, and on the inner sums it makes.
void factor_sums(Dag& dag, const std::vector<NodeId>& nodes, const std::vector<NodeId>& outputs, Program& p) {
  const std::unordered_map<NodeId, int> refs = references(dag, nodes, outputs);
  std::vector<NodeId> work;
  for (NodeId id : nodes)
    if (dag.node(id).kind == Kind::Add) work.push_back(id);
  std::unordered_set<NodeId> done(work.begin(), work.end());
  for (std::size_t i = 0; i < work.size(); ++i)
    for (NodeId q : factor_sum(dag, p, work[i], refs))
      if (done.insert(q).second) work.push_back(q);
}

// The nodes reachable from `outputs` through the program's rewritten terms
// and factors, in increasing id.
std::vector<NodeId> reachable(const Program& p, const std::vector<NodeId>& outputs) {
  std::unordered_set<NodeId> seen;
  std::vector<NodeId> stack(outputs.begin(), outputs.end());
  while (!stack.empty()) {
    const NodeId id = stack.back();
    stack.pop_back();
    if (!seen.insert(id).second) continue;
    const Node& n = p.dag->node(id);
    if (n.kind == Kind::Add)
      for (const auto& t : p.terms(id)) stack.push_back(t.first);
    if (n.kind == Kind::Mul)
      for (const auto& f : p.factors(id)) stack.push_back(f.first);
    if (n.kind == Kind::Func) stack.push_back(n.arg);
  }
  std::vector<NodeId> out(seen.begin(), seen.end());
  std::sort(out.begin(), out.end());
  return out;
}

// A product's factors as keys of exponent ±1: the numerator keys (b, or the
// node b^e) for sharing, the denominator ones (b^|e|) for one division.
struct ProductKeys {
  std::vector<NodeId> num, den;
};

ProductKeys product_keys(Dag& dag, Program& p, const std::unordered_set<NodeId>& present, const Factors& factors) {
  ProductKeys k;
  for (const auto& [b, e] : factors) {
    const int mag = std::abs(e);
    (e > 0 ? k.num : k.den).push_back(mag == 1 ? b : power(dag, p, present, b, mag));
  }
  std::sort(k.num.begin(), k.num.end());
  std::sort(k.den.begin(), k.den.end());
  return k;
}

// Rewrites `keys` (node → sorted keys) so that no pair of keys occurs in two
// nodes: the most frequent pair first becomes one node `make(a, b)`, which
// replaces the pair in every node holding it.
template <class Make>
void share_pairs(std::map<NodeId, std::vector<NodeId>>& keys, Make make) {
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
    std::map<NodeId, std::vector<NodeId>> holders;  // key → nodes holding it
    for (const auto& [id, k] : keys)
      for (NodeId x : k) holders[x].push_back(id);
    for (const auto& [negc, pr] : pairs) {
      const auto& ha = holders[pr.first];
      const auto& hb = holders[pr.second];
      std::vector<NodeId> both;
      std::set_intersection(ha.begin(), ha.end(), hb.begin(), hb.end(), std::back_inserter(both));
      if (both.size() < 2) continue;
      const NodeId joined = make(pr.first, pr.second);
      // The pair may already be a node of its own: it keeps its own keys.
      both.erase(std::remove(both.begin(), both.end(), joined), both.end());
      if (both.empty()) continue;
      for (NodeId id : both) {
        auto& k = keys[id];
        k.erase(std::find(k.begin(), k.end(), pr.first));
        k.erase(std::find(k.begin(), k.end(), pr.second));
        k.insert(std::lower_bound(k.begin(), k.end(), joined), joined);
        for (NodeId x : {pr.first, pr.second}) {
          auto& h = holders[x];
          h.erase(std::lower_bound(h.begin(), h.end(), id));
        }
        auto& hj = holders[joined];
        hj.insert(std::lower_bound(hj.begin(), hj.end(), id), id);
      }
      changed = true;
    }
  }
}

// Passes 1 and 2 of lower.hpp on every product in `nodes`.
void lower_products(Dag& dag, const std::vector<NodeId>& nodes, Program& p) {
  const std::unordered_set<NodeId> present(nodes.begin(), nodes.end());
  std::map<NodeId, std::vector<NodeId>> num;
  std::map<NodeId, std::vector<NodeId>> den;
  for (NodeId id : nodes) {
    if (dag.node(id).kind != Kind::Mul) continue;
    const Factors factors = dag.node(id).factors;  // copy: product() may reallocate the nodes
    const Rational c = dag.node(id).coef;
    if (c == 1 && factors.size() == 1 && factors[0].second >= 2) {
      power(dag, p, present, factors[0].first, factors[0].second);  // b^k itself
      continue;
    }
    ProductKeys k = product_keys(dag, p, present, factors);
    if (k.num.size() >= 2 && cln::abs(c) != 1) {  // |c| a factor like the others
      k.num.push_back(dag.constant(cln::abs(c)));
      p.coef_override.emplace(id, cln::minusp(c) ? -1 : 1);
      std::sort(k.num.begin(), k.num.end());
    }
    num.emplace(id, std::move(k.num));
    den.emplace(id, std::move(k.den));
  }
  share_pairs(num, [&](NodeId a, NodeId b) { return dag.raw_product(a, b); });
  for (auto& [id, k] : num) {
    if (const auto c = p.coef_override.find(id); c != p.coef_override.end()) {
      // |coefficient| not shared with another product: printed as a coefficient.
      const auto it = std::find(k.begin(), k.end(), dag.constant(cln::abs(dag.node(id).coef)));
      if (it != k.end()) k.erase(it), p.coef_override.erase(c);
    }
    Factors f;
    for (NodeId x : k) f.emplace_back(x, 1);
    for (NodeId x : den[id]) f.emplace_back(x, -1);
    if (f != dag.node(id).factors) p.factors_override.emplace(id, std::move(f));
  }
}

// Sums of more terms than this are left out of pass 3 (its pairs grow as the
// square of the terms; at n = rho = 5 the unbounded pass took most of the
// generation time).
constexpr std::size_t kMaxPairTerms = 24;

// Pass 3 of lower.hpp on every sum in `nodes`. A term a·u of a sum is keyed
// by u; the pair (u, v) of a·u + b·v is shared when b/a agrees, so each sum's
// keys are grouped by ratio first: keys (u, v) of two sums match only when
// both hold them with the same b/a.
void lower_sums(Dag& dag, const std::vector<NodeId>& nodes, Program& p) {
  // The pair sharing of products works on plain keys; a sum's term a·u is
  // key u, and a pair is joined only where its ratio agrees (checked here).
  std::map<NodeId, Terms> terms;
  for (NodeId id : nodes)
    if (dag.node(id).kind == Kind::Add && p.terms(id).size() >= 2 && p.terms(id).size() <= kMaxPairTerms)
      terms.emplace(id, p.terms(id));
  const auto coef = [](const Terms& t, NodeId u) -> const Rational* {
    const auto it = std::lower_bound(t.begin(), t.end(), u, [](const auto& x, NodeId v) { return x.first < v; });
    return it != t.end() && it->first == u ? &it->second : nullptr;
  };
  for (bool changed = true; changed;) {
    changed = false;
    // (u, v, b/a) → number of sums holding a·u + b·v.
    using Key = std::tuple<NodeId, NodeId, Rational>;
    const auto less = [](const Key& x, const Key& y) {
      if (std::get<0>(x) != std::get<0>(y)) return std::get<0>(x) < std::get<0>(y);
      if (std::get<1>(x) != std::get<1>(y)) return std::get<1>(x) < std::get<1>(y);
      return cln::compare(std::get<2>(x), std::get<2>(y)) < 0;
    };
    std::map<Key, int, decltype(less)> count(less);
    for (const auto& [id, t] : terms)
      for (std::size_t i = 0; i < t.size(); ++i)
        for (std::size_t j = i + 1; j < t.size(); ++j) ++count[Key{t[i].first, t[j].first, t[j].second / t[i].second}];
    std::vector<std::pair<int, Key>> pairs;
    for (const auto& [k, c] : count)
      if (c >= 2) pairs.push_back({-c, k});
    std::stable_sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    std::map<NodeId, std::vector<NodeId>> holders;  // term → sums holding it
    for (const auto& [id, t] : terms)
      for (const auto& [u, a] : t) holders[u].push_back(id);
    for (const auto& [negc, key] : pairs) {
      const auto& [u, v, r] = key;
      std::vector<NodeId> both;
      for (NodeId id : holders[u]) {
        const Terms& t = terms[id];
        const Rational* a = coef(t, u);
        const Rational* b = coef(t, v);
        if (a && b && *b / *a == r) both.push_back(id);
      }
      if (both.size() < 2) continue;
      const NodeId joined = dag.raw_sum(u, v, r);
      both.erase(std::remove(both.begin(), both.end(), joined), both.end());
      if (both.empty()) continue;
      for (NodeId id : both) {
        Terms& t = terms[id];
        const Rational a = *coef(t, u);
        t.erase(std::find_if(t.begin(), t.end(), [&](const auto& x) { return x.first == u; }));
        t.erase(std::find_if(t.begin(), t.end(), [&](const auto& x) { return x.first == v; }));
        const auto at = std::lower_bound(t.begin(), t.end(), joined, [](const auto& x, NodeId w) { return x.first < w; });
        if (at != t.end() && at->first == joined) at->second = at->second + a;  // rare: zero stays a 0·x term
        else t.insert(at, {joined, a});
        for (NodeId x : {u, v}) {
          auto& h = holders[x];
          h.erase(std::lower_bound(h.begin(), h.end(), id));
        }
        auto& hj = holders[joined];
        hj.insert(std::lower_bound(hj.begin(), hj.end(), id), id);
      }
      changed = true;
    }
  }
  for (auto& [id, t] : terms) {
    t.erase(std::remove_if(t.begin(), t.end(), [](const auto& x) { return cln::zerop(x.second); }), t.end());
    if (t != dag.node(id).terms) p.terms_override[id] = std::move(t);
  }
}

// The node a rewritten node stands for when it is a mere copy of another (a
// sum rewritten to the one term 1·(b·Q), a product to the one factor x¹),
// or the node itself.
NodeId target(const Program& p, NodeId id) {
  for (;;) {
    const Node& n = p.dag->node(id);
    if (n.kind == Kind::Add && cln::zerop(n.coef) && p.terms_override.count(id)) {
      const auto& t = p.terms(id);
      if (t.size() != 1 || t[0].second != 1) return id;
      id = t[0].first;
    } else if (n.kind == Kind::Mul && p.factors_override.count(id) && p.coef(id) == 1) {
      const auto& f = p.factors(id);
      if (f.size() != 1 || f[0].second != 1) return id;
      id = f[0].first;
    } else {
      return id;
    }
  }
}

// Every reference to a copy becomes a reference to what it copies.
void resolve_copies(Program& p, const std::vector<NodeId>& nodes) {
  for (NodeId& out : p.outputs) out = target(p, out);
  for (NodeId id : nodes) {
    const Node& n = p.dag->node(id);
    if (n.kind == Kind::Add) {
      auto t = p.terms(id);
      bool changed = false;
      for (auto& [u, a] : t)
        if (const NodeId v = target(p, u); v != u) u = v, changed = true;
      if (!changed) continue;
      std::sort(t.begin(), t.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      p.terms_override[id] = std::move(t);
    } else if (n.kind == Kind::Mul) {
      auto f = p.factors(id);
      bool changed = false;
      for (auto& [b, e] : f)
        if (const NodeId v = target(p, b); v != b) b = v, changed = true;
      if (changed) p.factors_override[id] = std::move(f);
    }
  }
}

}  // namespace

Program lower(Dag& dag, const std::vector<NodeId>& outputs) {
  Program p;
  p.dag = &dag;
  p.outputs = outputs;
  factor_sums(dag, dag.reachable(outputs), outputs, p);
  const std::vector<NodeId> nodes = reachable(p, outputs);
  lower_products(dag, nodes, p);
  lower_sums(dag, nodes, p);
  resolve_copies(p, reachable(p, outputs));
  const std::vector<NodeId>& roots = p.outputs;

  // Post-order DFS over the (rewritten) graph: a deterministic topological order.
  std::vector<NodeId> order;
  std::unordered_map<NodeId, int> uses;
  std::unordered_map<NodeId, char> state;  // 1 = open, 2 = done
  // Children with their use weight (a power ≥ 2 counts as two uses).
  const auto children = [&](NodeId id) {
    std::vector<std::pair<NodeId, int>> c;
    const Node& n = dag.node(id);
    if (n.kind == Kind::Add)
      for (const auto& t : p.terms(id)) c.emplace_back(t.first, 1);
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
  for (NodeId root : roots) {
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

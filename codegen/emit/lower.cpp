#include "emit/lower.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <queue>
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
std::unordered_map<NodeId, int> references(const Program& p, const std::vector<NodeId>& nodes,
                                           const std::vector<NodeId>& outputs) {
  std::unordered_map<NodeId, int> refs;
  for (NodeId id : outputs) ++refs[id];
  for (NodeId id : nodes) {
    const Node& n = p.dag->node(id);
    for (const auto& t : p.terms(id)) ++refs[t.first];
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
  Terms rest = p.terms(id), out;
  std::vector<NodeId> inner;
  while (const std::optional<NodeId> b = common_base(dag, rest, refs)) {
    Terms q, keep;
    for (const auto& [u, a] : rest) {
      const Node& n = dag.node(u);
      const auto r = refs.find(u);
      const bool mine = n.kind == Kind::Mul && (r == refs.end() || r->second <= 1);
      const auto it = std::find_if(n.factors.begin(), n.factors.end(), [&](const auto& f) { return f.first == *b; });
      if (mine && it != n.factors.end() && it->second >= 1) {
        q.emplace_back(u, a);
      } else {
        keep.emplace_back(u, a);
      }
    }
    // b^m with m the least power of b in these products: x²·A + x³·B = x²·(A + x·B).
    int m = 0;
    for (const auto& [u, a] : q)
      for (const auto& [f, e] : dag.node(u).factors)
        if (f == *b) m = m == 0 ? e : std::min(m, e);
    for (auto& [u, a] : q) {
      Factors f = dag.node(u).factors;
      for (auto& [g, e] : f)
        if (g == *b) e -= m;
      u = dag.product(f);
    }
    const NodeId qs = dag.sum(q);
    if (dag.node(qs).kind == Kind::Add) inner.push_back(qs);
    out.push_back(as_term(dag, dag.product({{*b, m}, {qs, 1}})));
    rest = std::move(keep);
  }
  if (out.empty()) return inner;
  out.insert(out.end(), rest.begin(), rest.end());
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  p.terms_override[id] = std::move(out);
  return inner;
}

// A sum that is a term of one sum alone and has no constant: its terms can
// be that sum's own (pass 0 of lower.hpp).
std::unordered_set<NodeId> single_use_sums(const Dag& dag, const std::vector<NodeId>& nodes,
                                           const std::unordered_map<NodeId, int>& refs) {
  std::unordered_set<NodeId> in_sum;
  for (NodeId id : nodes)
    if (dag.node(id).kind == Kind::Add)
      for (const auto& [u, a] : dag.node(id).terms) {
        const Node& t = dag.node(u);
        if (t.kind == Kind::Add && cln::zerop(t.coef) && refs.at(u) == 1) in_sum.insert(u);
      }
  return in_sum;
}

// The terms of the sum `id` with every single-use sub-sum replaced by its
// terms (recursively), like terms merged, zeros dropped.
Terms flat_terms(const Dag& dag, NodeId id, const std::unordered_set<NodeId>& inline_sums) {
  std::map<NodeId, Rational> acc;
  std::vector<std::pair<NodeId, Rational>> stack(dag.node(id).terms.rbegin(), dag.node(id).terms.rend());
  while (!stack.empty()) {
    const auto [u, a] = stack.back();
    stack.pop_back();
    if (inline_sums.count(u)) {
      for (const auto& [v, b] : dag.node(u).terms) stack.emplace_back(v, a * b);
      continue;
    }
    auto [it, fresh] = acc.emplace(u, a);
    if (!fresh) it->second = it->second + a;
  }
  Terms t;
  for (const auto& [u, a] : acc)
    if (!cln::zerop(a)) t.emplace_back(u, a);
  return t;
}

// Single-use sub-sums flattened into the sums that hold them (they may
// cancel or meet like terms there).
void flatten_sums(const Dag& dag, const std::vector<NodeId>& nodes, const std::vector<NodeId>& outputs, Program& p) {
  const std::unordered_set<NodeId> inline_sums = single_use_sums(dag, nodes, references(p, nodes, outputs));
  for (NodeId id : nodes) {
    if (dag.node(id).kind != Kind::Add || inline_sums.count(id)) continue;
    const bool holds = std::any_of(dag.node(id).terms.begin(), dag.node(id).terms.end(),
                                   [&](const auto& t) { return inline_sums.count(t.first) > 0; });
    if (holds) p.terms_override[id] = flat_terms(dag, id, inline_sums);
  }
}

// Pass 0 on every sum of `nodes`, and on the inner sums it makes.
void factor_sums(Dag& dag, const std::vector<NodeId>& nodes, const std::vector<NodeId>& outputs, Program& p) {
  const std::unordered_map<NodeId, int> refs = references(p, nodes, outputs);
  std::vector<NodeId> work;
  for (NodeId id : nodes)
    if (dag.node(id).kind == Kind::Add) work.push_back(id);
  std::unordered_set<NodeId> done(work.begin(), work.end());
  for (std::size_t i = 0; i < work.size(); ++i)
    for (NodeId q : factor_sum(dag, p, work[i], refs))
      if (done.insert(q).second) work.push_back(q);
}

// A sum's term a·X, X a product and |a| ≠ 1, becomes the product |a|·X of
// sign a: its coefficient is then a factor pass 2 may share (2·x·y and
// 2·x·z in two sums share 2·x) and equal terms of two sums are one node.
void coefficients_into_products(Dag& dag, const std::vector<NodeId>& nodes, Program& p) {
  for (NodeId id : nodes) {
    if (dag.node(id).kind != Kind::Add) continue;
    Terms t = p.terms(id);
    bool changed = false;
    for (auto& [u, a] : t) {
      if (dag.node(u).kind != Kind::Mul || dag.node(u).coef != 1 || cln::abs(a) == 1) continue;
      const Factors f = dag.node(u).factors;  // copy: product() may reallocate the nodes
      u = dag.product(f, cln::abs(a));
      a = cln::minusp(a) ? -1 : 1;
      changed = true;
    }
    if (!changed) continue;
    std::sort(t.begin(), t.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    p.terms_override[id] = std::move(t);
  }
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

// Pair counts kept up to date while pairs are replaced (Re-Pair style): each
// pair is counted once, a replacement adjusts the counts of the pairs it
// breaks and makes, and the most frequent pair (ties: the least key) comes
// first from a heap whose outdated entries are skipped. The cost is linear
// in the pairs made, not in the rounds times all pairs.
template <class Key, class Hash, class Less>
class PairCounts {
 public:
  void add(const Key& k, NodeId holder) {
    Entry& e = map_[k];
    ++e.count;
    e.holders.push_back(holder);
    if (e.count >= 2) heap_.push({e.count, k});
  }
  void remove(const Key& k) { --map_.at(k).count; }
  // The most frequent pair held twice or more and the nodes that held it at
  // some time (to be checked; unsorted, maybe repeated), or none.
  std::optional<std::pair<Key, std::vector<NodeId>*>> pop() {
    while (!heap_.empty()) {
      const Item top = heap_.top();
      heap_.pop();
      Entry& e = map_.at(top.key);
      if (e.count == top.count) return std::pair<Key, std::vector<NodeId>*>{top.key, &e.holders};
    }
    return std::nullopt;
  }

 private:
  struct Entry {
    int count = 0;
    std::vector<NodeId> holders;
  };
  struct Item {
    int count;
    Key key;
  };
  struct Before {  // heap order: the top has the greatest count, then the least key
    bool operator()(const Item& x, const Item& y) const {
      return x.count != y.count ? x.count < y.count : Less{}(y.key, x.key);
    }
  };
  std::unordered_map<Key, Entry, Hash> map_;  // node-based: holders stay put
  std::priority_queue<Item, std::vector<Item>, Before> heap_;
};

using KeyPair = std::pair<NodeId, NodeId>;
struct KeyPairHash {
  std::size_t operator()(const KeyPair& k) const { return std::hash<std::uint64_t>{}((std::uint64_t(k.first) << 32) | k.second); }
};

// The elements that may be in a repeated pair: those of two or more nodes
// (or twice in one) at the start, and the joined nodes. An element of a
// single node (most terms of a large sum) is in no pair that repeats, so its
// pairs are not counted.
class Active {
 public:
  template <class Lists, class ElementOf>
  Active(const Lists& lists, ElementOf element_of) {
    std::unordered_map<NodeId, int> occurrences;
    for (const auto& [id, list] : lists)
      for (const auto& x : list)
        if (++occurrences[element_of(x)] == 1) only_in_[element_of(x)] = id;
    for (const auto& [x, c] : occurrences)
      if (c >= 2) active_.insert(x), only_in_.erase(x);
  }
  bool operator()(NodeId x) const { return active_.count(x) > 0; }
  // Marks x active; the node that held it alone (whose pairs with x are then
  // to be counted), if any.
  std::optional<NodeId> activate(NodeId x) {
    if (!active_.insert(x).second) return std::nullopt;
    const auto it = only_in_.find(x);
    return it == only_in_.end() ? std::nullopt : std::optional<NodeId>(it->second);
  }

 private:
  std::unordered_set<NodeId> active_;
  std::unordered_map<NodeId, NodeId> only_in_;
};

using KeyCounts = PairCounts<KeyPair, KeyPairHash, std::less<KeyPair>>;

KeyPair ordered(NodeId x, NodeId y) { return x <= y ? KeyPair{x, y} : KeyPair{y, x}; }

// The pairs of x (at one of its places) with the other active keys of `k`,
// added to or removed from `counts`.
void count_key(const std::vector<NodeId>& k, NodeId x, NodeId id, const Active& active, KeyCounts& counts, bool add) {
  if (!active(x)) return;
  bool self = false;  // x's own place, skipped once
  for (NodeId y : k) {
    if (y == x && !self) {
      self = true;
      continue;
    }
    if (active(y)) add ? counts.add(ordered(x, y), id) : counts.remove(ordered(x, y));
  }
}

// In the sorted `k`, one occurrence of a and one of b replaced by `joined`,
// the counts of the pairs of `id` updated.
void replace_pair(std::vector<NodeId>& k, NodeId id, NodeId a, NodeId b, NodeId joined, const Active& active,
                  KeyCounts& counts) {
  count_key(k, a, id, active, counts, false);
  k.erase(std::lower_bound(k.begin(), k.end(), a));
  count_key(k, b, id, active, counts, false);
  k.erase(std::lower_bound(k.begin(), k.end(), b));
  k.insert(std::lower_bound(k.begin(), k.end(), joined), joined);
  count_key(k, joined, id, active, counts, true);
}

// Rewrites `keys` (node → sorted keys) so that no pair of keys occurs in two
// nodes: the most frequent pair first becomes one node `make(a, b)`, which
// replaces the pair in every node holding it.
template <class Make>
void share_pairs(std::map<NodeId, std::vector<NodeId>>& keys, Make make) {
  Active active(keys, [](NodeId x) { return x; });
  KeyCounts counts;
  for (const auto& [id, k] : keys)
    for (std::size_t i = 0; i < k.size(); ++i)
      for (std::size_t j = i + 1; j < k.size(); ++j)
        if (active(k[i]) && active(k[j])) counts.add({k[i], k[j]}, id);
  while (const auto top = counts.pop()) {
    const auto [a, b] = top->first;
    std::vector<NodeId>& held = *top->second;
    std::sort(held.begin(), held.end());
    held.erase(std::unique(held.begin(), held.end()), held.end());
    std::vector<NodeId> both;
    for (NodeId id : held) {
      const auto& k = keys.at(id);
      const auto [lo, hi] = std::equal_range(k.begin(), k.end(), a);
      if (hi - lo >= (a == b ? 2 : 1) && std::binary_search(k.begin(), k.end(), b)) both.push_back(id);
    }
    held = both;
    if (both.size() < 2) continue;
    const NodeId joined = make(a, b);
    if (const auto alone = active.activate(joined)) count_key(keys.at(*alone), joined, *alone, active, counts, true);
    // The pair may already be a node of its own: it keeps its own keys.
    both.erase(std::remove(both.begin(), both.end(), joined), both.end());
    for (NodeId id : both) replace_pair(keys.at(id), id, a, b, joined, active, counts);
    held.assign(held.size() > both.size() ? 1 : 0, joined);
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

// A pair of terms a·u + b·v (u < v) of a sum, keyed by (u, v, b/a).
using TermPair = std::tuple<NodeId, NodeId, Rational>;
struct TermPairHash {
  std::size_t operator()(const TermPair& k) const {
    return KeyPairHash{}({std::get<0>(k), std::get<1>(k)}) ^ (std::size_t(cln::equal_hashcode(std::get<2>(k))) * 0x9e3779b97f4a7c15ULL);
  }
};
struct TermPairLess {
  bool operator()(const TermPair& x, const TermPair& y) const {
    if (std::get<0>(x) != std::get<0>(y)) return std::get<0>(x) < std::get<0>(y);
    if (std::get<1>(x) != std::get<1>(y)) return std::get<1>(x) < std::get<1>(y);
    return cln::compare(std::get<2>(x), std::get<2>(y)) < 0;
  }
};
using TermPairCounts = PairCounts<TermPair, TermPairHash, TermPairLess>;

// The key of the terms x, y of a sum (x.first < y.first), none when a
// coefficient is zero (a merged 0·x term, see replace_terms).
std::optional<TermPair> term_pair(const std::pair<NodeId, Rational>& x, const std::pair<NodeId, Rational>& y) {
  if (cln::zerop(x.second) || cln::zerop(y.second)) return std::nullopt;
  return x.first < y.first ? TermPair{x.first, y.first, y.second / x.second}
                           : TermPair{y.first, x.first, x.second / y.second};
}

// Every pair of `t` that holds the term at `at`, both terms active, added
// to or removed from `counts`.
void count_with(const Terms& t, std::size_t at, NodeId id, const Active& active, TermPairCounts& counts, bool add) {
  if (!active(t[at].first)) return;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (i != at && active(t[i].first))
      if (const auto k = term_pair(t[at], t[i])) add ? counts.add(*k, id) : counts.remove(*k);
}

const Rational* coef_of(const Terms& t, NodeId u) {
  const auto it = std::lower_bound(t.begin(), t.end(), u, [](const auto& x, NodeId v) { return x.first < v; });
  return it != t.end() && it->first == u ? &it->second : nullptr;
}

std::size_t index_of(const Terms& t, NodeId u) {
  return std::lower_bound(t.begin(), t.end(), u, [](const auto& x, NodeId v) { return x.first < v; }) - t.begin();
}

// In the sum `id` of terms `t`, a·u + b·v replaced by a·joined (b·joined
// when v is the joined sum's unit term), the pair counts updated.
void replace_terms(Terms& t, NodeId id, NodeId u, NodeId v, NodeId joined, bool v_unit, const Active& active,
                   TermPairCounts& counts) {
  const Rational a = *coef_of(t, v_unit ? v : u);
  count_with(t, index_of(t, u), id, active, counts, false);
  t.erase(t.begin() + index_of(t, u));
  count_with(t, index_of(t, v), id, active, counts, false);
  t.erase(t.begin() + index_of(t, v));
  std::size_t at = index_of(t, joined);
  if (at != t.size() && t[at].first == joined) {  // rare: zero stays a 0·x term
    count_with(t, at, id, active, counts, false);
    t[at].second = t[at].second + a;
  } else {
    t.insert(t.begin() + at, {joined, a});
  }
  count_with(t, at, id, active, counts, true);
}

// Sums of more terms than this are left out of pass 3 (a sum of k terms
// holds k(k−1)/2 pairs). Measured (docs/benchmarks.md): without the bound
// n = ρ = 6 has 10 % fewer operations but takes 2.5× main's generation time.
constexpr std::size_t kMaxPairTerms = 24;

// Pass 3 of lower.hpp on every sum in `nodes`: a term a·u of a sum is keyed
// by u, and the pair (u, v) of a·u + b·v is shared by the sums that hold it
// with the same b/a.
void lower_sums(Dag& dag, const std::vector<NodeId>& nodes, Program& p) {
  std::map<NodeId, Terms> terms;
  for (NodeId id : nodes)
    if (dag.node(id).kind == Kind::Add && p.terms(id).size() >= 2 && p.terms(id).size() <= kMaxPairTerms)
      terms.emplace(id, p.terms(id));
  Active active(terms, [](const auto& term) { return term.first; });
  TermPairCounts counts;
  for (const auto& [id, t] : terms)
    for (std::size_t i = 0; i < t.size(); ++i)
      for (std::size_t j = i + 1; j < t.size(); ++j)
        if (active(t[i].first) && active(t[j].first))
          if (const auto k = term_pair(t[i], t[j])) counts.add(*k, id);
  while (const auto top = counts.pop()) {
    const auto& [u, v, r] = top->first;
    std::vector<NodeId>& held = *top->second;
    std::sort(held.begin(), held.end());
    held.erase(std::unique(held.begin(), held.end()), held.end());
    std::vector<NodeId> both;
    for (NodeId id : held) {
      const Terms& t = terms.at(id);
      const Rational* a = coef_of(t, u);
      const Rational* b = coef_of(t, v);
      if (a && b && !cln::zerop(*a) && *b / *a == r) both.push_back(id);
    }
    held = both;
    if (both.size() < 2) continue;
    // The unit term of the joined sum: the one whose coefficient is ±1 in
    // more of its holders (they then need no multiplication for it).
    const auto unit_in = [&](NodeId w) {
      return std::count_if(both.begin(), both.end(), [&](NodeId id) { return cln::abs(*coef_of(terms.at(id), w)) == 1; });
    };
    const bool v_unit = unit_in(v) > unit_in(u);
    const NodeId joined = v_unit ? dag.raw_sum({{u, Rational(1) / r}, {v, 1}}) : dag.raw_sum(u, v, r);
    if (const auto alone = active.activate(joined)) {
      const Terms& t = terms.at(*alone);
      count_with(t, index_of(t, joined), *alone, active, counts, true);
    }
    both.erase(std::remove(both.begin(), both.end(), joined), both.end());
    for (NodeId id : both) replace_terms(terms.at(id), id, u, v, joined, v_unit, active, counts);
    held.assign(held.size() > both.size() ? 1 : 0, joined);
  }
  for (auto& [id, t] : terms) {
    t.erase(std::remove_if(t.begin(), t.end(), [](const auto& x) { return cln::zerop(x.second); }), t.end());
    if (t != dag.node(id).terms) p.terms_override[id] = std::move(t);
  }
}

// Pass 4 of lower.hpp on the sum `id`: the terms of one coefficient
// magnitude c ≠ 1, two or more of them, become one term c·G, G = Σ ±u with
// the first term's sign +: 2u − 2v + 3w = 2·(u − v) + 3w (one multiplication
// for the group instead of one per term).
void group_coefficients(Dag& dag, Program& p, NodeId id) {
  const Terms& t = p.terms(id);
  std::map<Rational, Terms, bool (*)(const Rational&, const Rational&)> by_mag(
      [](const Rational& x, const Rational& y) { return cln::compare(x, y) < 0; });
  for (const auto& [u, a] : t)
    if (cln::abs(a) != 1) by_mag[cln::abs(a)].emplace_back(u, a);
  Terms out;
  for (const auto& [u, a] : t)
    if (cln::abs(a) == 1 || by_mag.at(cln::abs(a)).size() < 2) out.emplace_back(u, a);
  if (out.size() == t.size()) return;
  for (auto& [c, g] : by_mag) {
    if (g.size() < 2) continue;
    const Rational first = g[0].second;
    for (auto& [u, a] : g) a = a / first;
    out.emplace_back(dag.raw_sum(g), first);
  }
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  p.terms_override[id] = std::move(out);
}

// Pass 4 on every sum reachable from the outputs.
void group_all_coefficients(Dag& dag, Program& p) {
  for (NodeId id : reachable(p, p.outputs))
    if (dag.node(id).kind == Kind::Add) group_coefficients(dag, p, id);
}

// The node a rewritten node stands for, times a scale, when it is a mere
// scaled copy of another (a sum rewritten to the one term c·G, as pass 4
// makes them, a product to c·x¹), or the node itself, scale 1.
std::pair<NodeId, Rational> target(const Program& p, NodeId id) {
  Rational scale = 1;
  for (;;) {
    const Node& n = p.dag->node(id);
    if (n.kind == Kind::Add && cln::zerop(n.coef) && p.terms_override.count(id)) {
      const auto& t = p.terms(id);
      if (t.size() != 1 || cln::zerop(t[0].second)) return {id, scale};
      scale = scale * t[0].second, id = t[0].first;
    } else if (n.kind == Kind::Mul && p.factors_override.count(id)) {
      const auto& f = p.factors(id);
      if (f.size() != 1 || f[0].second != 1) return {id, scale};
      scale = scale * p.coef(id), id = f[0].first;
    } else {
      return {id, scale};
    }
  }
}

// The terms of a sum with every copy replaced by what it copies, like terms
// merged (a zero coefficient stays only if all are zero).
Terms resolved_terms(const Program& p, const Terms& t, bool& changed) {
  std::map<NodeId, Rational> acc;
  for (const auto& [u, a] : t) {
    const auto [v, c] = target(p, u);
    if (v != u || c != 1) changed = true;
    auto [it, fresh] = acc.emplace(v, a * c);
    if (!fresh) it->second = it->second + a * c, changed = true;
  }
  Terms out;
  for (const auto& [u, a] : acc)
    if (!cln::zerop(a)) out.emplace_back(u, a);
  if (out.empty()) out.assign(acc.begin(), acc.end());
  return out;
}

// Every reference to a copy becomes a reference to what it copies, its
// scale moved into the coefficient of the term or of the product (an output
// follows only unscaled copies).
void resolve_copies(Program& p, const std::vector<NodeId>& nodes) {
  for (NodeId& out : p.outputs)
    if (const auto [v, c] = target(p, out); c == 1) out = v;
  for (NodeId id : nodes) {
    const Node& n = p.dag->node(id);
    if (n.kind == Kind::Add) {
      bool changed = false;
      Terms t = resolved_terms(p, p.terms(id), changed);
      if (changed) p.terms_override[id] = std::move(t);
    } else if (n.kind == Kind::Mul) {
      auto f = p.factors(id);
      Rational coef = p.coef(id);
      bool changed = false;
      for (auto& [b, e] : f) {
        // A scaled copy only where the product keeps its sign: a product
        // term of a sum prints its sign before the sum's own.
        const auto [v, c] = target(p, b);
        const Rational scaled = coef * cln::expt(c, e);
        if (v != b && cln::minusp(scaled) == cln::minusp(coef)) b = v, coef = scaled, changed = true;
      }
      if (!changed) continue;
      p.factors_override[id] = std::move(f);
      if (coef != p.coef(id)) p.coef_override[id] = coef;
    }
  }
}

}  // namespace

Program lower(Dag& dag, const std::vector<NodeId>& outputs) {
  Program p;
  p.dag = &dag;
  p.outputs = outputs;
  flatten_sums(dag, dag.reachable(outputs), outputs, p);
  factor_sums(dag, reachable(p, outputs), outputs, p);
  coefficients_into_products(dag, reachable(p, outputs), p);
  const std::vector<NodeId> nodes = reachable(p, outputs);
  lower_products(dag, nodes, p);
  lower_sums(dag, nodes, p);
  group_all_coefficients(dag, p);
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

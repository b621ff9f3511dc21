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
  // Products and sums rewritten by the passes below: the factor (term) list
  // to print instead of the node's own (coefficient and constant unchanged).
  // A factor's exponent is then ±1 (a repeated base is listed twice).
  std::unordered_map<NodeId, std::vector<std::pair<NodeId, int>>> factors_override;
  std::unordered_map<NodeId, std::vector<std::pair<NodeId, Rational>>> terms_override;
  // Products whose coefficient's magnitude became one of their factors: ±1.
  std::unordered_map<NodeId, Rational> coef_override;

  const std::vector<std::pair<NodeId, int>>& factors(NodeId id) const {
    const auto it = factors_override.find(id);
    return it != factors_override.end() ? it->second : dag->node(id).factors;
  }
  const Rational& coef(NodeId id) const {
    const auto it = coef_override.find(id);
    return it != coef_override.end() ? it->second : dag->node(id).coef;
  }
  const std::vector<std::pair<NodeId, Rational>>& terms(NodeId id) const {
    const auto it = terms_override.find(id);
    return it != terms_override.end() ? it->second : dag->node(id).terms;
  }
};

// 0. Single-use sub-sums flattened: a sum that is a term of one sum alone
//    (and has no constant) gives that sum its terms, like terms merged.
//    Then common factors out of sums: a base that occurs in two or more of
//    a sum's products (used by that sum alone) is pulled out with its least
//    power there, a·x·y + b·x²·z + c·x = x·(a·y + b·x·z + c), greedily, the
//    most frequent base first; the inner sum is treated the same way.
//    Products of sums stay factored (the DAG never expands them). A sum's
//    term a·X, X a product, |a| ≠ 1, becomes the product |a|·X (sign of a),
//    so that pass 2 can share the coefficient with other factors.
// 1. Powers by repeated squaring: b^k (k ≥ 4) is b^(k/2)·b^(k/2), times b
//    when k is odd, so x^5 = x2·x2·x with x2 = x·x (3 multiplications, not
//    4); b^-k is one division by b^k. The whole denominator of a product is
//    one division.
// 2. Common sub-products: a pair of numerator factors that occurs in two or
//    more products becomes one product node (x·y·z and x·y·w share x·y),
//    greedily, most frequent pair first, until no pair repeats. A
//    coefficient is a factor too (2·x·y and 2·x·z share 2·x).
// 3. Common sub-sums, the same for sums: a pair of terms a·u + b·v that
//    occurs (up to a common factor: 2u + 4v and −u − 2v) in two or more sums
//    becomes one sum node u + (b/a)·v, or (a/b)·u + v when more of its sums
//    hold v with coefficient ±1; sums of at most 24 terms.
//    Passes 2 and 3 count each pair once and update the counts as pairs are
//    replaced (Re-Pair style), so their cost follows the pairs they make.
// 4. Coefficient groups: the terms of a sum with one coefficient magnitude
//    c ≠ 1, two or more, become c·G: 2u − 2v + 3w = 2·(u − v) + 3w. A sum
//    left as the one term c·G (a product as c·x) is a scaled copy: its
//    references use G and carry c in their own coefficient (a product only
//    where its sign stays).
// 5. A non-leaf node becomes a temporary when it is referenced twice or more
//    (counting outputs), and every function call (Func node) does; others
//    are inlined.
// New product and sum nodes are added to `dag` (never flattened, see
// raw_product and raw_sum). Every choice depends on node ids only: the same
// DAG gives the same program.
Program lower(Dag& dag, const std::vector<NodeId>& outputs);

}  // namespace tfgen

#include "emit/dag.hpp"

#include <cln/integer.h>
#include <cln/rational_io.h>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace tfgen {
namespace {

std::size_t mix(std::size_t h, std::size_t v) {
  return h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
}

std::size_t hash_of(const Node& n) {
  std::size_t h = static_cast<std::size_t>(n.kind);
  h = mix(h, cln::equal_hashcode(n.coef));
  h = mix(h, n.var);
  for (const auto& [id, c] : n.terms) h = mix(mix(h, id), cln::equal_hashcode(c));
  for (const auto& [id, e] : n.factors) h = mix(mix(h, id), static_cast<std::size_t>(e));
  if (n.kind == Kind::Func) h = mix(mix(h, static_cast<std::size_t>(n.fn)), n.arg);
  return h;
}

// An integer exponent as an int; huge ones are refused.
int exponent(const cln::cl_I& e) {
  if (cln::abs(e) > 1000000) throw std::domain_error("exponent too large in expression DAG");
  return cln::cl_I_to_int(e);
}

Rational rational_power(const Rational& base, int e) {
  if (e >= 0) return cln::expt(base, e);
  if (cln::zerop(base)) throw std::domain_error("division by zero in expression DAG");
  return cln::expt(base, e);
}

}  // namespace

const char* fn_name(Fn f) {
  switch (f) {
    case Fn::Sin: return "sin";
    case Fn::Cos: return "cos";
    case Fn::Exp: return "exp";
    case Fn::Log: return "log";
    case Fn::Tanh: return "tanh";
    case Fn::Sqrt: return "sqrt";
    case Fn::Pow: return "pow";
  }
  throw std::logic_error("unknown function");
}

// Sums with more terms than this stay one shared node when they appear
// inside another sum (α_i holds β_i, λ̇_n holds u): flattening them would
// copy their terms and lose the sharing. Measured on n = ρ = 3 and 4: 2 gives
// the fewest emitted operations (docs/benchmarks.md).
constexpr std::size_t kFlattenLimit = 2;

bool Dag::Equal::operator()(NodeId a, NodeId b) const {
  const Node& x = (*nodes)[a];
  const Node& y = (*nodes)[b];
  if (x.hash != y.hash || x.kind != y.kind || x.var != y.var) return false;
  if (x.fn != y.fn || x.arg != y.arg) return false;
  if (x.coef != y.coef) return false;
  if (x.terms.size() != y.terms.size() || x.factors.size() != y.factors.size()) return false;
  for (std::size_t i = 0; i < x.terms.size(); ++i)
    if (x.terms[i].first != y.terms[i].first || x.terms[i].second != y.terms[i].second)
      return false;
  return x.factors == y.factors;
}

Dag::Dag() : table_(1024, Hash{&nodes_}, Equal{&nodes_}) {
  zero_ = constant(0);
  one_ = constant(1);
}

NodeId Dag::intern(Node&& n) {
  n.hash = hash_of(n);
  nodes_.push_back(std::move(n));
  const auto id = static_cast<NodeId>(nodes_.size() - 1);
  auto [it, inserted] = table_.insert(id);
  if (!inserted) {
    nodes_.pop_back();
    return *it;
  }
  return id;
}

NodeId Dag::constant(const Rational& value) {
  Node n;
  n.kind = Kind::Const;
  n.coef = value;
  return intern(std::move(n));
}

NodeId Dag::var(std::uint32_t index) {
  Node n;
  n.kind = Kind::Var;
  n.var = index;
  n.deps = index < kMaxDiffVars ? (std::uint64_t{1} << index) : 0;
  return intern(std::move(n));
}

// Adds a·t to the accumulator, flattening sums and pulling coefficients out
// of products so that like terms meet under one key.
void Dag::absorb_term(std::vector<std::pair<NodeId, Rational>>& acc, Rational& constant,
                      NodeId t, const Rational& a) const {
  const Node& n = nodes_[t];
  switch (n.kind) {
    case Kind::Const:
      constant = constant + a * n.coef;
      return;
    case Kind::Add:
      if (n.terms.size() > kFlattenLimit) {  // keep big sums as shared nodes
        acc.emplace_back(t, a);
        return;
      }
      constant = constant + a * n.coef;
      for (const auto& [child, b] : n.terms) acc.emplace_back(child, a * b);
      return;
    case Kind::Mul:  // coefficient 1 here: sum() splits c·X before calling
    case Kind::Var:
    case Kind::Func:
      acc.emplace_back(t, a);
      return;
  }
}

NodeId Dag::sum(const std::vector<std::pair<NodeId, Rational>>& terms, const Rational& c0) {
  std::vector<std::pair<NodeId, Rational>> flat;
  Rational constant = c0;
  for (const auto& [t, a] : terms) {
    if (cln::zerop(a)) continue;
    const Node& n = nodes_[t];
    if (n.kind == Kind::Mul && n.coef != 1) {
      // Split c·X into (X, c); X is a sum only when the product is c·S¹.
      const Rational c = n.coef;
      if (n.factors.size() == 1 && n.factors[0].second == 1) {
        absorb_term(flat, constant, n.factors[0].first, a * c);
      } else {
        const NodeId rest = product(n.factors, 1);
        flat.emplace_back(rest, a * c);
      }
      continue;
    }
    absorb_term(flat, constant, t, a);
  }
  std::map<NodeId, Rational> acc;
  for (const auto& [t, a] : flat) {
    auto [it, inserted] = acc.emplace(t, a);
    if (!inserted) it->second = it->second + a;
  }
  Node n;
  n.kind = Kind::Add;
  n.coef = constant;
  for (const auto& [t, a] : acc) {
    if (cln::zerop(a)) continue;
    n.terms.emplace_back(t, a);
    n.deps |= nodes_[t].deps;
  }
  if (n.terms.empty()) return this->constant(constant);
  if (cln::zerop(constant) && n.terms.size() == 1) {
    const auto [t, a] = n.terms[0];
    return a == 1 ? t : scale(t, a);
  }
  return intern(std::move(n));
}

NodeId Dag::product(const std::vector<std::pair<NodeId, int>>& factors, const Rational& coef0) {
  Rational coef = coef0;
  std::map<NodeId, int> acc;
  for (const auto& [f, e] : factors) {
    if (e == 0) continue;
    const Node& n = nodes_[f];
    if (n.kind == Kind::Const) {
      coef = coef * rational_power(n.coef, e);
    } else if (n.kind == Kind::Mul) {
      coef = coef * rational_power(n.coef, e);
      for (const auto& [b, k] : n.factors) acc[b] += k * e;
    } else {
      acc[f] += e;
    }
  }
  if (cln::zerop(coef)) return zero_;
  Node n;
  n.kind = Kind::Mul;
  n.coef = coef;
  for (const auto& [b, e] : acc) {
    if (e == 0) continue;
    n.factors.emplace_back(b, e);
    n.deps |= nodes_[b].deps;
  }
  if (n.factors.empty()) return constant(coef);
  if (coef == 1 && n.factors.size() == 1 && n.factors[0].second == 1) return n.factors[0].first;
  return intern(std::move(n));
}

NodeId Dag::raw_product(NodeId a, NodeId b) {
  Node n;
  n.kind = Kind::Mul;
  n.coef = 1;
  n.factors = a < b ? std::vector<std::pair<NodeId, int>>{{a, 1}, {b, 1}}
                    : std::vector<std::pair<NodeId, int>>{{b, 1}, {a, 1}};
  n.deps = nodes_[a].deps | nodes_[b].deps;
  return intern(std::move(n));
}

NodeId Dag::raw_sum(NodeId a, NodeId b, const Rational& r) {
  if (a >= b) throw std::logic_error("raw_sum: terms in increasing id");
  Node n;
  n.kind = Kind::Add;
  n.coef = 0;
  n.terms = {{a, 1}, {b, r}};
  n.deps = nodes_[a].deps | nodes_[b].deps;
  return intern(std::move(n));
}

NodeId Dag::raw_sum(const std::vector<std::pair<NodeId, Rational>>& terms) {
  Node n;
  n.kind = Kind::Add;
  n.coef = 0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    if (i > 0 && terms[i - 1].first >= terms[i].first) throw std::logic_error("raw_sum: terms in increasing id");
    n.deps |= nodes_[terms[i].first].deps;
  }
  n.terms = terms;
  return intern(std::move(n));
}

NodeId Dag::scale(NodeId a, const Rational& c) {
  if (cln::zerop(c)) return zero_;
  if (c == 1) return a;
  const Node& n = nodes_[a];
  if (n.kind == Kind::Const) return constant(c * n.coef);
  return product({{a, 1}}, c);
}

NodeId Dag::func(Fn f, NodeId a) {
  if (f == Fn::Pow) throw std::invalid_argument("func: a power needs its exponent (rpow)");
  const Node& x = nodes_[a];
  if (x.kind == Kind::Const) {
    if (cln::zerop(x.coef) && (f == Fn::Sin || f == Fn::Sqrt)) return zero_;
    if (cln::zerop(x.coef) && (f == Fn::Cos || f == Fn::Exp)) return one_;
    if (x.coef == 1 && f == Fn::Log) return zero_;
    if (x.coef == 1 && f == Fn::Sqrt) return one_;
  }
  Node n;
  n.kind = Kind::Func;
  n.fn = f;
  n.arg = a;
  n.deps = x.deps;
  return intern(std::move(n));
}

NodeId Dag::rpow(NodeId a, const Rational& r) {
  if (cln::denominator(r) == 1) return pow(a, exponent(cln::numerator(r)));
  if (cln::denominator(r) == 2) return pow(func(Fn::Sqrt, a), exponent(cln::numerator(r)));
  const Node& x = nodes_[a];
  if (x.kind == Kind::Const && x.coef == 1) return one_;
  if (x.kind == Kind::Const && cln::zerop(x.coef)) {
    if (cln::minusp(r)) throw std::domain_error("division by zero in expression DAG");
    return zero_;
  }
  Node n;
  n.kind = Kind::Func;
  n.fn = Fn::Pow;
  n.coef = r;
  n.arg = a;
  n.deps = x.deps;
  return intern(std::move(n));
}

// f'(a) for the Func node f = fn(a).
NodeId Dag::outer_derivative(NodeId f) {
  const Node n = nodes_[f];  // copy: interning below may reallocate nodes_
  const NodeId a = n.arg;
  switch (n.fn) {
    case Fn::Sin: return func(Fn::Cos, a);
    case Fn::Cos: return scale(func(Fn::Sin, a), -1);
    case Fn::Exp: return f;
    case Fn::Log: return pow(a, -1);
    case Fn::Tanh: return sum({{pow(f, 2), -1}}, 1);             // 1 − tanh²
    case Fn::Sqrt: return product({{f, -1}}, Rational(1) / 2);   // 1 / (2 sqrt a)
    case Fn::Pow: return scale(rpow(a, n.coef - 1), n.coef);     // r a^(r−1)
  }
  throw std::logic_error("unknown function");
}

NodeId Dag::diff(NodeId f, std::uint32_t v) {
  if (v >= kMaxDiffVars) throw std::invalid_argument("variable cannot be differentiated against");
  if (!(nodes_[f].deps & (std::uint64_t{1} << v))) return zero_;
  const std::uint64_t key = (static_cast<std::uint64_t>(f) << 6) | v;
  if (auto it = diff_memo_.find(key); it != diff_memo_.end()) return it->second;

  NodeId result = zero_;
  const Node n = nodes_[f];  // copy: interning below may reallocate nodes_
  switch (n.kind) {
    case Kind::Const:
      result = zero_;
      break;
    case Kind::Var:
      if (n.var == v) {
        result = one_;
      } else {  // a function variable
        const auto it = partials_.find((static_cast<std::uint64_t>(n.var) << 6) | v);
        result = it != partials_.end() ? it->second : zero_;
      }
      break;
    case Kind::Add: {
      std::vector<std::pair<NodeId, Rational>> terms;
      for (const auto& [child, a] : n.terms) {
        const NodeId d = diff(child, v);
        if (!is_zero(d)) terms.emplace_back(d, a);
      }
      result = sum(terms);
      break;
    }
    case Kind::Mul: {
      // ∂(c Π b_i^e_i) = Σ_i c e_i b_i^(e_i − 1) ∂b_i Π_{j≠i} b_j^e_j
      std::vector<std::pair<NodeId, Rational>> terms;
      for (std::size_t i = 0; i < n.factors.size(); ++i) {
        const auto [b, e] = n.factors[i];
        const NodeId d = diff(b, v);
        if (is_zero(d)) continue;
        std::vector<std::pair<NodeId, int>> fs = n.factors;
        fs[i].second = e - 1;
        fs.emplace_back(d, 1);
        terms.emplace_back(product(fs, n.coef * e), 1);
      }
      result = sum(terms);
      break;
    }
    case Kind::Func: {  // ∂f(a) = f'(a) ∂a, built in this order (deterministic ids)
      const NodeId outer = outer_derivative(f);
      result = mul(outer, diff(n.arg, v));
      break;
    }
  }
  diff_memo_.emplace(key, result);
  return result;
}

void Dag::make_function_var(std::uint32_t index, std::uint64_t deps) {
  const NodeId id = var(index);
  nodes_[id].deps = deps | (std::uint64_t{1} << index);  // deps is not part of a node's identity
}

void Dag::set_partial(std::uint32_t index, std::uint32_t v, NodeId derivative) {
  partials_[(static_cast<std::uint64_t>(index) << 6) | v] = derivative;
}

std::vector<NodeId> Dag::reachable(const std::vector<NodeId>& roots) const {
  std::vector<char> seen(nodes_.size(), 0);
  std::vector<NodeId> stack(roots.begin(), roots.end());
  while (!stack.empty()) {
    const NodeId id = stack.back();
    stack.pop_back();
    if (seen[id]) continue;
    seen[id] = 1;
    for (const auto& t : nodes_[id].terms) stack.push_back(t.first);
    for (const auto& f : nodes_[id].factors) stack.push_back(f.first);
    if (nodes_[id].kind == Kind::Func) stack.push_back(nodes_[id].arg);
  }
  std::vector<NodeId> out;
  for (NodeId id = 0; id < nodes_.size(); ++id)
    if (seen[id]) out.push_back(id);
  return out;
}

}  // namespace tfgen

// Hash-consed expression DAG with exact rational coefficients.
//
// Every distinct expression is stored once; a node is created after its
// children, so node ids are a topological order that depends only on the
// order of construction (deterministic output). Derivatives are memoised per
// (node, variable): a recursive design differentiates its own results over
// and over (the tuning-functions recursion: α_{i-1} at every step), and
// without memoisation the work is exponential in the depth.
#pragma once

#include <cln/rational.h>

#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace tfgen {

using NodeId = std::uint32_t;
using Rational = cln::cl_RA;

enum class Kind : std::uint8_t { Const, Var, Add, Mul, Func };

// The elementary functions of a Func node; Pow is a^r for a rational r that
// is not an integer (integer powers are products).
enum class Fn : std::uint8_t { Sin, Cos, Exp, Log, Tanh, Sqrt, Pow };

// Its name in C: "sin", ..., "sqrt", "pow".
const char* fn_name(Fn f);

// Add:   coef + Σ terms[i].second · terms[i].first     (terms sorted by id)
// Mul:   coef · Π factors[i].first ^ factors[i].second  (factors sorted by id)
// Func:  fn(arg); for Fn::Pow, arg ^ coef
// Const: coef.   Var: variable `var`.
struct Node {
  Kind kind = Kind::Const;
  Rational coef = 0;
  std::vector<std::pair<NodeId, Rational>> terms;
  std::vector<std::pair<NodeId, int>> factors;
  Fn fn = Fn::Sin;
  NodeId arg = 0;
  std::uint32_t var = 0;
  std::uint64_t deps = 0;  // bit v set: depends on differentiable variable v
  std::size_t hash = 0;
};

class Dag {
 public:
  // Variables with index < kMaxDiffVars can be differentiated against;
  // others (parameters, Slots::kParamBase on) are constants with respect to time.
  static constexpr std::uint32_t kMaxDiffVars = 64;

  Dag();
  Dag(const Dag&) = delete;  // the intern table points into nodes_
  Dag& operator=(const Dag&) = delete;

  NodeId constant(const Rational& value);
  NodeId var(std::uint32_t index);
  NodeId sum(const std::vector<std::pair<NodeId, Rational>>& terms,
             const Rational& constant = 0);
  NodeId product(const std::vector<std::pair<NodeId, int>>& factors,
                 const Rational& coef = 1);

  // a·b as a product node whose factors are a and b themselves, without
  // flattening (a or b may be products). Only for lowering, after the design.
  NodeId raw_product(NodeId a, NodeId b);
  // a + r·b as a sum node of exactly these two terms, without flattening
  // (a or b may be sums). Only for lowering, after the design.
  NodeId raw_sum(NodeId a, NodeId b, const Rational& r);
  // Σ terms[i].second · terms[i].first as a sum node of exactly these terms
  // (distinct, in increasing id), without flattening. Only for lowering.
  NodeId raw_sum(const std::vector<std::pair<NodeId, Rational>>& terms);

  NodeId add(NodeId a, NodeId b) { return sum({{a, 1}, {b, 1}}); }
  NodeId sub(NodeId a, NodeId b) { return sum({{a, 1}, {b, -1}}); }
  NodeId mul(NodeId a, NodeId b) { return product({{a, 1}, {b, 1}}); }
  NodeId scale(NodeId a, const Rational& c);
  NodeId pow(NodeId a, int e) { return product({{a, e}}); }

  // f(a) for f in Sin ... Sqrt; sin 0 = 0, cos 0 = 1, exp 0 = 1, log 1 = 0,
  // sqrt 0 = 0, sqrt 1 = 1.
  NodeId func(Fn f, NodeId a);
  // a^r: a product for an integer r, sqrt(a)^(2r) for a half-integer r,
  // else a Pow node (0^r = 0 for r > 0, 1^r = 1).
  NodeId rpow(NodeId a, const Rational& r);

  // ∂f/∂(variable v), memoised.
  NodeId diff(NodeId f, std::uint32_t v);

  // A variable that stands for a function of other variables (e.g. σ(‖θ̂‖)
  // of the robust tuning-functions design): it depends on the variables in `deps` (a bit mask,
  // its own bit included) and ∂var/∂v is `partials[v]` (zero if absent).
  // Set before the variable is used in any expression.
  void make_function_var(std::uint32_t index, std::uint64_t deps);
  void set_partial(std::uint32_t index, std::uint32_t v, NodeId derivative);

  const Node& node(NodeId id) const { return nodes_[id]; }
  std::size_t size() const { return nodes_.size(); }
  NodeId zero() const { return zero_; }
  NodeId one() const { return one_; }
  bool is_zero(NodeId id) const { return id == zero_; }

  // All nodes reachable from `roots`, in increasing id (topological) order.
  std::vector<NodeId> reachable(const std::vector<NodeId>& roots) const;

 private:
  struct Hash {
    const std::vector<Node>* nodes;
    std::size_t operator()(NodeId id) const { return (*nodes)[id].hash; }
  };
  struct Equal {
    const std::vector<Node>* nodes;
    bool operator()(NodeId a, NodeId b) const;
  };

  NodeId intern(Node&& n);
  NodeId outer_derivative(NodeId f);  // f'(a) of a Func node f(a)
  void absorb_term(std::vector<std::pair<NodeId, Rational>>& acc,
                   Rational& constant, NodeId t, const Rational& a) const;

  std::vector<Node> nodes_;
  std::unordered_set<NodeId, Hash, Equal> table_;
  std::unordered_map<std::uint64_t, NodeId> diff_memo_;
  std::unordered_map<std::uint64_t, NodeId> partials_;  // (function var << 6 | v) → ∂
  NodeId zero_ = 0, one_ = 0;
};

// A thin value type so that a front end's design reads like the mathematics.
class Ex {
 public:
  Ex() = default;
  Ex(Dag* g, NodeId id) : g_(g), id_(id) {}
  NodeId id() const { return id_; }
  Dag* dag() const { return g_; }
  bool is_zero() const { return g_->is_zero(id_); }

  friend Ex operator+(const Ex& a, const Ex& b) { return {a.g_, a.g_->add(a.id_, b.id_)}; }
  friend Ex operator-(const Ex& a, const Ex& b) { return {a.g_, a.g_->sub(a.id_, b.id_)}; }
  friend Ex operator*(const Ex& a, const Ex& b) { return {a.g_, a.g_->mul(a.id_, b.id_)}; }
  friend Ex operator*(const Rational& c, const Ex& a) { return {a.g_, a.g_->scale(a.id_, c)}; }
  friend Ex operator-(const Ex& a) { return {a.g_, a.g_->scale(a.id_, -1)}; }
  Ex& operator+=(const Ex& b) { return *this = *this + b; }
  Ex& operator-=(const Ex& b) { return *this = *this - b; }
  Ex pow(int e) const { return {g_, g_->pow(id_, e)}; }
  Ex diff(std::uint32_t v) const { return {g_, g_->diff(id_, v)}; }

  friend Ex sin(const Ex& a) { return a.apply(Fn::Sin); }
  friend Ex cos(const Ex& a) { return a.apply(Fn::Cos); }
  friend Ex exp(const Ex& a) { return a.apply(Fn::Exp); }
  friend Ex log(const Ex& a) { return a.apply(Fn::Log); }
  friend Ex tanh(const Ex& a) { return a.apply(Fn::Tanh); }
  friend Ex sqrt(const Ex& a) { return a.apply(Fn::Sqrt); }
  friend Ex pow(const Ex& a, const Rational& r) { return {a.g_, a.g_->rpow(a.id_, r)}; }

 private:
  Ex apply(Fn f) const { return {g_, g_->func(f, id_)}; }

  Dag* g_ = nullptr;
  NodeId id_ = 0;
};

}  // namespace tfgen

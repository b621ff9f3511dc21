// The analyticity check of smooth.hpp: one bottom-up pass over the DAG of
// each expression at the point, exact where the values are rational.
#include "strict/smooth.hpp"

#include "emit/from_ginac.hpp"
#include "emit/numbers.hpp"
#include "emit/to_ginac.hpp"

#include <cln/float.h>
#include <cln/rational_io.h>
#include <cln/rational_ring.h>
#include <cln/real.h>
#include <fmt/format.h>

#include <sstream>

namespace tfgen::strict {
namespace {

using Value = cln::cl_R;  // an exact rational, or a CLN float of kDigits

constexpr int kDigits = 70;

// A float this small is 0 to the working precision (no cancellation in these
// expressions reaches it: their constants are small rationals).
bool is_zero(const Value& v) {
  if (cln::instanceof(v, cln::cl_RA_ring)) return cln::zerop(v);
  return cln::abs(v) < cln::cl_float(cln::expt(cln::cl_RA(10), -50), cln::float_format(kDigits));
}
bool positive(const Value& v) { return cln::plusp(v) && !is_zero(v); }

std::string text(const GiNaC::ex& e) {
  std::ostringstream s;
  s << e;
  return s.str();
}

std::string rational_text(const Rational& r) {
  std::ostringstream s;
  s << r;
  return s.str();
}

// Why an operation is not analytic at the point: the node and the reason.
enum class Why { DivisionByZero, ZeroOverZero, AtZero, Negative };
struct Singular {
  NodeId node;
  Why why;
};

class Evaluator {
 public:
  Evaluator(const Dag& g, const Point& at) : g_(g), at_(at) {}

  Value operator()(NodeId root) {
    const std::vector<NodeId> order = g_.reachable({root});
    v_.assign(order.empty() ? 0 : order.back() + 1, 0);
    for (NodeId id : order) v_[id] = node(id, g_.node(id));
    return v_[root];
  }

 private:
  Value node(NodeId id, const Node& n) const {
    switch (n.kind) {
      case Kind::Const: return n.coef;
      case Kind::Var: return at_.x.at(n.var);
      case Kind::Add: {
        Value s = n.coef;
        for (const auto& [c, a] : n.terms) s = s + a * v_[c];
        return s;
      }
      case Kind::Mul: return product(id, n);
      case Kind::Func: return function(id, n);
    }
    throw std::logic_error("unknown node kind");
  }

  // coef * prod b^e: a zero denominator is 1/0, or 0/0 when the rest vanishes too.
  Value product(NodeId id, const Node& n) const {
    Value num = n.coef, den = 1;
    NodeId zero_den = id;
    bool singular = false;
    for (const auto& [b, e] : n.factors) {
      const Value& x = v_[b];
      if (e > 0) num = num * cln::expt(x, e);
      else if (is_zero(x)) singular = true, zero_den = b;
      else den = den * cln::expt(x, -e);
    }
    if (singular) throw Singular{zero_den, is_zero(num) ? Why::ZeroOverZero : Why::DivisionByZero};
    return num / den;
  }

  Value function(NodeId id, const Node& n) const {
    const Value& a = v_[n.arg];
    const bool exact_zero = cln::instanceof(a, cln::cl_RA_ring) && cln::zerop(a);
    const cln::cl_F f = cln::cl_float(a, cln::float_format(kDigits));
    const auto domain = [&] {
      if (is_zero(a)) throw Singular{id, Why::AtZero};
      if (!positive(a)) throw Singular{id, Why::Negative};
    };
    switch (n.fn) {
      case Fn::Sin: return exact_zero ? Value(0) : Value(cln::sin(f));
      case Fn::Cos: return exact_zero ? Value(1) : Value(cln::cos(f));
      case Fn::Exp: return exact_zero ? Value(1) : Value(cln::exp(f));
      case Fn::Tanh: return exact_zero ? Value(0) : Value(cln::tanh(f));
      case Fn::Log: domain(); return a == 1 ? Value(0) : Value(cln::ln(f));
      case Fn::Sqrt: domain(); return cln::sqrt(f);
      case Fn::Pow: domain(); return cln::exp(cln::cl_float(n.coef, f) * cln::ln(f));
      default: break;
    }
    throw std::logic_error("unknown function");
  }

  const Dag& g_;
  const Point& at_;
  std::vector<Value> v_;
};

// "is not defined at x = 0 (log of 0: x1 = 0)" and the like.
std::string reason(const Dag& g, const Singular& s, const Problem& pr, const std::string& at) {
  ToGinac back(g, [&](std::uint32_t v) { return GiNaC::ex(pr.x.at(v)); });
  const Node& n = g.node(s.node);
  const std::string e = text(back(s.node));
  switch (s.why) {
    case Why::ZeroOverZero:
      return fmt::format("is undefined at {} as written (0/0: {} = 0 in a denominator; write it as a series or a "
                         "polynomial)", at, e);
    case Why::DivisionByZero: return fmt::format("is not defined at {} (division by zero: {} = 0)", at, e);
    default: break;
  }
  const std::string arg = text(back(n.arg));
  const std::string op = n.fn == Fn::Log ? "log" : n.fn == Fn::Sqrt ? "sqrt" : "^(" + rational_text(n.coef) + ")";
  if (s.why == Why::Negative) return fmt::format("is not defined at {} ({} of a negative number: {} < 0)", at, op, arg);
  if (n.fn == Fn::Log) return fmt::format("is not defined at {} (log of 0: {} = 0)", at, arg);
  return fmt::format("is not smooth at {} ({} at 0: {} = 0, not differentiable there)", at, op, arg);
}

// e's value at the point; InputError naming the key when it is not analytic there.
Value value_at(const Problem& pr, const Point& at, const GiNaC::ex& e, const std::string& key, const std::string& shown) {
  std::vector<std::pair<GiNaC::symbol, std::uint32_t>> vars;
  for (std::size_t i = 0; i < pr.n(); ++i) vars.emplace_back(pr.x[i], static_cast<std::uint32_t>(i));
  Dag g;
  const NodeId root = from_ginac(g, e, vars);
  try {
    return Evaluator(g, at)(root);
  } catch (const Singular& s) {
    throw InputError(fmt::format("{}: '{}' {}", key, shown, reason(g, s, pr, at.name)));
  } catch (const cln::floating_point_exception& e) {  // exp(10^10): beyond even CLN's float range
    const bool under = dynamic_cast<const cln::floating_point_underflow_exception*>(&e) != nullptr;
    throw InputError(fmt::format("{}: '{}' cannot be evaluated at {} (its value {} the floating-point range)", key,
                                 shown, at.name, under ? "underflows" : "overflows"));
  }
}

std::string shown(const nlohmann::ordered_json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

}  // namespace

Point origin(const Problem& pr) { return {std::vector<Rational>(pr.n(), 0), "x = 0"}; }

void check_smooth(const Problem& pr, const Point& at) {
  for (std::size_t i = 0; i < pr.n(); ++i) {
    value_at(pr, at, pr.f[i], fmt::format("f[{}]", i + 1), shown(pr.raw.at("f")[i]));
    for (std::size_t a = 0; a < pr.p(); ++a)
      value_at(pr, at, pr.phi[i][a], fmt::format("phi[{}][{}]", i + 1, a + 1), shown(pr.raw.at("phi")[i][a]));
  }
  if (is_zero(value_at(pr, at, pr.beta, "beta", shown(pr.raw.at("beta")))))
    throw InputError(fmt::format("beta: vanishes at {} (beta(x) must be nonzero everywhere: u = (alpha_n + yr[n]) / beta)",
                                 at.name));
}

}  // namespace tfgen::strict

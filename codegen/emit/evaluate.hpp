// Memoised bottom-up evaluation of DAG nodes in any arithmetic type T
// (double, exact rationals, CLN floats, dual numbers, polynomials).
// Traits needed: T from a Rational (coef), from a variable (leaf), T + T, T * T.
// Func nodes and negative exponents need the arithmetic's elementary
// functions, Elementary<T> unless given: double and float use std::sin etc.,
// CLN floats cln::sin etc.; others throw std::domain_error naming the function.
#pragma once

#include "emit/dag.hpp"

#include <cln/float.h>
#include <cln/real.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace tfgen {

[[noreturn]] inline void no_function(Fn f) {
  throw std::domain_error(std::string("evaluate: ") + fn_name(f) + " in an arithmetic without it");
}

// The elementary functions of an arithmetic T: apply(f, r, a) = f(a) (a^r for
// Fn::Pow) and inverse(a) = 1/a. This one has none.
template <class T>
struct Elementary {
  T apply(Fn f, const Rational&, const T&) const { no_function(f); }
  T inverse(const T&) const { throw std::domain_error("evaluate: negative exponent"); }
};

// Exact rationals divide, but have no functions.
template <>
struct Elementary<cln::cl_RA> {
  cln::cl_RA apply(Fn f, const Rational&, const cln::cl_RA&) const { no_function(f); }
  cln::cl_RA inverse(const cln::cl_RA& a) const {
    if (cln::zerop(a)) throw std::domain_error("evaluate: division by zero");
    return 1 / a;
  }
};

// IEEE doubles and floats: the <cmath> functions.
template <class T>
struct IeeeElementary {
  T apply(Fn f, const Rational& r, T a) const {
    switch (f) {
      case Fn::Sin: return std::sin(a);
      case Fn::Cos: return std::cos(a);
      case Fn::Exp: return std::exp(a);
      case Fn::Log: return std::log(a);
      case Fn::Tanh: return std::tanh(a);
      case Fn::Sqrt: return std::sqrt(a);
      case Fn::Pow: return std::pow(a, static_cast<T>(cln::double_approx(r)));
    }
    throw std::logic_error("unknown function");
  }
  T inverse(T a) const { return 1 / a; }
};
template <>
struct Elementary<double> : IeeeElementary<double> {};
template <>
struct Elementary<float> : IeeeElementary<float> {};

// CLN floats, at the precision of the argument; a^r = e^(r ln a). log, sqrt
// and a^r need a > 0 (a ≥ 0 for sqrt).
template <>
struct Elementary<cln::cl_F> {
  cln::cl_F apply(Fn f, const Rational& r, const cln::cl_F& a) const {
    const auto positive = [&](bool ok) {
      if (!ok) throw std::domain_error(std::string("evaluate: ") + fn_name(f) + " of a negative number");
    };
    switch (f) {
      case Fn::Sin: return cln::sin(a);
      case Fn::Cos: return cln::cos(a);
      case Fn::Exp: return cln::exp(a);
      case Fn::Log: positive(cln::plusp(a)); return cln::ln(a);
      case Fn::Tanh: return cln::tanh(a);
      case Fn::Sqrt: positive(!cln::minusp(a)); return cln::sqrt(a);
      case Fn::Pow: positive(cln::plusp(a)); return cln::exp(cln::cl_float(r, a) * cln::ln(a));
    }
    throw std::logic_error("unknown function");
  }
  cln::cl_F inverse(const cln::cl_F& a) const { return cln::recip(a); }
};

// CLN reals: the argument (exact or float) is made a float of `precision`.
template <>
struct Elementary<cln::cl_R> {
  cln::float_format_t precision = cln::default_float_format;
  cln::cl_R apply(Fn f, const Rational& r, const cln::cl_R& a) const {
    return Elementary<cln::cl_F>().apply(f, r, cln::cl_float(a, precision));
  }
  cln::cl_R inverse(const cln::cl_R& a) const {
    if (cln::zerop(a)) throw std::domain_error("evaluate: division by zero");
    return 1 / a;
  }
};

template <class T, class Leaf, class FromRational, class Functions = Elementary<T>>
std::vector<T> evaluate(const Dag& dag, const std::vector<NodeId>& roots, Leaf leaf,
                        FromRational from_rational, const Functions& functions = {}) {
  const std::vector<NodeId> order = dag.reachable(roots);
  std::vector<T> value(order.empty() ? 0 : order.back() + 1);
  for (NodeId id : order) {
    const Node& n = dag.node(id);
    switch (n.kind) {
      case Kind::Const:
        value[id] = from_rational(n.coef);
        break;
      case Kind::Var:
        value[id] = leaf(n.var);
        break;
      case Kind::Add: {
        T acc = from_rational(n.coef);
        for (const auto& [child, a] : n.terms) acc = acc + from_rational(a) * value[child];
        value[id] = acc;
        break;
      }
      case Kind::Mul: {
        T acc = from_rational(n.coef);
        for (const auto& [b, e] : n.factors) {
          const T x = e < 0 ? functions.inverse(value[b]) : value[b];
          for (int i = 0; i < std::abs(e); ++i) acc = acc * x;
        }
        value[id] = acc;
        break;
      }
      case Kind::Func:
        value[id] = functions.apply(n.fn, n.coef, value[n.arg]);
        break;
    }
  }
  std::vector<T> out;
  out.reserve(roots.size());
  for (NodeId r : roots) out.push_back(value[r]);
  return out;
}

}  // namespace tfgen

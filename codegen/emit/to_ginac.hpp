// Converts DAG nodes to GiNaC expressions (sharing preserved through a memo),
// for inspection and for tests that compare with formulas written by hand.
#pragma once

#include "emit/dag.hpp"

#include <ginac/ginac.h>

#include <functional>
#include <stdexcept>
#include <unordered_map>

namespace tfgen {

class ToGinac {
 public:
  // symbol(v) gives the GiNaC symbol of variable v.
  ToGinac(const Dag& dag, std::function<GiNaC::ex(std::uint32_t)> symbol)
      : dag_(dag), symbol_(std::move(symbol)) {}

  GiNaC::ex operator()(NodeId id) {
    if (auto it = memo_.find(id); it != memo_.end()) return it->second;
    const Node& n = dag_.node(id);
    GiNaC::ex e;
    switch (n.kind) {
      case Kind::Const: e = GiNaC::numeric(n.coef); break;
      case Kind::Var: e = symbol_(n.var); break;
      case Kind::Add:
        e = GiNaC::numeric(n.coef);
        for (const auto& [c, a] : n.terms) e += GiNaC::numeric(a) * (*this)(c);
        break;
      case Kind::Mul:
        e = GiNaC::numeric(n.coef);
        for (const auto& [b, k] : n.factors) e *= GiNaC::pow((*this)(b), k);
        break;
      case Kind::Func: e = apply(n.fn, n.coef, (*this)(n.arg)); break;
    }
    memo_.emplace(id, e);
    return e;
  }

 private:
  static GiNaC::ex apply(Fn f, const Rational& r, const GiNaC::ex& a) {
    switch (f) {
      case Fn::Sin: return GiNaC::sin(a);
      case Fn::Cos: return GiNaC::cos(a);
      case Fn::Exp: return GiNaC::exp(a);
      case Fn::Log: return GiNaC::log(a);
      case Fn::Tanh: return GiNaC::tanh(a);
      case Fn::Sqrt: return GiNaC::sqrt(a);
      case Fn::Pow: return GiNaC::pow(a, GiNaC::numeric(r));
    }
    throw std::logic_error("unknown function");
  }

  const Dag& dag_;
  std::function<GiNaC::ex(std::uint32_t)> symbol_;
  std::unordered_map<NodeId, GiNaC::ex> memo_;
};

}  // namespace tfgen

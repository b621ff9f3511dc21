#include "emit/from_ginac.hpp"

#include "emit/numbers.hpp"

#include <map>
#include <sstream>
#include <string>

namespace tfgen {
namespace {

std::string text(const GiNaC::ex& e) {
  std::ostringstream s;
  s << e;
  return s.str();
}

Rational rational(const GiNaC::ex& e) {
  const GiNaC::numeric& x = GiNaC::ex_to<GiNaC::numeric>(e);
  if (!x.is_rational()) throw InputError("from_ginac: " + text(e) + " is not an exact rational number");
  return The(cln::cl_RA)(x.to_cl_N());
}

class FromGinac {
 public:
  FromGinac(Dag& dag, const std::vector<std::pair<GiNaC::symbol, std::uint32_t>>& vars)
      : dag_(dag), vars_(vars) {}

  NodeId operator()(const GiNaC::ex& e) {
    if (auto it = memo_.find(e); it != memo_.end()) return it->second;
    const NodeId id = convert(e);
    memo_.emplace(e, id);
    return id;
  }

 private:
  NodeId convert(const GiNaC::ex& e) {
    using namespace GiNaC;
    if (is_a<symbol>(e)) return variable(e);
    if (is_a<numeric>(e)) return dag_.constant(rational(e));
    if (is_a<add>(e)) {
      std::vector<std::pair<NodeId, Rational>> terms;
      for (std::size_t i = 0; i < e.nops(); ++i) terms.emplace_back((*this)(e.op(i)), 1);
      return dag_.sum(terms);
    }
    if (is_a<mul>(e)) {
      std::vector<std::pair<NodeId, int>> factors;
      for (std::size_t i = 0; i < e.nops(); ++i) factors.emplace_back((*this)(e.op(i)), 1);
      return dag_.product(factors);
    }
    if (is_a<power>(e)) {
      if (!is_a<numeric>(e.op(1)))
        throw InputError("from_ginac: " + text(e) + " has an exponent that is not a number");
      const Rational r = rational(e.op(1));
      return dag_.rpow((*this)(e.op(0)), r);
    }
    if (is_a<function>(e)) return function_call(e);
    throw InputError("from_ginac: cannot convert " + text(e));
  }

  NodeId variable(const GiNaC::ex& e) const {
    for (const auto& [s, v] : vars_)
      if (s.is_equal(GiNaC::ex_to<GiNaC::symbol>(e))) return dag_.var(v);
    throw InputError("from_ginac: symbol " + text(e) + " is not a declared variable");
  }

  NodeId function_call(const GiNaC::ex& e) {
    using namespace GiNaC;
    const Fn f = is_the_function<sin_SERIAL>(e)    ? Fn::Sin
                 : is_the_function<cos_SERIAL>(e)  ? Fn::Cos
                 : is_the_function<exp_SERIAL>(e)  ? Fn::Exp
                 : is_the_function<log_SERIAL>(e)  ? Fn::Log
                 : is_the_function<tanh_SERIAL>(e) ? Fn::Tanh
                                                   : Fn::Pow;
    if (f == Fn::Pow)
      throw InputError("from_ginac: " + text(e) + ": unsupported function (sin, cos, exp, log, tanh, sqrt, powers)");
    return dag_.func(f, (*this)(e.op(0)));
  }

  Dag& dag_;
  const std::vector<std::pair<GiNaC::symbol, std::uint32_t>>& vars_;
  std::map<GiNaC::ex, NodeId, GiNaC::ex_is_less> memo_;  // looked up, never iterated
};

}  // namespace

NodeId from_ginac(Dag& dag, const GiNaC::ex& e,
                  const std::vector<std::pair<GiNaC::symbol, std::uint32_t>>& vars) {
  return FromGinac(dag, vars)(e);
}

}  // namespace tfgen

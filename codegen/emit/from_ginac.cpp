// GiNaC's own order of the terms of a sum varies from process to process,
// so the expression is rebuilt here in an order of its own: a rational
// function num/den, each expanded, its terms sorted by exponent vector, and
// den scaled so that its first term has coefficient 1. Same input, same DAG.
#include "emit/from_ginac.hpp"

#include "emit/numbers.hpp"

#include <algorithm>
#include <map>
#include <sstream>

namespace tfgen {

namespace {

using Vars = std::vector<std::pair<GiNaC::symbol, std::uint32_t>>;
using Exponents = std::vector<int>;

std::string text(const GiNaC::ex& x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

Rational rational(const GiNaC::ex& c, const GiNaC::ex& whole) {
  if (!GiNaC::is_a<GiNaC::numeric>(c) || !GiNaC::ex_to<GiNaC::numeric>(c).is_rational())
    throw InputError("not a rational function with rational coefficients: " + text(whole));
  return cln::the<cln::cl_RA>(GiNaC::ex_to<GiNaC::numeric>(c).to_cl_N());
}

// The terms of the expanded polynomial p, by exponent vector over vars.
std::map<Exponents, Rational> terms(const GiNaC::ex& p, const Vars& vars) {
  const GiNaC::ex e = GiNaC::expand(p);
  std::map<Exponents, Rational> out;
  const std::size_t n = GiNaC::is_a<GiNaC::add>(e) ? e.nops() : 1;
  for (std::size_t t = 0; t < n; ++t) {
    const GiNaC::ex term = GiNaC::is_a<GiNaC::add>(e) ? e.op(t) : e;
    Exponents k(vars.size());
    GiNaC::ex c = term;
    for (std::size_t v = 0; v < vars.size(); ++v) {
      k[v] = term.degree(vars[v].first);
      if (term.ldegree(vars[v].first) != k[v] || k[v] < 0) throw InputError("not a polynomial: " + text(p));
      c = c.coeff(vars[v].first, k[v]);
    }
    out[k] += rational(c, p);
  }
  for (auto it = out.begin(); it != out.end();) it = cln::zerop(it->second) ? out.erase(it) : std::next(it);
  return out;
}

NodeId polynomial(Dag& dag, const std::map<Exponents, Rational>& t, const Vars& vars, const Rational& scale) {
  std::vector<std::pair<NodeId, Rational>> sum;
  Rational constant = 0;
  for (const auto& [k, c] : t) {
    std::vector<std::pair<NodeId, int>> factors;
    for (std::size_t v = 0; v < k.size(); ++v)
      if (k[v]) factors.emplace_back(dag.var(vars[v].second), k[v]);
    if (factors.empty()) constant += c / scale;
    else sum.emplace_back(dag.product(factors), c / scale);
  }
  return dag.sum(sum, constant);
}

void check_symbols(const GiNaC::ex& e, const Vars& vars) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    if (std::none_of(vars.begin(), vars.end(), [&](const auto& v) { return v.first == e; }))
      throw InputError("undeclared symbol " + text(e));
    return;
  }
  if (GiNaC::is_a<GiNaC::function>(e)) throw InputError("not supported in generated code yet: " + text(e));
  for (std::size_t i = 0; i < e.nops(); ++i) check_symbols(e.op(i), vars);
}

}  // namespace

NodeId from_ginac(Dag& dag, const GiNaC::ex& e, const Vars& vars) {
  check_symbols(e, vars);
  const GiNaC::ex nd = GiNaC::numer_denom(GiNaC::normal(e));
  const auto num = terms(nd.op(0), vars), den = terms(nd.op(1), vars);
  if (den.empty()) throw InputError("division by zero: " + text(e));
  const Rational lead = den.begin()->second;  // den = 1 * (first term) + ...
  const NodeId n = polynomial(dag, num, vars, lead), d = polynomial(dag, den, vars, lead);
  return d == dag.one() ? n : dag.product({{n, 1}, {d, -1}});
}

}  // namespace tfgen

#include "emit/from_ginac.hpp"

#include "emit/numbers.hpp"

#include <sstream>

namespace tfgen {

NodeId from_ginac(Dag& dag, const GiNaC::ex& e, const std::vector<std::pair<GiNaC::symbol, std::uint32_t>>& vars) {
  auto text = [](const GiNaC::ex& x) {
    std::ostringstream s;
    s << x;
    return s.str();
  };
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    const GiNaC::numeric& q = GiNaC::ex_to<GiNaC::numeric>(e);
    if (!q.is_rational()) throw InputError("not a rational number: " + text(e));
    return dag.constant(cln::the<cln::cl_RA>(q.to_cl_N()));
  }
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    for (const auto& [s, v] : vars)
      if (s == e) return dag.var(v);
    throw InputError("undeclared symbol " + text(e));
  }
  if (GiNaC::is_a<GiNaC::add>(e)) {
    std::vector<std::pair<NodeId, Rational>> t;
    for (std::size_t i = 0; i < e.nops(); ++i) t.emplace_back(from_ginac(dag, e.op(i), vars), 1);
    return dag.sum(t);
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    std::vector<std::pair<NodeId, int>> f;
    for (std::size_t i = 0; i < e.nops(); ++i) f.emplace_back(from_ginac(dag, e.op(i), vars), 1);
    return dag.product(f);
  }
  if (GiNaC::is_a<GiNaC::power>(e) && e.op(1).info(GiNaC::info_flags::integer))
    return dag.pow(from_ginac(dag, e.op(0), vars), GiNaC::ex_to<GiNaC::numeric>(e.op(1)).to_int());
  throw InputError("not supported in generated code yet: " + text(e));
}

}  // namespace tfgen

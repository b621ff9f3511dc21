// The tuning-functions design's outputs as the DAG holds them, before any
// lowering, for the SymPy-CSE peer (bench/tf_peer.py, bench/tf.sh): the
// same expressions, so that SymPy's cse and tfgen's lowering start from the
// same mathematics. One node a line, children before parents, exact
// rationals:
//   <id> const <r>            <id> var in|par <slot> <name>
//   <id> add <c0> <child> <a> ...    (c0 + Σ a·child)
//   <id> mul <c> <base> <e> ...      (c · Π base^e)
//   <id> func <name> <arg> [<r>]     (name(arg), or pow(arg, r))
//   out <id> <name>                   (the outputs, in slot order)
// usage: tf_export N RHO [KNOWN]   (e.g. tf_export 3 3 a0=0)
#include "tf/design.hpp"
#include "tf/spec.hpp"

#include <cln/rational_io.h>

#include <iostream>
#include <sstream>
#include <string>

namespace {

std::string text(const tfgen::Rational& r) {
  std::ostringstream s;
  s << r;
  return s.str();
}

void print_node(const tfgen::Dag& g, const tfgen::Slots& slots, tfgen::NodeId id) {
  using tfgen::Kind;
  const tfgen::Node& n = g.node(id);
  std::cout << id;
  switch (n.kind) {
    case Kind::Const: std::cout << " const " << text(n.coef); break;
    case Kind::Var:
      if (slots.is_aux(n.var)) throw std::runtime_error("function variables are not exported");
      std::cout << " var " << (slots.is_input(n.var) ? "in " : "par ") << slots.slot(n.var) << ' ' << slots.name(n.var);
      break;
    case Kind::Add:
      std::cout << " add " << text(n.coef);
      for (const auto& [c, a] : n.terms) std::cout << ' ' << c << ' ' << text(a);
      break;
    case Kind::Mul:
      std::cout << " mul " << text(n.coef);
      for (const auto& [b, e] : n.factors) std::cout << ' ' << b << ' ' << e;
      break;
    case Kind::Func:
      std::cout << " func " << tfgen::fn_name(n.fn) << ' ' << n.arg;
      if (n.fn == tfgen::Fn::Pow) std::cout << ' ' << text(n.coef);
      break;
  }
  std::cout << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: tf_export N RHO [KNOWN]\n";
    return 2;
  }
  const tfgen::Spec spec =
      tfgen::make_spec(std::stoi(argv[1]), std::stoi(argv[2]), argc > 3 ? argv[3] : "", tfgen::DesignKind::Ideal, "");
  const auto d = tfgen::derive(spec);
  for (tfgen::NodeId id : d->dag->reachable(d->out)) print_node(*d->dag, d->layout, id);
  for (std::size_t k = 0; k < d->out.size(); ++k) std::cout << "out " << d->out[k] << ' ' << d->layout.out[k] << '\n';
}

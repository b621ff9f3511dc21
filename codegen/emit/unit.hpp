// The narrow interface of the emission core. A front end names the inputs,
// parameters and outputs of one eval(in, par, out), gives every output as a
// DAG node, and asks for a variant (C++ or C, double or float); it gets back
// the body of eval, lowered (CSE) and printed, with its operation counts,
// and the strings its own template needs (values()). The core knows nothing
// of what the expressions mean.
//
//   Unit unit;
//   const Ex x1 = unit.input("x[1]"), k1 = unit.parameter("k[1]");
//   unit.output("u", -(k1 * x1));
//   const Emitted e = emit(unit, {Lang::C, Scalar::Float});
//   const std::string text = render(my_template, values(unit.slots(), e));
//
// emit_jacobian() and values_jacobian() do the same for jacobian(in, par,
// jac), the derivatives of every output with respect to every input;
// emit(..., forward = true) and values_forward() for jacobian() by
// forward-mode differentiation of eval (templates/forward.hpp.in).
#pragma once

#include "emit/dag.hpp"
#include "emit/printer.hpp"
#include "emit/slots.hpp"

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace tfgen {

enum class Lang { Cpp, C };
enum class Scalar { Double, Float };

// An output variant: the language and the type of every slot.
struct Variant {
  Lang lang = Lang::Cpp;
  Scalar scalar = Scalar::Double;
};

// The scalar type, literal suffix and power function of a variant.
ScalarStyle scalar_style(const Variant& variant);

// The style of eval's body on dual numbers (C++, double): in, mid and out of
// type fwd::Dual, par double, locals auto, the library functions unqualified
// (the fwd namespace declares them for Dual and brings in std's).
ScalarStyle forward_style();

// Named slots and output expressions on a DAG of its own, built slot by slot.
class Unit {
 public:
  Unit() : dag_(std::make_unique<Dag>()) {}

  Ex input(const std::string& name);      // the next input slot, in[i]
  Ex parameter(const std::string& name);  // the next parameter slot, par[j]
  Ex constant(const Rational& value) { return {dag_.get(), dag_->constant(value)}; }
  void output(const std::string& name, const Ex& value);  // the next output slot, out[k]

  Dag& dag() { return *dag_; }
  const Slots& slots() const { return slots_; }
  const std::vector<NodeId>& outputs() const { return out_; }

 private:
  std::unique_ptr<Dag> dag_;
  Slots slots_;
  std::vector<NodeId> out_;
};

struct Emitted {
  PrintedBody body;                 // reads, temporaries, out[] (or jac[]) assignments, ops
  std::string scalar;               // the slot type, "double" or "float"
  std::size_t dag_nodes = 0;        // nodes in the whole DAG, after lowering
  std::size_t reachable_nodes = 0;  // nodes the outputs use, before lowering
  // emit_jacobian only: the (k, i) whose ∂out[k]/∂in[i] is not identically
  // zero in the DAG, row-major; exactly the jac[] entries the body assigns.
  std::vector<std::pair<std::size_t, std::size_t>> nonzeros;
  // emit(..., forward = true) only: eval's body printed in forward_style().
  PrintedBody forward;
};

// Lowers `outputs` (one node per slots.out, in slot order; adds sub-product
// nodes to `dag`) and prints them in `variant`; with `forward` (C++ in double
// only) the body again, from the same lowering, in forward_style()
// (Emitted::forward).
Emitted emit(Dag& dag, const Slots& slots, const std::vector<NodeId>& outputs, const Variant& variant,
             bool forward = false);
Emitted emit(Unit& unit, const Variant& variant);

// The Jacobian of the same outputs with respect to every input slot,
// J[k][i] = ∂out[k]/∂in[i] (parameters held fixed), by the DAG's memoised
// derivatives (they share nodes with the outputs), lowered and printed as
// eval is. The body assigns jac[k * N_IN + i] for the nonzero entries only:
// the caller zeroes jac first. Adds derivative and sub-product nodes to `dag`;
// call it after emit() (whose code it leaves unchanged).
Emitted emit_jacobian(Dag& dag, const Slots& slots, const std::vector<NodeId>& outputs, const Variant& variant);
Emitted emit_jacobian(Unit& unit, const Variant& variant);

// The template values every eval needs:
//   in_list, par_list, out_list     slot names, comma-separated
//   in_names, par_names, out_names  slot names, quoted and comma-separated
//   n_in, n_par, n_out              sizes of the three arrays
//   scalar, ops, temps              slot type, operation and temporary counts
//   reads, body, outs               the printed body of eval
//   parts                           a long body's part functions, before eval
//                                   (emit/parts.hpp; empty for a short one)
std::map<std::string, std::string> values(const Slots& slots, const Emitted& emitted);

// The template values of jacobian(in, par, jac), from emit_jacobian:
//   n_jac                              N_OUT · N_IN, the size of jac
//   jac_ops, jac_temps, jac_nonzeros   operation, temporary and nonzero counts
//   jac_reads, jac_body, jac_outs      the printed body of jacobian
//   jac_parts                          its part functions, before jacobian
std::map<std::string, std::string> values_jacobian(const Slots& slots, const Emitted& jacobian);

// The template values of jacobian(in, par, jac) by forward mode, from
// emit(..., forward = true) (templates/forward.hpp.in):
//   n_jac                              N_OUT · N_IN
//   fwd_ops                            eval's operation count (on duals)
//   fwd_reads, fwd_body, fwd_outs      eval's body in forward_style()
//   fwd_parts                          its part functions, before it
std::map<std::string, std::string> values_forward(const Slots& slots, const Emitted& emitted);

}  // namespace tfgen

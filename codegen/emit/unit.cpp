#include "emit/unit.hpp"

#include "emit/lower.hpp"

#include <stdexcept>

namespace tfgen {
namespace {

std::string join(const std::vector<std::string>& xs) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? ", " : "") + xs[i];
  return s;
}

std::string join_quoted(const std::vector<std::string>& xs) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? ", \"" : "\"") + xs[i] + "\"";
  return s;
}

// d out[k] / d in[i]: the comment of a Jacobian entry.
std::string partial_name(const Slots& slots, std::size_t k, std::size_t i) {
  return "d " + slots.out[k] + " / d " + slots.in[i];
}

}  // namespace

ScalarStyle scalar_style(const Variant& variant) {
  const bool f = variant.scalar == Scalar::Float;
  if (variant.lang == Lang::C) return f ? ScalarStyle::c_float() : ScalarStyle::c_double();
  return f ? ScalarStyle::cpp_float() : ScalarStyle::cpp_double();
}

ScalarStyle forward_style() {
  ScalarStyle s;
  s.type = "Dual", s.par_type = "double", s.local_type = "auto";
  s.pow = "pow", s.math_prefix = "";
  return s;
}

Ex Unit::input(const std::string& name) {
  if (slots_.in.size() >= Slots::kParamBase) throw std::logic_error("input " + name + ": too many inputs");
  slots_.in.push_back(name);
  return {dag_.get(), dag_->var(slots_.in_var(slots_.in.size() - 1))};
}

Ex Unit::parameter(const std::string& name) {
  slots_.par.push_back(name);
  return {dag_.get(), dag_->var(slots_.par_var(slots_.par.size() - 1))};
}

void Unit::output(const std::string& name, const Ex& value) {
  slots_.out.push_back(name);
  out_.push_back(value.id());
}

Emitted emit(Dag& dag, const Slots& slots, const std::vector<NodeId>& outputs, const Variant& variant, bool forward) {
  if (forward && (variant.lang != Lang::Cpp || variant.scalar != Scalar::Double))
    throw std::logic_error("emit: the forward-mode body is C++ in double");
  const Program program = lower(dag, outputs);  // adds sub-product nodes to the DAG
  Emitted e;
  e.body = print_body(program, slots, scalar_style(variant));
  if (forward) e.forward = print_body(program, slots, forward_style());
  e.scalar = scalar_style(variant).type;
  e.dag_nodes = dag.size();
  e.reachable_nodes = dag.reachable(outputs).size();  // the sub-products are not reachable
  return e;
}

Emitted emit(Unit& unit, const Variant& variant) {
  return emit(unit.dag(), unit.slots(), unit.outputs(), variant);
}

Emitted emit_jacobian(Dag& dag, const Slots& slots, const std::vector<NodeId>& outputs, const Variant& variant) {
  std::vector<NodeId> entries;
  std::vector<Target> targets;
  Emitted e;
  for (std::size_t k = 0; k < outputs.size(); ++k)
    for (std::size_t i = 0; i < slots.in.size(); ++i) {
      const NodeId d = dag.diff(outputs[k], slots.in_var(i));
      if (dag.is_zero(d)) continue;
      entries.push_back(d);
      targets.push_back({"jac[" + std::to_string(k * slots.in.size() + i) + "]", partial_name(slots, k, i)});
      e.nonzeros.emplace_back(k, i);
    }
  e.reachable_nodes = dag.reachable(entries).size();
  const Program program = lower(dag, entries);  // adds sub-product nodes to the DAG
  e.body = print_body(program, slots, scalar_style(variant), targets);
  e.scalar = scalar_style(variant).type;
  e.dag_nodes = dag.size();
  return e;
}

Emitted emit_jacobian(Unit& unit, const Variant& variant) {
  return emit_jacobian(unit.dag(), unit.slots(), unit.outputs(), variant);
}

std::map<std::string, std::string> values(const Slots& slots, const Emitted& e) {
  return {
      {"in_list", join(slots.in)},
      {"par_list", join(slots.par)},
      {"out_list", join(slots.out)},
      {"in_names", join_quoted(slots.in)},
      {"par_names", join_quoted(slots.par)},
      {"out_names", join_quoted(slots.out)},
      {"n_in", std::to_string(slots.in.size())},
      {"n_par", std::to_string(slots.par.size())},
      {"n_out", std::to_string(slots.out.size())},
      {"scalar", e.scalar},
      {"ops", std::to_string(e.body.ops.total())},
      {"temps", std::to_string(e.body.temp_count)},
      {"parts", e.body.parts},
      {"reads", e.body.reads},
      {"body", e.body.temps},
      {"outs", e.body.outs},
  };
}

std::map<std::string, std::string> values_jacobian(const Slots& slots, const Emitted& j) {
  return {
      {"n_jac", std::to_string(slots.out.size() * slots.in.size())},
      {"jac_ops", std::to_string(j.body.ops.total())},
      {"jac_temps", std::to_string(j.body.temp_count)},
      {"jac_nonzeros", std::to_string(j.nonzeros.size())},
      {"jac_parts", j.body.parts},
      {"jac_reads", j.body.reads},
      {"jac_body", j.body.temps},
      {"jac_outs", j.body.outs},
  };
}

std::map<std::string, std::string> values_forward(const Slots& slots, const Emitted& e) {
  return {
      {"n_jac", std::to_string(slots.out.size() * slots.in.size())},
      {"fwd_ops", std::to_string(e.forward.ops.total())},
      {"fwd_parts", e.forward.parts},
      {"fwd_reads", e.forward.reads},
      {"fwd_body", e.forward.temps},
      {"fwd_outs", e.forward.outs},
  };
}

}  // namespace tfgen

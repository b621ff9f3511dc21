#include "convex/emit.hpp"

#include "convex/poly.hpp"

#include "convex/templates.hpp"
#include "emit/manifest.hpp"
#include "emit/mex.hpp"
#include "emit/render.hpp"
#include "emit/unit.hpp"
#include "emit/write.hpp"
#include "version.hpp"

#include <fmt/format.h>

#include <optional>
#include <stdexcept>

namespace tfgen::convex {
namespace {

// A polynomial in the variables (index v: states 0.., parameters kParamBase..) as a DAG sum.
NodeId poly_node(Dag& dag, const GiNaC::ex& p, const std::vector<std::pair<GiNaC::symbol, std::uint32_t>>& vars) {
  std::vector<GiNaC::symbol> syms;
  for (const auto& [s, v] : vars) syms.push_back(s);
  std::vector<std::pair<NodeId, Rational>> terms;
  Rational constant = 0;
  for (const auto& [mono, c] : terms_of(p, syms)) {  // a fixed order of terms: deterministic node ids
    std::vector<std::pair<NodeId, int>> factors;
    for (std::size_t k = 0; k < mono.size(); ++k)
      if (mono[k]) factors.emplace_back(dag.var(vars[k].second), mono[k]);
    if (factors.empty()) constant += c;
    else terms.emplace_back(dag.product(factors), c);
  }
  return dag.sum(terms, constant);
}

std::string join(const std::vector<std::string>& xs, bool quoted) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? ", " : "") + (quoted ? "\"" + xs[i] + "\"" : xs[i]);
  return s;
}

// " --lang c" (or mex), " --scalar float" as the command line gave them (none for the defaults).
std::string variant_flags(const ControllerCode& c) {
  const Variant& v = c.variant;
  return std::string(c.mex ? " --lang mex" : v.lang == Lang::C ? " --lang c" : "") +
         (v.scalar == Scalar::Float ? " --scalar float" : "");
}

// jacobian() of the header (templates/jacobian.hpp.in, C: jacobian.h.in).
std::string jacobian_text(const ControllerCode& c, const Slots& S, const Emitted& j) {
  std::map<std::string, std::string> v = values_jacobian(S, j);
  v.insert({{"name", c.name}, {"scalar", j.scalar}});
  return render(convex_template_text(c.variant.lang == Lang::C ? "jacobian.h.in" : "jacobian.hpp.in"), v);
}

// PAR_NAMES of the C++ header: a null pointer when there are no parameters.
std::string par_names_cpp(const ControllerCode& c) {
  if (c.param_names.empty()) return "constexpr const char* const* PAR_NAMES = nullptr;  // no parameters";
  return fmt::format("constexpr const char* PAR_NAMES[N_PAR] = {{{}}};", join(c.param_names, true));
}

// The body of NAME_par_name(i) of the C header: C99 has no arrays of size 0.
std::string par_names_c(const ControllerCode& c) {
  if (c.param_names.empty()) return "  (void)i;\n  return 0; /* no parameters */";
  return fmt::format("  static const char* const names[{}_N_PAR] = {{{}}};\n"
                     "  return i >= 0 && i < {}_N_PAR ? names[i] : 0;",
                     c.name, join(c.param_names, true), c.name);
}

}  // namespace

EmittedFiles emit_controller(const ControllerCode& c) {
  Dag dag;
  std::vector<std::pair<GiNaC::symbol, std::uint32_t>> vars;
  for (std::size_t i = 0; i < c.states.size(); ++i) vars.emplace_back(c.states[i], static_cast<std::uint32_t>(i));
  for (std::size_t k = 0; k < c.params.size(); ++k)
    vars.emplace_back(c.params[k], Slots::kParamBase + static_cast<std::uint32_t>(k));
  std::vector<NodeId> outs;
  for (const auto& u : c.u) {  // u = c(x) / a(x)
    GiNaC::ex nd = GiNaC::numer_denom(GiNaC::normal(u));
    if (GiNaC::is_a<GiNaC::numeric>(nd.op(1))) nd = GiNaC::lst{GiNaC::expand(u), 1};  // a polynomial, as printed
    const NodeId num = poly_node(dag, nd.op(0), vars), den = poly_node(dag, nd.op(1), vars);
    outs.push_back(den == dag.one() ? num : dag.product({{num, 1}, {den, -1}}));
  }
  Slots S;  // the problem's names: states in, parameters par, inputs out
  S.in = c.state_names;
  S.par = c.param_names;
  S.out = c.input_names;
  const Emitted em = emit(dag, S, outs, c.variant);
  std::optional<Emitted> jac;  // after eval's: its code stays as without --jacobian
  if (c.jacobian) jac = emit_jacobian(dag, S, outs, c.variant);
  const bool in_c = c.variant.lang == Lang::C;
  std::map<std::string, std::string> v = values(S, em);
  if (S.par.empty()) v["par_list"] = "(none)";
  v["jacobian"] = jac ? jacobian_text(c, S, *jac) : "";
  const std::string command = c.command + variant_flags(c) + (c.jacobian ? " --jacobian" : "");
  v.insert({{"name", c.name}, {"kind", c.kind}, {"version", TFGEN_VERSION}, {"command", command},
            {"certified", c.certified}, {"law_note", c.kind == "lmi" ? " = K x" : " = c(x)/a(x)"},
            {"guard", include_guard(c.name, in_c ? "_H" : "_HPP")}, {"par_names_decl", par_names_cpp(c)},
            {"par_name_body", par_names_c(c)}});
  EmittedFiles f;
  f.files.emplace_back(c.name + (in_c ? ".h" : ".hpp"),
                       render(convex_template_text(in_c ? "convex.h.in" : "convex.hpp.in"), v));
  nlohmann::ordered_json m;
  m["name"] = c.name;
  m["generator"] = std::string("tfgen ") + TFGEN_VERSION;
  m["kind"] = c.kind;
  m["lang"] = c.mex ? "mex" : in_c ? "c" : "cpp";
  m["scalar"] = em.scalar;
  for (const auto& [k, val] : c.manifest.items()) m[k] = val;
  m["ops"] = em.body.ops.total();
  if (jac) m["jacobian"] = jacobian_json(S, *jac);
  f.files.emplace_back(c.name + ".json", m.dump(2) + "\n");
  if (c.mex)
    for (auto& file : mex_files({c.name, c.name + ".h", std::string("tfgen ") + TFGEN_VERSION, command}, S))
      f.files.push_back(std::move(file));
  return f;
}

void write_files(const std::string& dir, const EmittedFiles& f) {
  std::vector<OutputFile> files;
  for (const auto& [name, text] : f.files) files.push_back({name, text});
  write_atomically(dir, files);
}

}  // namespace tfgen::convex

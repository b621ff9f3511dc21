#include "tf/generate.hpp"

#include "emit/lower.hpp"
#include "emit/manifest.hpp"
#include "emit/mex.hpp"
#include "emit/render.hpp"
#include "emit/write.hpp"
#include "tf/step.hpp"
#include "tf/templates.hpp"
#include "version.hpp"

#include <cln/real.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdlib>
#include <optional>
#include <stdexcept>

namespace tfgen {
namespace {

std::string known_list(const Spec& spec, const std::string& sep) {
  std::string s;
  for (const auto& [i, text] : spec.known_text) s += (s.empty() ? "" : sep) + spec.theta_name(i) + "=" + text;
  return s;
}

std::string design_name(const Spec& spec) { return spec.design == DesignKind::Robust ? "robust" : "ideal"; }

// jacobian(in, par, jac) of the header: the core's Jacobian body in
// templates/jacobian.hpp.in (C: jacobian.h.in); the function variables of
// the robust design are computed before it, as in eval.
std::string render_jacobian(const Design& d, const OutputOptions& opt, const Emitted& j) {
  std::map<std::string, std::string> v = values_jacobian(d.layout, j);
  v["jac_reads"] += opt.lang == Lang::C ? d.aux_code_c : d.aux_code;
  v["name"] = d.spec.name;
  v["scalar"] = j.scalar;
  return render(template_text(opt.lang == Lang::C ? "jacobian.h.in" : "jacobian.hpp.in"), v);
}

// jacobian(in, par, jac) by forward mode: eval's body on duals in
// templates/forward.hpp.in (C++ in double, the ideal design: no function
// variables).
std::string render_forward(const Design& d, const Emitted& e) {
  return render(template_text("forward.hpp.in"), values_forward(d.layout, e));
}

// NAME.hpp (C: NAME.h): the core's eval body in the controller template, and
// jacobian() when there is `j` (--jacobian) or `forward` (by forward mode).
std::string render_header(const Design& d, const OutputOptions& opt, const Emitted& e, const Emitted* j, bool forward) {
  const Spec& spec = d.spec;
  const Layout& L = d.layout;
  const bool c = opt.lang == Lang::C;
  std::map<std::string, std::string> v = values(L, e);
  v["reads"] += c ? d.aux_code_c : d.aux_code;
  v["jacobian"] = forward ? render_forward(d, e) : j ? render_jacobian(d, opt, *j) : "";
  v.insert({
      {"name", spec.name},
      {"version", TFGEN_VERSION},
      {"design", design_name(spec)},
      {"n", std::to_string(L.n)},
      {"m", std::to_string(L.m)},
      {"rho", std::to_string(L.rho)},
      {"q", std::to_string(L.q)},
      {"known", spec.known.empty() ? "none" : known_list(spec, ", ")},
      {"command", canonical_command(spec, opt, false)},
      {"guard", include_guard(spec.name, c ? "_H" : "_HPP")},
  });
  return render(template_text(c ? "controller.h.in" : "controller.hpp.in"), v);
}

// The manifest's "jacobian" of a jacobian() by forward mode: every entry is
// assigned (no sparsity pattern), "ops" those of eval's body on duals.
nlohmann::ordered_json forward_json(const Slots& slots, const Emitted& e) {
  return {{"rows", slots.out}, {"cols", slots.in}, {"method", "forward mode"}, {"ops", e.forward.ops.total()}};
}

// NAME.json (spec section 7): the core's slots and statistics, and θ; the
// Jacobian's sparsity pattern when there is `j` (--jacobian), its method
// with `forward`.
std::string render_manifest(const Design& d, const Emitted& e, const Emitted* j, bool forward) {
  const Spec& spec = d.spec;
  const Layout& L = d.layout;
  using nlohmann::ordered_json;
  ordered_json theta = ordered_json::array();
  for (int i = 0; i < spec.theta_size(); ++i) {
    ordered_json t;
    t["name"] = spec.theta_name(i);
    const auto it = spec.known.find(i);
    t["known"] = it != spec.known.end();
    t["value"] = it != spec.known.end() ? ordered_json(cln::double_approx(it->second)) : ordered_json(nullptr);
    theta.push_back(t);
  }
  const auto dump = [](const ordered_json& j) { return j.dump(); };
  std::map<std::string, std::string> v = manifest_values(L, e);
  v.insert({
      {"name", dump(spec.name)},
      {"generator", dump(std::string("tfgen ") + TFGEN_VERSION)},
      {"n", std::to_string(L.n)},
      {"m", std::to_string(L.m)},
      {"rho", std::to_string(L.rho)},
      {"q", std::to_string(L.q)},
      {"design", dump(design_name(spec))},
      {"theta", dump(theta)},
      {"jacobian", forward ? ",\n  \"jacobian\": " + dump(forward_json(L, e))
                   : j     ? ",\n  \"jacobian\": " + dump(jacobian_json(L, *j))
                           : ""},
  });
  return render(template_text("manifest.json.in"), v);
}

}  // namespace

std::string canonical_command(const Spec& spec) {
  std::string cmd = fmt::format("tfgen --n {} --rho {}", spec.n, spec.rho());
  if (!spec.known.empty()) cmd += " --known " + known_list(spec, ",");
  if (spec.design == DesignKind::Robust) cmd += " --design robust";
  if (spec.name != spec.default_name()) cmd += " --name " + spec.name;
  return cmd;
}

std::string canonical_command(const Spec& spec, const OutputOptions& opt, bool with_step) {
  std::string cmd = canonical_command(spec);
  if (opt.mex) cmd += " --lang mex";
  else if (opt.lang == Lang::C) cmd += " --lang c";
  if (opt.scalar == Scalar::Float) cmd += " --scalar float";
  if (with_step && opt.step != StepMethod::None) cmd += opt.step == StepMethod::Euler ? " --step euler" : " --step rk4";
  if (with_step && opt.sampling) cmd += " --sampling-from " + opt.sampling->source;
  if (!with_step && opt.jacobian) cmd += opt.jacobian_mode == JacobianMode::Forward ? " --forward-jacobian" : " --jacobian";
  return cmd;
}

std::size_t forward_above_temps() {
  const char* v = std::getenv("TFGEN_FORWARD_ABOVE");
  return v && *v ? static_cast<std::size_t>(std::strtoull(v, nullptr, 10)) : kForwardAboveTemps;
}

Generated generate(const Spec& spec, const OutputOptions& opt) { return generate(*derive(spec), opt); }

Generated generate(const Design& d, const OutputOptions& opt) {
  const Spec& spec = d.spec;
  // The robust design's function variables are written in double
  // (Design::aux_code, aux_code_c); the float variant cannot print them yet.
  if (!d.aux_code.empty() && opt.scalar != Scalar::Double)
    throw SpecError("--scalar float is not available for --design robust yet");
  if (opt.mex && (opt.lang != Lang::C || opt.scalar != Scalar::Double))
    throw std::logic_error("--lang mex is the C variant in double");
  const bool c = opt.lang == Lang::C;
  // Forward mode needs C++ operators on duals and no function variables.
  const bool forward_possible = !c && opt.scalar == Scalar::Double && d.aux_code.empty();
  if (opt.jacobian && opt.jacobian_mode == JacobianMode::Forward && !forward_possible)
    throw SpecError("--forward-jacobian is available for the C++ double variant of the ideal design only "
                    "(--jacobian for the others)");
  const bool may_forward = opt.jacobian && opt.jacobian_mode != JacobianMode::Emitted && forward_possible;
  const Emitted e = emit(*d.dag, d.layout, d.out, opt, may_forward);  // adds sub-product nodes to the DAG
  // The Jacobian's method decided (Auto: by eval's size).
  const bool forward =
      may_forward && (opt.jacobian_mode == JacobianMode::Forward || e.body.temp_count > forward_above_temps());
  OutputOptions used = opt;
  used.jacobian_mode = forward ? JacobianMode::Forward : JacobianMode::Emitted;
  std::optional<Emitted> j;  // after eval's: its code stays as without --jacobian
  if (opt.jacobian && !forward) j = emit_jacobian(*d.dag, d.layout, d.out, opt);

  Generated g;
  g.header_file = spec.name + (c ? ".h" : ".hpp");
  g.manifest_file = spec.name + ".json";
  g.dag_nodes = e.dag_nodes;
  g.reachable_nodes = e.reachable_nodes;
  g.temps = e.body.temp_count;
  g.ops = e.body.ops;
  if (j) g.jacobian_ops = j->body.ops, g.jacobian_nonzeros = j->nonzeros.size();
  if (forward) g.jacobian_ops = e.forward.ops, g.jacobian_nonzeros = d.layout.in.size() * d.layout.out.size();
  g.forward_jacobian = forward;
  g.header = render_header(d, used, e, j ? &*j : nullptr, forward);
  if (opt.step != StepMethod::None) {
    g.step_file = spec.name + (c ? "_step.h" : "_step.hpp");
    g.step = render_step(d, opt);
  }
  g.manifest = render_manifest(d, e, j ? &*j : nullptr, forward);
  if (opt.mex)
    g.mex = mex_files({spec.name, g.header_file, std::string("tfgen ") + TFGEN_VERSION, canonical_command(spec, opt, false)},
                      d.layout);
  return g;
}

OpCount control_op_count(const Spec& spec) {
  const auto d = derive(spec);
  const std::size_t q = static_cast<std::size_t>(d->layout.q);
  const std::vector<NodeId> outs(d->out.begin(), d->out.begin() + static_cast<long>(q + 2));
  return print_body(lower(*d->dag, outs), d->layout, ScalarStyle::cpp_double()).ops;
}

void write_atomically(const std::string& dir, const Generated& g) {
  std::vector<OutputFile> files = {{g.header_file, g.header}, {g.manifest_file, g.manifest}};
  if (!g.step_file.empty()) files.push_back({g.step_file, g.step});
  for (const auto& [name, text] : g.mex) files.push_back({name, text});
  write_atomically(dir, files);
}

}  // namespace tfgen

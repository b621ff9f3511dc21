#include "strict/generate.hpp"

#include "emit/manifest.hpp"
#include "emit/mex.hpp"
#include "emit/render.hpp"
#include "strict/step.hpp"
#include "strict/templates.hpp"
#include "version.hpp"

#include <fmt/format.h>

#include <cctype>

namespace tfgen::strict {
namespace {

using nlohmann::ordered_json;

std::string text_of(const ordered_json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string join(const std::vector<std::string>& xs, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? sep : "") + xs[i];
  return s;
}

std::string jacobian_text(const Problem& pr, const Options& o, const Slots& S, const Emitted& j) {
  std::map<std::string, std::string> v = values_jacobian(S, j);
  v.insert({{"name", pr.name}, {"scalar", j.scalar}});
  return render(strict_template_text(o.variant.lang == Lang::C ? "jacobian.h.in" : "jacobian.hpp.in"), v);
}

std::string comment_lines(const Problem& pr, const std::string& prefix) {
  std::string s;
  for (const auto& l : plant_lines(pr)) s += prefix + l + "\n";
  return s;
}

std::string header(const Problem& pr, const Options& o, const Design& d, const Emitted& em,
                   const std::optional<Emitted>& jac) {
  const bool c = o.variant.lang == Lang::C;
  std::map<std::string, std::string> v = values(d.unit.slots(), em);
  v.insert({{"name", pr.name}, {"problem", pr.raw.value("name", pr.name)}, {"version", TFGEN_VERSION},
            {"command", o.command}, {"n", std::to_string(pr.n())}, {"p", std::to_string(pr.p())},
            {"states", join(pr.states, ", ")}, {"theta", join(pr.theta, ", ")},
            {"plant_lines", comment_lines(pr, "//   ")}, {"plant_lines_c", comment_lines(pr, " *   ")},
            {"damping_note", pr.damping ? ", nonlinear damping of Section 4.3" : ""},
            {"kappa_note", pr.damping ? ", kappa[i] >= 0" : ""},
            {"kappa_term", pr.damping ? " + kappa_i |w_i|^2" : ""},
            {"guard", include_guard(pr.name, c ? "_H" : "_HPP")},
            {"jacobian", jac ? jacobian_text(pr, o, d.unit.slots(), *jac) : ""}});
  return render(strict_template_text(c ? "strict.h.in" : "strict.hpp.in"), v);
}

ordered_json parsed(const std::map<std::string, std::string>& v, const std::string& key) {
  return ordered_json::parse(v.at(key));
}

std::string manifest(const Problem& pr, const Options& o, const Design& d, const Emitted& em,
                     const std::optional<Emitted>& jac) {
  const std::map<std::string, std::string> mv = manifest_values(d.unit.slots(), em);
  ordered_json m;
  m["name"] = pr.name;
  m["generator"] = std::string("tfgen ") + TFGEN_VERSION;
  m["design"] = "strict-feedback";
  m["n"] = pr.n();
  m["p"] = pr.p();
  m["states"] = pr.states;
  m["theta"] = pr.theta;
  m["problem"] = pr.raw;
  m["damping"] = pr.damping;
  m["lang"] = o.variant.lang == Lang::C ? "c" : "cpp";
  m["scalar"] = em.scalar;
  if (o.step) m["step"] = *o.step == StepMethod::Euler ? "euler" : "rk4";
  m["in"] = parsed(mv, "in");
  m["par"] = parsed(mv, "par");
  m["out"] = parsed(mv, "out");
  m["stats"] = parsed(mv, "stats");
  if (jac) m["jacobian"] = jacobian_json(d.unit.slots(), *jac);
  return m.dump(2) + "\n";
}

}  // namespace

std::vector<std::string> plant_lines(const Problem& pr) {
  const ordered_json& raw = pr.raw;
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < pr.n(); ++i) {
    std::vector<std::string> terms;
    if (i + 1 < pr.n()) terms.push_back(pr.states[i + 1]);
    else terms.push_back(text_of(raw.at("beta")) == "1" ? "u" : "(" + text_of(raw.at("beta")) + ") u");
    const std::string f = text_of(raw.at("f")[i]);
    if (f != "0") terms.push_back("(" + f + ")");
    for (std::size_t a = 0; a < pr.p(); ++a) {
      const std::string ph = text_of(raw.at("phi")[i][a]);
      if (ph != "0") terms.push_back((ph == "1" ? "" : "(" + ph + ") ") + pr.theta[a]);
    }
    lines.push_back(pr.states[i] + "' = " + join(terms, " + "));
  }
  return lines;
}

Generated generate(const Problem& pr, const Options& o) {
  Design d = design(pr);
  const Emitted em = emit(d.unit, o.variant);
  std::optional<Emitted> jac;  // after eval's: its code stays as without --jacobian
  if (o.jacobian) jac = emit_jacobian(d.unit, o.variant);
  const bool c = o.variant.lang == Lang::C;
  Generated g;
  g.files.emplace_back(pr.name + (c ? ".h" : ".hpp"), header(pr, o, d, em, jac));
  if (o.step) g.files.emplace_back(pr.name + (c ? "_step.h" : "_step.hpp"), render_step(pr, o));
  g.files.emplace_back(pr.name + ".json", manifest(pr, o, d, em, jac));
  if (o.mex)  // the MATLAB/Octave gateway around NAME.h (emit/mex.hpp, docs/matlab.md)
    for (auto& f : mex_files({pr.name, pr.name + ".h", std::string("tfgen ") + TFGEN_VERSION, o.command}, d.unit.slots()))
      g.files.push_back(std::move(f));
  g.ops = em.body.ops;
  g.temps = em.body.temp_count;
  g.dag_nodes = em.reachable_nodes;
  g.header_bytes = g.files.front().second.size();
  return g;
}

}  // namespace tfgen::strict

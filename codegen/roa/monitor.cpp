#include "roa/monitor.hpp"

#include "emit/mex.hpp"
#include "emit/render.hpp"
#include "emit/unit.hpp"
#include "roa/templates.hpp"
#include "version.hpp"

#include <cln/real.h>
#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace tfgen::roa {
namespace {

// V as a DAG sum over the input slots.
NodeId v_node(Dag& dag, const ClosedLoop& cl, const GiNaC::ex& V) {
  std::vector<std::pair<NodeId, Rational>> terms;
  Rational constant = 0;
  for (const auto& [mono, c] : convex::terms_of(V, cl.x())) {
    std::vector<std::pair<NodeId, int>> factors;
    for (std::size_t k = 0; k < mono.size(); ++k)
      if (mono[k]) factors.emplace_back(dag.var(static_cast<std::uint32_t>(k)), mono[k]);
    if (factors.empty()) constant += c;
    else terms.emplace_back(dag.product(factors), c);
  }
  return dag.sum(terms, constant);
}

// The largest number of the scalar type that is <= gamma, printed so that it round-trips.
std::string gamma_literal(const Rational& g, Scalar s) {
  if (s == Scalar::Float) {
    float f = static_cast<float>(cln::double_approx(g));
    while (convex::exact(static_cast<double>(f)) > g) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return fmt::format("{:.9g}f", f);
  }
  double d = cln::double_approx(g);
  while (convex::exact(d) > g) d = std::nextafter(d, -std::numeric_limits<double>::infinity());
  return fmt::format("{:.17g}", d);
}

std::string quoted(const std::vector<std::string>& xs) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? ", \"" : "\"") + xs[i] + "\"";
  return s;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> monitor_files(const ClosedLoop& cl, const RoaCertificate& c,
                                                               const std::string& command,
                                                               const convex::VariantArgs& va) {
  Variant variant;
  variant.lang = va.lang == "cpp" ? Lang::Cpp : Lang::C;
  variant.scalar = va.scalar == "float" ? Scalar::Float : Scalar::Double;
  const std::string name = cl.pr.name + "_roa";
  Dag dag;
  Slots S;
  S.in = cl.pr.states;
  S.out = {"V"};
  const std::vector<NodeId> outs{v_node(dag, cl, c.V)};
  const Emitted em = emit(dag, S, outs, variant);
  std::map<std::string, std::string> v = values(S, em);
  const bool in_c = variant.lang == Lang::C;
  const std::string V_text = convex::poly_string(convex::terms_of(c.V, cl.xp()), cl.names());
  v.insert({{"name", name}, {"version", TFGEN_VERSION}, {"command", command}, {"V", V_text},
            {"gamma", convex::rat_str(c.gamma)}, {"gamma_literal", gamma_literal(c.gamma, variant.scalar)},
            {"certificate", cl.pr.name + ".roa.json"}, {"guard", include_guard(name, in_c ? "_H" : "_HPP")},
            {"in_names", quoted(S.in)}});
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back(name + (in_c ? ".h" : ".hpp"), render(roa_template_text(in_c ? "roa.h.in" : "roa.hpp.in"), v));
  nlohmann::ordered_json m;
  m["name"] = name;
  m["generator"] = std::string("tfgen ") + TFGEN_VERSION;
  m["kind"] = "roa_monitor";
  m["lang"] = va.mex() ? "mex" : in_c ? "c" : "cpp";
  m["scalar"] = em.scalar;
  m["states"] = cl.pr.states;
  m["V"] = V_text;
  m["gamma"] = convex::rat_str(c.gamma);
  m["certificate"] = cl.pr.name + ".roa.json";
  m["ops"] = em.body.ops.total();
  files.emplace_back(name + ".json", m.dump(2) + "\n");
  if (va.mex())
    for (auto& f : mex_files({name, name + ".h", std::string("tfgen ") + TFGEN_VERSION, command}, S)) files.push_back(std::move(f));
  return files;
}

}  // namespace tfgen::roa

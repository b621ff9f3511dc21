#include "convex/plant.hpp"

#include "convex/lmi.hpp"
#include "convex/sos.hpp"
#include "convex/templates.hpp"
#include "emit/from_ginac.hpp"
#include "emit/numbers.hpp"
#include "emit/render.hpp"
#include "emit/unit.hpp"
#include "version.hpp"

#include <cln/dfloat.h>
#include <cln/rational.h>
#include <cln/real.h>
#include <fmt/format.h>

namespace tfgen::convex {
namespace {

using nlohmann::json;

// The controller's manifest must be one of this problem's (same states and inputs).
void check_belongs(const Problem& pr, const json& man) {
  const std::string kind = man.value("kind", std::string());
  if (kind != "density" && kind != "lmi")
    throw InputError(fmt::format("--controller: manifest of kind '{}', not a convex-synthesis controller (lmi or density)", kind));
  const json& p = man.at("problem");
  const auto states = p.at("states").get<std::vector<std::string>>();
  const auto inputs = p.value("inputs", std::vector<std::string>{});
  if (states != pr.states || inputs != pr.inputs)
    throw InputError(fmt::format("--controller: {} has states ({}) and inputs ({}); problem {} has ({}) and ({})",
                                 man.value("name", std::string("?")), fmt::join(states, ", "), fmt::join(inputs, ", "),
                                 pr.name, fmt::join(pr.states, ", "), fmt::join(pr.inputs, ", ")));
}

GiNaC::symtab table_of(const Problem& pr) {
  GiNaC::symtab t;
  for (std::size_t i = 0; i < pr.n(); ++i) t[pr.states[i]] = pr.x[i];
  for (std::size_t k = 0; k < pr.q(); ++k) t[pr.parameters[k].name] = pr.p[k];
  return t;
}

// F = f a + g c of spec 3.2 (f, g the numerators of (6.3.6)), for G of (6.18)/(6.31).
std::vector<GiNaC::ex> field_F(const Problem& pr, const GiNaC::ex& a, const std::vector<GiNaC::ex>& c) {
  std::vector<GiNaC::ex> F(pr.n());
  for (std::size_t i = 0; i < pr.n(); ++i) {
    F[i] = pr.f[i] * a;
    for (std::size_t k = 0; k < pr.m(); ++k) F[i] += pr.g[i][k] * c[k];
  }
  return F;
}

// G of the density controller in `man` (controller.a, controller.c, exact).
GiNaC::ex density_G(const Problem& pr, const json& man) {
  if (!pr.density) throw InputError("--controller is a density controller; the problem file has no \"density\" (b, alpha)");
  const GiNaC::symtab t = table_of(pr);
  const json& ctl = man.at("controller");
  const GiNaC::ex a = parse_expr(ctl.at("a").get<std::string>(), t, "--controller manifest: controller.a");
  std::vector<GiNaC::ex> c;
  for (const auto& ck : ctl.at("c")) c.push_back(parse_expr(ck.get<std::string>(), t, "--controller manifest: controller.c"));
  if (c.size() != pr.m()) throw InputError("--controller manifest: controller.c has the wrong number of inputs");
  return density_G_of(pr, field_F(pr, a, c));
}

// P of the LMI controller in `man` (lyapunov.P), each double exactly as a rational.
std::vector<std::vector<GiNaC::ex>> lyapunov_P(const Problem& pr, const json& man) {
  const json& P = man.at("lyapunov").at("P");
  if (P.size() != pr.n()) throw InputError("--controller manifest: lyapunov.P is not n x n");
  std::vector<std::vector<GiNaC::ex>> out(pr.n());
  for (std::size_t i = 0; i < pr.n(); ++i)
    for (const auto& v : P[i]) out[i].push_back(GiNaC::numeric(cln::rational(cln::cl_DF(v.get<double>()))));
  return out;
}

}  // namespace

Problem linearised(const Problem& pr) {
  const Linear lin = linearize(pr);
  Problem out = pr;
  out.name = pr.name + "_linear";
  out.h = 1;
  for (std::size_t i = 0; i < pr.n(); ++i) {
    out.f[i] = 0;
    for (std::size_t j = 0; j < pr.n(); ++j) out.f[i] += GiNaC::numeric(lin.A[i][j]) * pr.x[j];
    for (std::size_t k = 0; k < pr.m(); ++k) out.g[i][k] = GiNaC::numeric(lin.B[i][k]);
  }
  return out;
}

PlantCode plant_code(const Problem& pr, const json& controller) {
  PlantCode pc;
  pc.name = pr.name + "_plant";
  if (!controller.is_null()) check_belongs(pr, controller);
  else if (pr.m() > 0) throw InputError(fmt::format("problem {} has inputs ({}): give --controller", pr.name, fmt::join(pr.inputs, ", ")));

  Unit unit;
  std::vector<std::pair<GiNaC::symbol, std::uint32_t>> vars;
  std::vector<GiNaC::symbol> u;
  for (std::size_t i = 0; i < pr.n(); ++i) unit.input(pr.states[i]), vars.emplace_back(pr.x[i], static_cast<std::uint32_t>(i));
  for (std::size_t k = 0; k < pr.m(); ++k) {
    unit.input(pr.inputs[k]);
    u.emplace_back(pr.inputs[k]);
    vars.emplace_back(u.back(), static_cast<std::uint32_t>(pr.n() + k));
  }
  for (std::size_t j = 0; j < pr.q(); ++j)
    unit.parameter(pr.parameters[j].name), vars.emplace_back(pr.p[j], Slots::kParamBase + static_cast<std::uint32_t>(j));
  auto node = [&](const GiNaC::ex& e) { return Ex(&unit.dag(), from_ginac(unit.dag(), e, vars)); };

  std::vector<GiNaC::ex> xdot(pr.n());  // (7.4), (6.3.6)
  for (std::size_t i = 0; i < pr.n(); ++i) {
    GiNaC::ex num = pr.f[i];
    for (std::size_t k = 0; k < pr.m(); ++k) num += pr.g[i][k] * u[k];
    xdot[i] = num / pr.h;
    pc.outputs.push_back(pr.states[i] + "_dot");
    unit.output(pc.outputs.back(), node(xdot[i]));
  }
  const std::string kind = controller.is_null() ? "" : controller.value("kind", std::string());
  std::string note = "no certificate";
  if (kind == "density" || (kind.empty() && pr.density)) {  // (6.18)/(6.31); a given density: G of rho f
    pc.certificate = Certificate::Density;
    const GiNaC::ex G = kind.empty() ? density_G_of(pr, field_F(pr, pr.density->a.value_or(1), {})) : density_G(pr, controller);
    pc.outputs.push_back("G");
    unit.output("G", node(G));
    note = "G of (6.18)/(6.31), > 0 away from 0 where certified";
  } else if (kind == "lmi") {  // V = x'Px, V' = 2 x'P x' along the true (nonlinear) plant
    pc.certificate = Certificate::Lmi;
    const auto P = lyapunov_P(pr, controller);
    GiNaC::ex V = 0, Vdot = 0;
    for (std::size_t i = 0; i < pr.n(); ++i)
      for (std::size_t j = 0; j < pr.n(); ++j) V += pr.x[i] * P[i][j] * pr.x[j], Vdot += 2 * pr.x[i] * P[i][j] * xdot[j];
    pc.outputs.insert(pc.outputs.end(), {"V", "Vdot"});
    unit.output("V", node(V));
    unit.output("Vdot", node(Vdot));
    note = "V = x'Px of the LMI and dV/dt on this plant";
  }
  const Emitted em = emit(unit, Variant{});
  std::map<std::string, std::string> v = values(unit.slots(), em);
  if (pr.q() == 0) v["par_list"] = "(none)";
  v.insert({{"name", pc.name}, {"problem", pr.name}, {"version", TFGEN_VERSION},
            {"controller", controller.is_null() ? std::string("(none)") : controller.value("name", std::string("?"))},
            {"certificate", note}, {"guard", include_guard(pc.name, "_HPP")},
            {"par_names_decl", pr.q() == 0 ? "constexpr const char* const* PAR_NAMES = nullptr;  // no parameters"
                                           : "constexpr const char* PAR_NAMES[N_PAR] = {" + v["par_names"] + "};"}});
  pc.header = render(convex_template_text("plant.hpp.in"), v);
  return pc;
}

}  // namespace tfgen::convex

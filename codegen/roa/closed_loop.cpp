#include "roa/closed_loop.hpp"

#include "convex/ldl.hpp"
#include "emit/numbers.hpp"
#include "emit/problem_file.hpp"

#include <Eigen/Dense>
#include <cln/real.h>
#include <fmt/format.h>

#include <filesystem>
#include <sstream>

namespace tfgen::roa {
namespace {

Rational rat_of(const GiNaC::ex& e) { return cln::the<cln::cl_RA>(GiNaC::ex_to<GiNaC::numeric>(GiNaC::normal(e)).to_cl_N()); }

std::string trim(std::string s) {
  s.erase(0, s.find_first_not_of(' '));
  s.erase(s.find_last_not_of(' ') + 1);
  return s;
}

GiNaC::symtab table_of(const convex::Problem& pr) {
  GiNaC::symtab t;
  for (std::size_t i = 0; i < pr.n(); ++i) t[pr.states[i]] = pr.x[i];
  for (std::size_t k = 0; k < pr.q(); ++k) t[pr.parameters[k].name] = pr.p[k];
  return t;
}

// --u "u=EXPR;u2=EXPR": every input exactly once.
std::vector<GiNaC::ex> parse_u(const convex::Problem& pr, const std::string& text) {
  std::vector<GiNaC::ex> u(pr.m());
  std::vector<bool> seen(pr.m(), false);
  std::stringstream ss(text);
  for (std::string part; std::getline(ss, part, ';');) {
    const std::size_t eq = part.find('=');
    const std::string lhs = trim(eq == std::string::npos ? "" : part.substr(0, eq));
    std::size_t k = 0;
    while (k < pr.m() && pr.inputs[k] != lhs) ++k;
    if (k == pr.m()) throw InputError("--u: '" + trim(part) + "' must be INPUT=EXPR with INPUT one of the problem's inputs");
    if (seen[k]) throw InputError("--u: input '" + lhs + "' is given twice");
    seen[k] = true;
    u[k] = convex::parse_expr(part.substr(eq + 1), table_of(pr), "--u");
  }
  for (std::size_t k = 0; k < pr.m(); ++k)
    if (!seen[k]) throw InputError("--u: input '" + pr.inputs[k] + "' is missing (give \"" + pr.inputs[k] + "=EXPR\")");
  return u;
}

std::string manifest_of(const std::string& header) {
  return std::filesystem::path(header).replace_extension(".json").string();
}

// u from a tfgen lmi|sos manifest: K_exact (u = K x) or c (u = c/a, a = 1).
std::vector<GiNaC::ex> controller_u(const convex::Problem& pr, const std::string& header, std::string& kind) {
  const std::string path = manifest_of(header);
  const nlohmann::ordered_json m = read_json_file(path);
  const auto key = [&](const std::string& k) { return "--controller: " + path + ": " + k; };
  try {
    kind = m.at("kind").get<std::string>();
    // Another model of the same plant (pendulum_poly for pendulum) may take its controller:
    // the states and inputs must be the same, in the same order.
    const auto& of = m.at("problem");
    if (of.at("states") != nlohmann::ordered_json(pr.states) || of.value("inputs", nlohmann::ordered_json::array()) != nlohmann::ordered_json(pr.inputs))
      throw InputError(key("problem") + ": the controller's states or inputs are not those of problem '" + pr.name + "'");
    std::vector<GiNaC::ex> u(pr.m(), 0);
    if (kind == "lmi") {
      const auto& K = m.at("controller").at("K_exact");
      if (K.size() != pr.m()) throw InputError(key("controller.K_exact") + ": must have one row per input");
      for (std::size_t k = 0; k < pr.m(); ++k)
        for (std::size_t i = 0; i < pr.n(); ++i)
          u[k] += GiNaC::numeric(parse_rational(K.at(k).at(i).get<std::string>())) * pr.x[i];
    } else if (kind == "density") {
      const auto& c = m.at("controller").at("c");
      if (m.at("controller").at("a") != "1") throw InputError(key("controller.a") + ": only a = 1 is read");
      if (c.size() != pr.m()) throw InputError(key("controller.c") + ": must have one entry per input");
      for (std::size_t k = 0; k < pr.m(); ++k) u[k] = convex::parse_expr(c.at(k).get<std::string>(), table_of(pr), key("controller.c"));
    } else {
      throw InputError(key("kind") + ": '" + kind + "' is not a tfgen lmi|sos controller");
    }
    return u;
  } catch (const nlohmann::json::exception&) {
    throw InputError(key("controller") + ": not a tfgen lmi|sos manifest (a key is missing or has the wrong type)");
  }
}

// SOS needs polynomials (spec section 1): refuse anything else in one line.
void require_polynomial(const convex::Problem& pr, const std::vector<GiNaC::ex>& F) {
  for (std::size_t i = 0; i < F.size(); ++i)
    if (!convex::is_rational_polynomial(F[i], pr.xp()))
      throw InputError(fmt::format("f[{}]: the closed loop '{}' is not a polynomial in the states and parameters: "
                                   "a sum-of-squares certificate cannot certify it (sin, cos, ... need a different method)",
                                   i, pr.f_text[i]));
}

}  // namespace

std::vector<GiNaC::ex> closed_loop_F(const convex::Problem& pr, const std::vector<GiNaC::ex>& u) {
  std::vector<GiNaC::ex> F;
  for (std::size_t i = 0; i < pr.n(); ++i) {
    GiNaC::ex e = pr.f[i];
    for (std::size_t k = 0; k < pr.m(); ++k) e += pr.g[i][k] * u[k];
    F.push_back(GiNaC::expand(e));
  }
  return F;
}

ClosedLoop closed_loop(const convex::Problem& pr, const std::string& u_text, const std::string& controller) {
  ClosedLoop cl{pr, {}, {}, "the system (no inputs)"};
  if (!u_text.empty() && !controller.empty()) throw InputError("--u and --controller: give one (both define u)");
  if (pr.m() == 0 && (!u_text.empty() || !controller.empty()))
    throw InputError(std::string(u_text.empty() ? "--controller" : "--u") + ": the problem has no inputs");
  if (pr.m() > 0 && u_text.empty() && controller.empty())
    throw InputError("inputs: the problem has inputs: give the controller (--controller HEADER or --u \"" + pr.inputs[0] + "=EXPR\")");
  if (!u_text.empty()) cl.u = parse_u(pr, u_text), cl.source = "--u";
  if (!controller.empty()) {
    std::string kind;
    cl.u = controller_u(pr, controller, kind);
    cl.source = "the controller " + controller + " (" + kind + ")";
  }
  if (!(pr.h - 1).is_zero()) {
    if (!convex::is_rational_polynomial(pr.h, pr.xp()))
      throw InputError("h: '" + pr.h_text[0] + "' is not a polynomial: a sum-of-squares certificate cannot certify it");
    throw InputError("h: a denominator h != 1 is not supported by tfgen roa (give the numerator as f, g: h > 0 only rescales time)");
  }
  cl.F = closed_loop_F(pr, cl.u);
  require_polynomial(pr, cl.F);
  return cl;
}

RatMatrix linearisation(const ClosedLoop& cl) {
  GiNaC::exmap at;
  for (const auto& s : cl.pr.x) at[s] = 0;
  for (std::size_t k = 0; k < cl.pr.q(); ++k)
    at[cl.pr.p[k]] = GiNaC::numeric((cl.pr.parameters[k].lo + cl.pr.parameters[k].hi) / 2);
  RatMatrix A(cl.pr.n());
  for (std::size_t i = 0; i < cl.pr.n(); ++i)
    for (std::size_t j = 0; j < cl.pr.n(); ++j)
      A[i].push_back(rat_of(cl.F[i].diff(cl.pr.x[j]).subs(at)));
  return A;
}

}  // namespace tfgen::roa

// The "density" object of a problem file (spec 3.2, 7) and the checks of
// spec 3.3 that density synthesis needs.
#include "convex/hypotheses.hpp"
#include "convex/ldl.hpp"
#include "convex/problem.hpp"
#include "emit/numbers.hpp"

#include <fmt/format.h>

#include <set>

namespace tfgen::convex {
namespace {

using nlohmann::ordered_json;

std::string text_at(const ordered_json& j, const std::string& k, const std::string& key) {
  const auto& v = j.at(k);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return v.dump();
  throw InputError(key + ": must be a string or a number");
}

std::vector<int> degrees(const ordered_json& d, const std::string& key) {
  if (!d.is_array() || d.empty()) throw InputError(key + ": must be a non-empty list of degrees");
  std::vector<int> out;
  for (const auto& v : d) {
    if (!v.is_number_integer() || v.get<int>() < 0 || v.get<int>() > 12)
      throw InputError(key + ": " + v.dump() + " is not a degree 0..12");
    out.push_back(v.get<int>());
  }
  return out;
}

std::vector<std::vector<Mono>> c_monomials(const ordered_json& c, const Problem& pr, const GiNaC::symtab& table) {
  const std::size_t n = pr.n(), m = pr.m(), q = pr.q();
  if (!c.is_object()) throw InputError("density.c: must be an object");
  for (const auto& [k, v] : c.items())
    if (k != "degrees" && k != "monomials") throw InputError("density.c." + k + ": unknown key");
  if (c.contains("degrees") == c.contains("monomials")) throw InputError("density.c: give either degrees or monomials");
  std::vector<std::vector<Mono>> out(m);
  if (c.contains("degrees")) {
    std::set<Mono> all;
    for (int d : degrees(c.at("degrees"), "density.c.degrees"))
      for (Mono mo : monomials(static_cast<int>(n), d, d)) mo.resize(n + q), all.insert(mo);
    for (auto& o : out) o.assign(all.begin(), all.end());
    return out;
  }
  const auto& ms = c.at("monomials");
  if (!ms.is_array() || ms.size() != m) throw InputError(fmt::format("density.c.monomials: must be {} lists (one per input)", m));
  for (std::size_t k = 0; k < m; ++k) {
    if (!ms[k].is_array()) throw InputError(fmt::format("density.c.monomials[{}]: must be a list of monomials", k));
    for (std::size_t i = 0; i < ms[k].size(); ++i) {
      const std::string key = fmt::format("density.c.monomials[{}][{}]", k, i);
      if (!ms[k][i].is_string()) throw InputError(key + ": must be a string");
      const GiNaC::ex e = parse_expr(ms[k][i].get<std::string>(), table, key);
      const Terms t = is_rational_polynomial(e, pr.x) ? terms_of(e, pr.xp()) : Terms{};
      if (t.size() != 1 || t.begin()->second != 1)
        throw InputError(key + ": must be one monomial in the states");
      out[k].push_back(t.begin()->first);
    }
  }
  return out;
}

}  // namespace

void read_density(const ordered_json& d, Problem& pr, const GiNaC::symtab& table) {
  if (!d.is_object()) throw InputError("density: must be an object {\"b\": ..., \"alpha\": ..., ...}");
  for (const auto& [k, v] : d.items())
    if (!std::set<std::string>{"b", "alpha", "a", "c", "multipliers", "objective"}.count(k))
      throw InputError("density." + k + ": unknown key");
  for (const char* k : {"b", "alpha"})
    if (!d.contains(k)) throw InputError(std::string("density.") + k + ": missing");
  if (pr.m() > 0 && !d.contains("c")) throw InputError("density.c: missing");
  if (pr.m() == 0 && d.contains("c")) throw InputError("density.c: the system has no inputs");
  Density dn;
  dn.b = parse_expr(text_at(d, "b", "density.b"), table, "density.b");
  dn.alpha_text = text_at(d, "alpha", "density.alpha");
  dn.alpha = rational_of(dn.alpha_text, "density.alpha");
  if (!cln::plusp(dn.alpha)) throw InputError("density.alpha: must be positive");
  if (d.contains("a") && (d.at("a").is_string() || d.at("a").is_number())) {  // a given a (tfgen analyze)
    dn.a = parse_expr(text_at(d, "a", "density.a"), table, "density.a");
    if (!is_rational_polynomial(*dn.a, pr.x)) throw InputError("density.a: must be a polynomial in the states");
  } else if (d.contains("a")) {
    const auto& a = d.at("a");
    if (!a.is_object() || !a.contains("degrees") || a.size() != 1) throw InputError("density.a: must be {\"degrees\": [...]}");
    if (degrees(a.at("degrees"), "density.a.degrees") != std::vector<int>{0})
      throw InputError("density.a.degrees: only a constant a ([0]) is supported yet");
  }
  if (d.contains("c")) dn.c_monomials = c_monomials(d.at("c"), pr, table);
  if (d.contains("objective")) {
    const auto& o = d.at("objective");
    if (!o.is_string() || (o != "l1" && o != "feasibility")) throw InputError("density.objective: must be \"l1\" or \"feasibility\"");
    dn.objective = o.get<std::string>();
  }
  if (d.contains("multipliers")) {
    const auto& mu = d.at("multipliers");
    if (!mu.is_object() || mu.size() != 1 || !mu.contains("degree") || !mu.at("degree").is_number_integer() ||
        mu.at("degree").get<int>() < 2 || mu.at("degree").get<int>() > 8 || mu.at("degree").get<int>() % 2)
      throw InputError("density.multipliers: must be {\"degree\": d} with d even, 2..8");
    dn.multiplier_degree = mu.at("degree").get<int>();
  }
  pr.density = dn;
}

// b positive definite (spec 3.3), the rule of hypotheses.hpp.
void check_b(const Problem& pr) {
  const std::string why = b_positive_definite(pr.density->b, pr.x, pr.p);
  if (!why.empty()) throw InputError("density.b: " + why);
}

void check_density(const Problem& pr) {
  if (!pr.density) throw InputError("density: missing (tfgen sos needs it)");
  if (pr.m() == 0) throw InputError("inputs: missing (tfgen sos synthesises a controller; tfgen analyze takes closed systems)");
  if (pr.density->a) throw InputError("density.a: tfgen sos synthesises a: give {\"degrees\": [0]}");
  const auto xp = pr.xp();
  for (std::size_t i = 0; i < pr.n(); ++i) {
    if (!is_rational_polynomial(pr.f[i], xp))
      throw InputError(fmt::format("f[{}]: must be a polynomial in the states and parameters for sos", i));
    for (std::size_t k = 0; k < pr.m(); ++k)
      if (!is_rational_polynomial(pr.g[i][k], xp))
        throw InputError(fmt::format("g[{}][{}]: must be a polynomial in the states and parameters for sos", i, k));
  }
  // (6.31) needs h > 0 on all of R^n: proved, never assumed (hypotheses.hpp).
  if (const std::string why = positive_by_even_terms(pr.h, pr.x, "h"); !why.empty())
    throw InputError("h: " + why + (why[0] == 'h' ? " (h is the positive common denominator of f and g)" : ""));
  check_b(pr);
  // Integrability (spec 3.3): alpha d_b > D - 1 + n with D the x-degree of F = F~ / h,
  // F~ = f a + g c over the monomials c may use.
  int Dt = 0, dc = 0;
  for (const auto& ck : pr.density->c_monomials)
    for (const auto& mo : ck) dc = std::max(dc, degree(mo));
  for (std::size_t i = 0; i < pr.n(); ++i) {
    Dt = std::max(Dt, x_degree(pr.f[i], pr.x));
    for (std::size_t k = 0; k < pr.m(); ++k)
      if (!pr.g[i][k].is_zero()) Dt = std::max(Dt, x_degree(pr.g[i][k], pr.x) + dc);
  }
  const Integrability in = integrability(Dt, pr.h, pr.density->alpha, pr.x);
  if (!in.holds)
    throw InputError(fmt::format("density.alpha: {} fails the integrability condition alpha*2 > D - 1 + n = {} "
                                "(D = {}, n = {}); the smallest integer alpha that passes is {}",
                                pr.density->alpha_text, in.bound, in.D, pr.n(), in.bound / 2 + 1));
}

}  // namespace tfgen::convex

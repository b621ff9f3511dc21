// Problem files (spec sections 1 and 4).
#include "strict/problem.hpp"

#include "emit/expression.hpp"
#include "emit/from_ginac.hpp"
#include "emit/problem_file.hpp"
#include "emit/numbers.hpp"
#include "strict/smooth.hpp"

#include <cln/rational_io.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

namespace tfgen::strict {
namespace {

using nlohmann::ordered_json;

struct Reader {
  const Problem& pr;
  GiNaC::symtab table;  // states and theta

  GiNaC::ex parse(const ordered_json& v, const std::string& key) const {
    std::string t;
    if (v.is_string()) t = v.get<std::string>();
    else if (v.is_number()) t = v.dump();
    else throw InputError(key + ": must be an expression (a string) or a number");
    const GiNaC::ex e = read_expression(t, table, key, "the states and theta");  // emit/expression.hpp
    for (const auto& s : pr.th)
      if (e.has(s))
        throw InputError(key + ": uses " + s.get_name() + ": theta enters the plant only through phi' theta");
    convertible(e, key);
    return e;
  }

  // The DAG takes e (sin, cos, exp, log, tanh, sqrt, rational powers, exact numbers).
  void convertible(const GiNaC::ex& e, const std::string& key) const {
    std::vector<std::pair<GiNaC::symbol, std::uint32_t>> vars;
    for (std::size_t i = 0; i < pr.n(); ++i) vars.emplace_back(pr.x[i], static_cast<std::uint32_t>(i));
    Dag scratch;
    try {
      from_ginac(scratch, e, vars);
    } catch (const InputError& err) {
      std::string why = err.what();
      if (why.rfind("from_ginac: ", 0) == 0) why = why.substr(12);
      throw InputError(key + ": " + why);
    }
  }

  // e may use x_1..x_allowed only (strict-feedback form, spec section 1).
  void check_strict(const GiNaC::ex& e, std::size_t allowed, std::size_t i, const std::string& key) const {
    for (std::size_t k = allowed; k < pr.n(); ++k)
      if (e.has(pr.x[k]))
        throw InputError(fmt::format("{}: uses {}, but the equation of {} (i = {}) may use {} only "
                                     "(strict-feedback form)",
                                     key, pr.states[k], pr.states[i], i + 1,
                                     allowed == 1 ? pr.states[0] : pr.states[0] + " .. " + pr.states[allowed - 1]));
  }
};

void check_clashes(const Problem& pr) {
  std::set<std::string> seen;
  for (const auto* list : {&pr.states, &pr.theta})
    for (const auto& s : *list)
      if (!seen.insert(s).second) throw InputError("'" + s + "' is declared twice (states and theta are one namespace)");
}

void check_sizes(const Problem& pr) {
  const std::size_t inputs = 2 * pr.n() + 1 + pr.p();
  if (inputs > kMaxInputs)
    throw InputError(fmt::format("states, theta: n = {}, p = {} give {} inputs (x, yr, theta_hat); at most {}",
                                 pr.n(), pr.p(), inputs, kMaxInputs));
}

// f (default zeros) and phi: n entries each, phi n rows of p.
void read_f_phi(const ordered_json& j, Problem& pr, const Reader& rd) {
  const std::size_t n = pr.n(), p = pr.p();
  ordered_json f = j.contains("f") ? j.at("f") : ordered_json::array();
  if (!j.contains("f"))
    for (std::size_t i = 0; i < n; ++i) f.push_back("0");
  if (!f.is_array() || f.size() != n) throw InputError(fmt::format("f: must be a list of {} expressions (one per state)", n));
  if (!j.contains("phi")) throw InputError("phi: missing");
  const auto& phi = j.at("phi");
  if (!phi.is_array() || phi.size() != n) throw InputError(fmt::format("phi: must be {} rows of {} expressions", n, p));
  for (std::size_t i = 0; i < n; ++i) {
    const std::string fk = fmt::format("f[{}]", i + 1);
    pr.f.push_back(rd.parse(f[i], fk));
    rd.check_strict(pr.f[i], i + 1, i, fk);
    if (!phi[i].is_array() || phi[i].size() != p)
      throw InputError(fmt::format("phi[{}]: must be a row of {} expressions (one per theta)", i + 1, p));
    pr.phi.emplace_back();
    for (std::size_t a = 0; a < p; ++a) {
      const std::string key = fmt::format("phi[{}][{}]", i + 1, a + 1);
      pr.phi[i].push_back(rd.parse(phi[i][a], key));
      rd.check_strict(pr.phi[i][a], i + 1, i, key);
    }
  }
  pr.raw["f"] = f;
}

// beta: not identically zero (nonzero and smooth at x = 0: check_smooth, smooth.hpp).
void read_beta(const ordered_json& j, Problem& pr, const Reader& rd) {
  const ordered_json b = j.contains("beta") ? j.at("beta") : ordered_json("1");
  pr.beta = rd.parse(b, "beta");
  pr.raw["beta"] = b;
  if (GiNaC::normal(pr.beta).is_zero()) throw InputError("beta: is identically zero (u would not enter the plant)");
}

}  // namespace

Problem parse_problem(const ordered_json& j) {
  if (!j.is_object()) throw InputError("the problem must be a JSON object");
  static const std::set<std::string> allowed = {"name", "design", "description", "states", "theta", "f", "phi",
                                                "beta", "damping", "simulate"};
  for (const auto& [k, v] : j.items())
    if (!allowed.count(k)) throw InputError(k + ": unknown key");
  if (j.contains("design") && j.at("design") != "strict-feedback")
    throw InputError("design: must be \"strict-feedback\" (tfgen strict), got " + j.at("design").dump());
  Problem pr;
  pr.name = controller_name(j);
  pr.states = name_list(j, "states", NameRole::Symbol);
  pr.theta = name_list(j, "theta", NameRole::Symbol);
  check_clashes(pr);
  check_sizes(pr);
  if (j.contains("damping") && !j.at("damping").is_boolean()) throw InputError("damping: must be true or false");
  pr.damping = j.value("damping", false);
  pr.raw = j;
  pr.raw["design"] = "strict-feedback";
  pr.raw["damping"] = pr.damping;
  Reader rd{pr, {}};
  for (const auto& s : pr.states) pr.x.emplace_back(s), rd.table[s] = pr.x.back();
  for (const auto& s : pr.theta) pr.th.emplace_back(s), rd.table[s] = pr.th.back();
  read_f_phi(j, pr, rd);
  read_beta(j, pr, rd);
  check_smooth(pr, origin(pr));  // spec section 1: smooth, beta != 0
  return pr;
}

Problem read_problem(const std::string& path) {
  return parse_file(path, [](const nlohmann::ordered_json& j) { return parse_problem(j); });
}

bool is_rational(const Problem& pr) {
  GiNaC::lst xs;
  for (const auto& s : pr.x) xs.append(s);
  const auto ok = [&](const GiNaC::ex& e) {
    const GiNaC::ex nd = GiNaC::numer_denom(GiNaC::normal(e));
    return nd.op(0).is_polynomial(xs) && nd.op(1).is_polynomial(xs);
  };
  if (!ok(pr.beta)) return false;
  for (std::size_t i = 0; i < pr.n(); ++i) {
    if (!ok(pr.f[i])) return false;
    for (const auto& e : pr.phi[i])
      if (!ok(e)) return false;
  }
  return true;
}

}  // namespace tfgen::strict

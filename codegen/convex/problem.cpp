// Problem files (spec section 7).
#include "convex/problem.hpp"

#include "convex/ldl.hpp"
#include "emit/problem_file.hpp"
#include "emit/numbers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>

namespace tfgen::convex {
namespace {

using nlohmann::ordered_json;

void check_keys(const ordered_json& j, const std::string& where, const std::set<std::string>& allowed) {
  if (!j.is_object()) throw InputError(where + ": must be an object");
  for (const auto& [k, v] : j.items())
    if (!allowed.count(k)) throw InputError((where.empty() ? "" : where + ".") + k + ": unknown key");
}

std::string text_of(const ordered_json& v, const std::string& key) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return v.dump();
  throw InputError(key + ": must be a string or a number");
}

void read_parameters(const ordered_json& j, Problem& pr) {
  if (!j.contains("parameters")) return;
  const auto& ps = j.at("parameters");
  if (!ps.is_object()) throw InputError("parameters: must be an object {\"p\": [lo, hi]}");
  for (const auto& [name, box] : ps.items()) {
    const std::string key = "parameters." + name;
    check_name("parameters", name, NameRole::Local);
    if (!box.is_array() || box.size() != 2) throw InputError(key + ": must be [lo, hi]");
    Parameter p{name, rational_of(text_of(box[0], key), key), rational_of(text_of(box[1], key), key)};
    if (p.lo >= p.hi) throw InputError(key + ": lo must be below hi");
    pr.parameters.push_back(p);
  }
}

void check_clashes(const Problem& pr) {
  std::set<std::string> seen;
  const auto see = [&](const std::string& key, const std::string& n) {
    if (!seen.insert(n).second) throw InputError(key + ": name '" + n + "' is used twice");
  };
  for (const auto& s : pr.states) see("states", s);
  for (const auto& s : pr.inputs) see("inputs", s);
  for (const auto& p : pr.parameters) see("parameters", p.name);
  if (seen.count(pr.name)) throw InputError("name: '" + pr.name + "' is also a variable name");
}

void read_g(const ordered_json& g, Problem& pr, const GiNaC::symtab& table) {
  const std::size_t n = pr.n(), m = pr.m();
  if (!g.is_array() || g.size() != n) throw InputError(fmt::format("g: must be {} rows of {} expressions", n, m));
  for (std::size_t i = 0; i < n; ++i) {
    if (!g[i].is_array() || g[i].size() != m) throw InputError(fmt::format("g[{}]: must be a row of {} expressions", i, m));
    pr.g.emplace_back();
    pr.g_text.emplace_back();
    for (std::size_t k = 0; k < m; ++k) {
      const std::string key = fmt::format("g[{}][{}]", i, k);
      pr.g_text[i].push_back(text_of(g[i][k], key));
      pr.g[i].push_back(parse_expr(pr.g_text[i].back(), table, key));
    }
  }
}

void read_dynamics(const ordered_json& j, Problem& pr, const GiNaC::symtab& table) {
  const std::size_t n = pr.n();
  if (!j.contains("f")) throw InputError("f: missing");
  const auto& f = j.at("f");
  if (!f.is_array() || f.size() != n) throw InputError(fmt::format("f: must be a list of {} expressions (one per state)", n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::string key = fmt::format("f[{}]", i);
    pr.f_text.push_back(text_of(f[i], key));
    pr.f.push_back(parse_expr(pr.f_text.back(), table, key));
  }
  if (j.contains("g")) read_g(j.at("g"), pr, table);
  else if (pr.m() > 0) throw InputError("g: missing");
  else pr.g.assign(n, {}), pr.g_text.assign(n, {});  // a closed system
  pr.h_text = {j.contains("h") ? text_of(j.at("h"), "h") : "1"};
  pr.h = parse_expr(pr.h_text[0], table, "h");
}

// f(0, p) = 0 for every p (7.4).
void check_origin(const Problem& pr) {
  GiNaC::exmap zero;
  for (const auto& s : pr.x) zero[s] = 0;
  for (std::size_t i = 0; i < pr.n(); ++i) {
    GiNaC::ex v;
    try {
      v = GiNaC::normal(pr.f[i].subs(zero));
    } catch (const std::exception&) {  // GiNaC: a division by zero
      throw InputError(fmt::format("f[{}]: '{}' is not defined at x = 0 (it divides by zero there)", i, pr.f_text[i]));
    }
    if (!v.is_zero()) {
      std::ostringstream os;
      os << v;
      throw InputError(fmt::format("f[{}]: f(0, p) must be 0 (the origin an equilibrium), it is {}", i, os.str()));
    }
  }
}

std::vector<std::vector<Rational>> read_matrix(const ordered_json& j, const std::string& key,
                                               std::size_t rows, std::size_t cols) {
  if (!j.is_array() || j.size() != rows) throw InputError(fmt::format("{}: must be {} rows of {} numbers", key, rows, cols));
  std::vector<std::vector<Rational>> M;
  for (std::size_t i = 0; i < rows; ++i) {
    if (!j[i].is_array() || j[i].size() != cols) throw InputError(fmt::format("{}[{}]: must be a row of {} numbers", key, i, cols));
    M.emplace_back();
    for (std::size_t k = 0; k < cols; ++k) {
      const std::string ek = fmt::format("{}[{}][{}]", key, i, k);
      M[i].push_back(rational_of(text_of(j[i][k], ek), ek));
    }
  }
  return M;
}

void read_lmi(const ordered_json& j, Problem& pr) {
  if (!j.contains("lmi")) return;
  const auto& l = j.at("lmi");
  check_keys(l, "lmi", {"decay", "objective", "A", "B"});
  if (l.contains("objective")) {
    const auto& ob = l.at("objective");
    static const std::set<std::string> known{"min-gain", "feasibility", "h2", "hinf"};
    if (!ob.is_string() || !known.count(ob.get<std::string>()))
      throw InputError("lmi.objective: must be \"min-gain\", \"feasibility\", \"h2\" or \"hinf\"");
    pr.lmi.objective = ob.get<std::string>();
  }
  if (l.contains("decay")) {
    pr.lmi.decay = rational_of(text_of(l.at("decay"), "lmi.decay"), "lmi.decay");
    if (cln::minusp(pr.lmi.decay)) throw InputError("lmi.decay: must be >= 0");
  }
  if (l.contains("A") != l.contains("B")) throw InputError("lmi: give both A and B or neither");
  if (l.contains("A")) {
    pr.lmi.A = read_matrix(l.at("A"), "lmi.A", pr.n(), pr.n());
    pr.lmi.B = read_matrix(l.at("B"), "lmi.B", pr.n(), pr.m());
  }
}

// "performance": {"Bw": n x nw, "C": nz x n, "D": nz x m} (spec 2.1).
void read_performance(const ordered_json& j, Problem& pr) {
  if (!j.contains("performance")) return;
  const auto& p = j.at("performance");
  if (!p.is_object()) throw InputError("performance: must be an object with Bw, C and D");
  check_keys(p, "performance", {"Bw", "C", "D"});
  for (const char* k : {"Bw", "C", "D"})
    if (!p.contains(k)) throw InputError(fmt::format("performance.{}: missing", k));
  const auto cols = [&](const char* k) {
    const auto& M = p.at(k);
    return M.is_array() && !M.empty() && M[0].is_array() ? M[0].size() : std::size_t{0};
  };
  const auto rows = [&](const char* k) { return p.at(k).is_array() ? p.at(k).size() : std::size_t{0}; };
  if (cols("Bw") == 0) throw InputError("performance.Bw: must be n rows of at least one number");
  if (rows("C") == 0) throw InputError("performance.C: must be at least one row of n numbers");
  Performance perf;
  perf.Bw = read_matrix(p.at("Bw"), "performance.Bw", pr.n(), cols("Bw"));
  perf.C = read_matrix(p.at("C"), "performance.C", rows("C"), pr.n());
  perf.D = read_matrix(p.at("D"), "performance.D", rows("C"), pr.m());
  pr.performance = perf;
}

}  // namespace

void read_density(const ordered_json& j, Problem& pr, const GiNaC::symtab& table);

std::vector<GiNaC::symbol> Problem::xp() const {
  std::vector<GiNaC::symbol> v(x);
  v.insert(v.end(), p.begin(), p.end());
  return v;
}

std::vector<std::string> Problem::xp_names() const {
  std::vector<std::string> v(states);
  for (const auto& q : parameters) v.push_back(q.name);
  return v;
}

Problem parse_problem(const ordered_json& j) {
  check_keys(j, "", {"name", "states", "inputs", "parameters", "f", "g", "h", "density", "lmi", "performance", "simulate", "roa"});  // roa: read by tfgen roa
  Problem pr;
  pr.raw = j;
  pr.name = controller_name(j);
  pr.states = name_list(j, "states", NameRole::Local);
  const bool closed = !j.contains("inputs") || (j.at("inputs").is_array() && j.at("inputs").empty());
  if (!closed) pr.inputs = name_list(j, "inputs", NameRole::Local);  // a closed system x' = f(x) has none (tfgen analyze)
  read_parameters(j, pr);
  check_clashes(pr);
  GiNaC::symtab table;
  for (const auto& s : pr.states) pr.x.emplace_back(s), table[s] = pr.x.back();
  for (const auto& q : pr.parameters) pr.p.emplace_back(q.name), table[q.name] = pr.p.back();
  read_dynamics(j, pr, table);
  check_origin(pr);
  read_lmi(j, pr);
  read_performance(j, pr);
  if (j.contains("density")) read_density(j.at("density"), pr, table);
  return pr;
}

Problem read_problem(const std::string& path) {
  return parse_file(path, [](const nlohmann::ordered_json& j) { return parse_problem(j); });
}

}  // namespace tfgen::convex

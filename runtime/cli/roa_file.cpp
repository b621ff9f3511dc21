#include "cli/roa_file.hpp"

#include "emit/numbers.hpp"
#include "sim/parse.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

namespace tfgen::rt {

namespace {

using nlohmann::ordered_json;

std::string text(const ordered_json& j, const std::string& key) {
  if (!j.contains(key)) throw InputError(key + ": missing");
  if (!j.at(key).is_string()) throw InputError(key + ": must be a string");
  return j.at(key).get<std::string>();
}

// j[key] lists exactly `want` (names and order).
void check_names(const ordered_json& j, const std::string& key, const std::vector<std::string>& want,
                 const convex::Problem& pr) {
  std::vector<std::string> have;
  if (j.contains(key)) {
    if (!j.at(key).is_array()) throw InputError(key + ": must be a list of names");
    for (const auto& v : j.at(key)) {
      if (!v.is_string()) throw InputError(key + ": must be a list of names");
      have.push_back(v.get<std::string>());
    }
  }
  if (have != want)
    throw InputError(fmt::format("{}: ({}) but problem {} has ({}): a certificate of another problem", key,
                                 fmt::join(have, ", "), pr.name, fmt::join(want, ", ")));
}

// The largest double <= r.
double round_down(const convex::Rational& r) {
  double d = cln::double_approx(r);
  if (convex::exact(d) > r) d = std::nextafter(d, -HUGE_VAL);
  return d;
}

state::RoaSet parse_roa(const ordered_json& j, const convex::Problem& pr) {
  if (!j.is_object() || !j.contains("kind") || j.at("kind") != "region_of_attraction")
    throw InputError("kind: not a region_of_attraction certificate (tfgen roa writes NAME.roa.json)");
  check_names(j, "states", pr.states, pr);
  std::vector<std::string> params;
  for (const auto& q : pr.parameters) params.push_back(q.name);
  check_names(j, "parameters", params, pr);
  state::RoaSet set;
  set.n = static_cast<int>(pr.n());
  set.V_text = text(j, "V"), set.gamma_text = text(j, "gamma");
  GiNaC::symtab table;
  const std::vector<GiNaC::symbol> xp = pr.xp();
  const std::vector<std::string> names = pr.xp_names();
  for (std::size_t k = 0; k < xp.size(); ++k) table[names[k]] = xp[k];
  const GiNaC::ex V = convex::parse_expr(set.V_text, table, "V");
  if (!convex::is_rational_polynomial(V, xp))
    throw InputError("V: '" + set.V_text + "' is not a polynomial with rational coefficients in the states and parameters");
  for (const auto& [mono, c] : convex::terms_of(V, xp)) set.V.push_back({cln::double_approx(c), mono});
  const convex::Rational gamma = convex::rational_of(set.gamma_text, "gamma");
  if (!cln::plusp(gamma)) throw InputError("gamma: '" + set.gamma_text + "' must be > 0");
  set.gamma = round_down(gamma);
  return set;
}

}  // namespace

state::RoaSet read_roa(const std::string& path, const convex::Problem& pr) {
  const std::string where = "--roa " + path + ": ";
  std::ifstream is(path);
  if (!is) throw BadInput(where + "cannot read the file");
  ordered_json j;
  try {
    j = ordered_json::parse(is);
  } catch (const nlohmann::json::exception&) {
    throw BadInput(where + "not valid JSON");
  }
  try {
    state::RoaSet set = parse_roa(j, pr);
    set.file = path;
    return set;
  } catch (const InputError& e) {
    throw BadInput(where + e.what());
  } catch (const nlohmann::json::exception&) {
    throw BadInput(where + "a value has the wrong JSON type");
  }
}

}  // namespace tfgen::rt

// The identity of the problem a certificate proves (certificate.hpp): its
// canonical form, its hash, and the first field in which two forms differ.
#include "convex/certificate.hpp"

#include <cstdint>
#include <cstdio>

namespace tfgen::convex {

nlohmann::ordered_json canonical_form(const ProblemFields& d) {
  using J = nlohmann::ordered_json;
  std::vector<std::string> names = d.states;
  for (const auto& p : d.parameters) names.push_back(p.name);
  const auto str = [&](const GiNaC::ex& e) { return poly_string(terms_of(e, d.xp), names); };
  J j;
  j["states"] = d.states;
  j["inputs"] = d.inputs;
  j["parameters"] = J::array();
  for (const auto& p : d.parameters) j["parameters"].push_back({p.name, rat_str(p.lo), rat_str(p.hi)});
  j["f"] = J::array();
  j["g"] = J::array();
  for (std::size_t i = 0; i < d.f.size(); ++i) {
    j["f"].push_back(str(d.f[i]));
    j["g"].push_back(J::array());
    for (const auto& gik : d.g[i]) j["g"].back().push_back(str(gik));
  }
  j["h"] = str(d.h);
  j["b"] = str(d.b);
  j["alpha"] = rat_str(d.alpha);
  if (d.inputs.empty()) j["a"] = str(d.a);  // a closed system's density is given (tfgen analyze)
  return j;
}

nlohmann::ordered_json canonical_problem(const Problem& pr) {
  ProblemFields d{pr.states, pr.inputs, pr.parameters, pr.xp(), pr.f, pr.g, pr.h, pr.density->b, pr.density->alpha,
                  pr.density->a ? *pr.density->a : GiNaC::ex(1)};
  if (d.g.size() != d.f.size()) d.g.assign(d.f.size(), {});  // a closed system has no g
  return canonical_form(d);
}

// 64-bit FNV-1a of the compact dump (the algorithm of runtime/sim/hash.hpp).
std::string problem_hash(const nlohmann::ordered_json& canonical) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : canonical.dump()) h = (h ^ c) * 0x100000001b3ull;
  char b[32];
  std::snprintf(b, sizeof b, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return b;
}

// "f[1]", "parameters", ... : the first key (and index) where a and b differ.
std::string first_difference(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b) {
  for (const auto& [k, v] : a.items()) {
    if (!b.contains(k)) return k;
    const auto& w = b.at(k);
    if (v == w) continue;
    if (k != "parameters" && v.is_array() && w.is_array() && v.size() == w.size())
      for (std::size_t i = 0; i < v.size(); ++i)
        if (v[i] != w[i]) return k + "[" + std::to_string(i) + "]";
    return k;
  }
  for (const auto& [k, v] : b.items())
    if (!a.contains(k)) return k;
  return "";
}

}  // namespace tfgen::convex

#include "convex/certificate.hpp"

#include <cln/integer.h>
#include <cln/rational.h>

#include <map>

namespace tfgen::convex {

ExactGram exact_gram(const Terms& G, const Basis& basis, const std::vector<std::vector<double>>& gram) {
  ExactGram e;
  const std::size_t nz = basis.z.size();
  const cln::cl_I den = cln::expt_pos(cln::cl_I(10), 12);
  e.Q.assign(nz, std::vector<Rational>(nz, 0));
  for (std::size_t a = 0; a < nz; ++a)
    for (std::size_t b = a; b < nz; ++b) {
      const double v = (gram[a][b] + gram[b][a]) / 2;
      e.Q[a][b] = e.Q[b][a] = cln::round1(exact(v) * den) / den;
    }
  std::map<Mono, std::vector<std::pair<std::size_t, std::size_t>>> pairs;  // ordered (a, b)
  for (std::size_t a = 0; a < nz; ++a)
    for (std::size_t b = 0; b < nz; ++b) pairs[add(basis.z[a], basis.z[b])].emplace_back(a, b);
  for (const auto& [m, c] : G)
    if (!pairs.count(m)) {
      e.why = "the term " + std::to_string(degree(m)) + "-degree monomial of G is not in the basis squared";
      return e;
    }
  for (const auto& [m, ps] : pairs) {  // residual r = G_m - sum Q_ab, spread over the pairs
    Rational r = G.count(m) ? G.at(m) : Rational(0);
    for (const auto& [a, b] : ps) r -= e.Q[a][b];
    const Rational delta = r / static_cast<int>(ps.size());
    for (const auto& [a, b] : ps) e.Q[a][b] += delta;
  }
  const Definiteness d = ldl_definiteness(e.Q);
  e.ok = d.psd;
  e.why = d.why;
  return e;
}

namespace {

std::string str(const GiNaC::ex& e);
const Problem* g_pr = nullptr;  // for str(): the variables of the problem being written
std::string str(const GiNaC::ex& e) { return poly_string(terms_of(e, g_pr->xp()), g_pr->xp_names()); }

}  // namespace

namespace {

nlohmann::ordered_json block_json(const std::string& weight, const std::vector<Mono>& basis, const RatMatrix& Q,
                                  const std::vector<std::string>& names) {
  using J = nlohmann::ordered_json;
  J bs = J::array(), gram = J::array();
  for (const auto& z : basis) bs.push_back(mono_str(z, names));
  for (const auto& row : Q) {
    gram.push_back(J::array());
    for (const auto& v : row) gram.back().push_back(rat_str(v));
  }
  return J{{"weight", weight}, {"basis", bs}, {"gram", gram}};
}

}  // namespace

nlohmann::ordered_json certificate_json(const Problem& pr, const std::vector<GiNaC::ex>& c, const Basis& basis,
                                        const RatMatrix& Q, const std::vector<Multiplier>& mult,
                                        const std::vector<RatMatrix>& S) {
  using J = nlohmann::ordered_json;
  g_pr = &pr;
  J j;
  j["states"] = pr.states;
  std::vector<std::string> ps;
  for (const auto& p : pr.parameters) ps.push_back(p.name);
  j["parameters"] = ps;
  nlohmann::ordered_json boxes = nlohmann::ordered_json::object();
  for (const auto& p : pr.parameters) boxes[p.name] = {rat_str(p.lo), rat_str(p.hi)};
  j["parameter_boxes"] = boxes;
  j["inputs"] = pr.inputs;
  J f = J::array(), g = J::array(), cs = J::array();
  for (std::size_t i = 0; i < pr.n(); ++i) {
    f.push_back(str(pr.f[i]));
    g.push_back(J::array());
    for (std::size_t k = 0; k < pr.m(); ++k) g.back().push_back(str(pr.g[i][k]));
  }
  for (const auto& ck : c) cs.push_back(str(ck));
  j["f"] = f;
  j["g"] = g;
  j["h"] = str(pr.h);
  j["b"] = str(pr.density->b);
  j["alpha"] = rat_str(pr.density->alpha);
  j["a"] = pr.density->a ? str(*pr.density->a) : "1";  // given (tfgen analyze) or synthesised, normalised to 1
  j["c"] = cs;
  const auto names = pr.xp_names();
  j["blocks"] = J::array({block_json("1", basis.z, Q, names)});
  for (std::size_t k = 0; k < mult.size(); ++k) j["blocks"].push_back(block_json(mult[k].weight_text, mult[k].basis, S[k], names));
  J pruned = J::array();
  for (const auto& p : basis.pruned) pruned.push_back(J{{"monomial", mono_str(p.mono, names)}, {"why", p.why}});
  j["pruned"] = pruned;
  j["problem_hash"] = problem_hash(canonical_problem(pr));
  return j;
}

}  // namespace tfgen::convex

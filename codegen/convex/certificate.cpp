#include "convex/certificate.hpp"

#include <cln/integer.h>
#include <cln/rational.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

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
  j["a"] = "1";
  j["c"] = cs;
  const auto names = pr.xp_names();
  j["blocks"] = J::array({block_json("1", basis.z, Q, names)});
  for (std::size_t k = 0; k < mult.size(); ++k) j["blocks"].push_back(block_json(mult[k].weight_text, mult[k].basis, S[k], names));
  J pruned = J::array();
  for (const auto& p : basis.pruned) pruned.push_back(J{{"monomial", mono_str(p.mono, names)}, {"why", p.why}});
  j["pruned"] = pruned;
  return j;
}

namespace {

Rational rational_ex(const GiNaC::ex& q, const char* what) {
  if (!GiNaC::is_a<GiNaC::numeric>(q) || !GiNaC::ex_to<GiNaC::numeric>(q).is_rational())
    throw std::runtime_error(std::string(what) + " is not a rational number");
  return cln::the<cln::cl_RA>(GiNaC::ex_to<GiNaC::numeric>(q).to_cl_N());
}

// A weight is a positive constant, p_i - r (p_i >= r) or r - p_i (p_i <= r);
// anything else (a state, a product, p^2) is rejected: its sign is not known.
void weight_bounds(const GiNaC::ex& w, const std::vector<GiNaC::symbol>& p, CheckResult& r) {
  const GiNaC::ex e = GiNaC::expand(w);
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    if (!cln::plusp(rational_ex(e, "a weight"))) throw std::runtime_error("a constant weight is not positive");
    return;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const GiNaC::ex k = e.coeff(p[i], 1), rest = GiNaC::expand(e - k * p[i]);
    if (!(k == 1 || k == -1) || !GiNaC::is_a<GiNaC::numeric>(rest)) continue;
    const Rational v = rational_ex(rest, "a weight");
    Bound& b = k == 1 ? r.lo[i] : r.hi[i];  // p - r >= 0: p >= r; r - p >= 0: p <= r
    const Rational bound = k == 1 ? Rational(-v) : v;
    if (!b.set || (k == 1 ? bound > b.v : bound < b.v)) b = {true, bound};
    return;
  }
  std::ostringstream os;
  os << w;
  throw std::runtime_error("weight '" + os.str() + "' is neither a positive constant nor p - lo, hi - p");
}

std::string claim_text(const CheckResult& r) {
  std::string s = "G >= 0 for all x";
  for (std::size_t i = 0; i < r.parameters.size(); ++i) {
    const std::string lo = r.lo[i].set ? "[" + rat_str(r.lo[i].v) : "(-inf", hi = r.hi[i].set ? rat_str(r.hi[i].v) + "]" : "inf)";
    s += (i ? ", " : " and ") + r.parameters[i] + " in " + lo + ", " + hi;
  }
  return s;
}

// G of (6.31) for the certificate's F~ = f~ a + g~ c.
GiNaC::ex certificate_G(const nlohmann::ordered_json& cert, const std::vector<GiNaC::symbol>& x,
                        const std::function<GiNaC::ex(const nlohmann::ordered_json&)>& P) {
  const std::size_t m = cert.at("inputs").size();
  const GiNaC::ex b = P(cert.at("b")), h = P(cert.at("h")), alpha = P(cert.at("alpha")), a = P(cert.at("a"));
  GiNaC::ex div = 0, dot = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    GiNaC::ex F = P(cert.at("f")[i]) * a;
    for (std::size_t k = 0; k < m; ++k) F += P(cert.at("g")[i][k]) * P(cert.at("c")[k]);
    div += F.diff(x[i]);
    dot += (alpha * h * b.diff(x[i]) + b * h.diff(x[i])) * F;
  }
  return b * h * div - dot;
}

}  // namespace

CheckResult check_certificate(const nlohmann::ordered_json& cert) {
  CheckResult r;
  try {
    GiNaC::symtab t;
    std::vector<GiNaC::symbol> x, p;
    for (const auto& s : cert.at("states")) x.emplace_back(s.get<std::string>()), t[s.get<std::string>()] = x.back();
    for (const auto& s : cert.at("parameters"))
      p.emplace_back(s.get<std::string>()), t[s.get<std::string>()] = p.back(), r.parameters.push_back(s.get<std::string>());
    if (t.size() != x.size() + p.size()) throw std::runtime_error("a name is used twice in states and parameters");
    r.lo.resize(p.size());
    r.hi.resize(p.size());
    GiNaC::parser rd(t, true);
    const auto P = [&](const nlohmann::ordered_json& s) { return rd(s.get<std::string>()); };
    GiNaC::ex diff = certificate_G(cert, x, P);
    for (const auto& blk : cert.at("blocks")) {
      const auto& bs = blk.at("basis");
      const auto& gr = blk.at("gram");
      RatMatrix Q(bs.size(), std::vector<Rational>(bs.size()));
      GiNaC::ex sq = 0;
      for (std::size_t i = 0; i < bs.size(); ++i)
        for (std::size_t k = 0; k < bs.size(); ++k) {
          Q[i][k] = rational_ex(P(gr.at(i).at(k)), "a Gram entry");
          sq += P(bs[i]) * GiNaC::numeric(Q[i][k]) * P(bs[k]);
        }
      const Definiteness d = ldl_definiteness(Q);
      if (!d.psd) {
        r.why = "a Gram matrix is not positive semidefinite: " + d.why;
        return r;
      }
      weight_bounds(P(blk.at("weight")), p, r);
      diff -= P(blk.at("weight")) * sq;
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      if (r.lo[i].set && r.hi[i].set && r.lo[i].v > r.hi[i].v) {
        r.why = "the weights describe an empty box for " + r.parameters[i];
        return r;
      }
    diff = GiNaC::expand(diff);
    if (!diff.is_zero()) {
      std::ostringstream os;  // GiNaC's printing: the checker knows no Problem
      os << diff;
      r.why = "the identity G = sum weight basis' gram basis does not hold (difference " + os.str() + ")";
      if (r.why.size() > 300) r.why = r.why.substr(0, 300) + "...)";
      return r;
    }
  } catch (const std::exception& e) {
    std::string what = e.what();  // its first line (GiNaC's parse errors add one with their source location)
    what.resize(std::min(what.find('\n'), what.size()));
    r.why = "malformed certificate: " + what;
    return r;
  }
  r.ok = true;
  r.claim = claim_text(r);
  return r;
}

bool covers(const CheckResult& r, const Problem& pr) {
  if (!r.ok || r.parameters.size() != pr.q()) return false;
  for (std::size_t i = 0; i < pr.q(); ++i) {
    if (r.parameters[i] != pr.parameters[i].name) return false;
    if (r.lo[i].set && r.lo[i].v > pr.parameters[i].lo) return false;
    if (r.hi[i].set && r.hi[i].v < pr.parameters[i].hi) return false;
  }
  return true;
}

}  // namespace tfgen::convex

// The hypotheses of Theorem 6 besides G >= 0, decided exactly (hypotheses.hpp).
#include "convex/hypotheses.hpp"

#include "convex/ldl.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tfgen::convex {

std::string b_positive_definite(const GiNaC::ex& b, const Symbols& x, const Symbols& p) {
  for (const auto& s : p)
    if (b.has(s)) return "must not depend on the parameter " + s.get_name() + " (b is fixed)";
  if (!is_rational_polynomial(b, x)) return "must be a polynomial in the states";
  const std::size_t n = x.size();
  RatMatrix H(n, std::vector<Rational>(n, 0));
  std::vector<std::string> names;
  for (const auto& s : x) names.push_back(s.get_name());
  for (const auto& [mo, c] : terms_of(b, x)) {
    if (degree(mo) != 2) return "only quadratic forms are supported yet (b has the term " + mono_str(mo, names) + ")";
    std::vector<std::size_t> idx;
    for (std::size_t k = 0; k < n; ++k)
      for (int e = 0; e < mo[k]; ++e) idx.push_back(k);
    if (idx[0] == idx[1]) H[idx[0]][idx[0]] = c;
    else H[idx[0]][idx[1]] = H[idx[1]][idx[0]] = c / 2;
  }
  if (!ldl_definiteness(H).pd) return "is not positive definite";
  return "";
}

std::string positive_by_even_terms(const GiNaC::ex& e, const Symbols& x, const std::string& what) {
  if (!is_rational_polynomial(e, x)) return "must be a polynomial in the states (not the parameters)";
  const Terms t = terms_of(e, x);
  const Mono zero(x.size(), 0);
  if (!t.count(zero) || !cln::plusp(t.at(zero))) return what + "(0) must be > 0";
  for (const auto& [mono, c] : t) {
    bool even = true;
    for (int k : mono) even = even && k % 2 == 0;
    if (mono != zero && (!even || !cln::plusp(c)))
      return "positivity is proved only for " + what + " = " + what +
             "(0) + positive multiples of even monomials (e.g. 1 + x1^2)";
  }
  return "";
}

std::string vanishes_at_origin(const std::vector<GiNaC::ex>& v, const Symbols& x, const std::string& what) {
  GiNaC::exmap at0;
  for (const auto& s : x) at0[s] = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!GiNaC::expand(v[i].subs(at0)).is_zero()) return fmt::format("{}[{}](0, p) must be 0 (x = 0 an equilibrium)", what, i);
  return "";
}

int guaranteed_growth(const GiNaC::ex& h, const Symbols& x) {
  if (!is_rational_polynomial(h, x)) return 0;
  const Terms t = terms_of(h, x);
  int d = -1;
  for (std::size_t i = 0; i < x.size(); ++i) {
    int smallest = -1;  // the smallest e with x_i^e a term of h
    for (const auto& [mono, c] : t) {
      const bool pure = mono[i] > 0 && std::count(mono.begin(), mono.end(), 0) == static_cast<long>(mono.size()) - 1;
      if (pure && cln::plusp(c) && (smallest < 0 || mono[i] < smallest)) smallest = mono[i];
    }
    if (smallest < 0) return 0;
    d = d < 0 ? smallest : std::min(d, smallest);
  }
  return std::max(d, 0);
}

int x_degree(const GiNaC::ex& e, const Symbols& x) {
  const GiNaC::symbol t("t");  // x_i -> t x_i: the total x-degree is the degree in t
  GiNaC::exmap sc;
  for (const auto& s : x) sc[s] = t * s;
  return GiNaC::expand(GiNaC::expand(e).subs(sc)).degree(t);
}

Integrability integrability(int degree_F_tilde, const GiNaC::ex& h, const Rational& alpha, const Symbols& x) {
  Integrability r;
  r.D = degree_F_tilde - guaranteed_growth(h, x);
  const int n = static_cast<int>(x.size());
  r.bound = r.D - 1 + n;
  r.holds = alpha * 2 > r.bound;
  r.text = fmt::format("alpha*2 = {} {} D - 1 + n = {} (D = {}, n = {})", rat_str(alpha * 2), r.holds ? ">" : "<=",
                       r.bound, r.D, n);
  return r;
}

}  // namespace tfgen::convex

// (R1) of spec section 2: max gamma, then gamma rounded down and the
// certificate made exact (spec section 4).
#include "roa/level.hpp"

#include "emit/numbers.hpp"

#include <cln/real.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tfgen::roa {
namespace {

struct R1 {
  AffineTerms base;           // (x'x)^d V + sum_k lambda_k m_k V' (variables 1..: lambda)
  Terms minus_s;              // -(x'x)^d, the coefficient of gamma
  std::vector<Mono> lambda;   // the monomials of lambda
  std::vector<Multiplier> mult;
  Basis basis;
};

R1 r1_data(const ClosedLoop& cl, const GiNaC::ex& V, int d, bool lambda_p = false) {
  R1 r;
  const auto xp = cl.xp();
  const GiNaC::ex s = norm_power(cl.x(), d), Vd = vdot(V, cl.F, cl.x());
  r.lambda = lambda_monomials(cl, V, d, lambda_p);
  r.base.c0 = convex::terms_of(s * V, xp);
  r.minus_s = convex::terms_of(-s, xp);
  for (std::size_t k = 0; k < r.lambda.size(); ++k)
    r.base.c[k + 1] = convex::terms_of(convex::mono_ex(r.lambda[k], xp) * Vd, xp);
  r.mult = box_multipliers(cl.pr, 2 * d + high_degree(V, cl.x()));
  AffineTerms all = r.base;
  all.c[0] = r.minus_s;
  r.basis = basis_for(all, r.mult, cl.pr.n());
  return r;
}

// The program with gamma a variable (v0, maximised) or fixed (margin, max t).
Program r1_program(const R1& r, const std::optional<Rational>& gamma) {
  Program p;
  SosCon con{"(R1)", r.base, r.basis, r.mult};
  if (gamma) {  // lambda_k is v_k
    for (const auto& [m, c] : r.minus_s) con.p.c0[m] += *gamma * c;
    con.p.c.clear();
    for (const auto& [k, t] : r.base.c) con.p.c[k - 1] = t;
    p.margin = true;
    p.vars = r.lambda.size();
  } else {  // gamma is v_0, lambda_k is v_(k+1)
    con.p.c[0] = r.minus_s;
    p.objective[0] = 1;
    p.vars = r.lambda.size() + 1;
  }
  p.cons.push_back(con);
  return p;
}

GiNaC::ex lambda_ex(const ClosedLoop& cl, const R1& r, const std::vector<Rational>& v) {
  GiNaC::ex l = 0;
  for (std::size_t k = 0; k < r.lambda.size(); ++k) l += GiNaC::numeric(v[k]) * convex::mono_ex(r.lambda[k], cl.xp());
  return l;
}

// gamma fixed at g: max margin, lambda rounded, the exact identity and Grams.
bool try_gamma(const ClosedLoop& cl, const R1& r, const Rational& g, double bound, Level& L) {
  const std::string at = "(R1) at gamma = " + convex::rat_str(g);
  Program prog = r1_program(r, g);
  prog.bound = bound;
  const Solution s = solve(prog);
  L.solve_s += s.sol.seconds;
  if (!s.ok()) return L.tried.push_back(unsolved_text(s, at)), false;
  if (s.t <= 1e-12) return L.tried.push_back(fmt::format("{}: margin {:.3g}, no interior point", at, s.t)), false;
  std::vector<Rational> v(s.v.size(), 0);
  double big = 0;
  for (double x : s.v) big = std::max(big, std::abs(x));
  for (std::size_t k = 0; k < s.v.size(); ++k)  // the solver's zeros (terms no square can make) exactly zero
    v[k] = std::abs(s.v[k]) > 1e-9 * big ? round_sig(s.v[k], 10) : Rational(0);
  const convex::ExactCert e = exact_con(prog.cons[0], v, s, 0);
  if (!e.ok) return L.tried.push_back(at + ": " + e.why), false;
  L.cert.gamma = g;
  L.cert.lambda = lambda_ex(cl, r, v);
  L.cert.blocks = {{"1", r.basis.z, e.Q}};
  for (std::size_t j = 0; j < r.mult.size(); ++j) L.cert.blocks.push_back({r.mult[j].weight_text, r.mult[j].basis, e.S[j]});
  return true;
}

}  // namespace

std::vector<Mono> lambda_monomials(const ClosedLoop& cl, const GiNaC::ex& V, int d, bool with_p) {
  const int D = high_degree(vdot(V, cl.F, cl.x()), cl.xp()), top = 2 * d + high_degree(V, cl.x());
  if (top < D) throw InputError(fmt::format("--d: {} is too small: (x'x)^d V has degree {} below V''s {} (take d >= {})", d, top, D,
                                            default_d(cl, V)));
  std::vector<Mono> ms;
  for (const Mono& m : convex::monomials(static_cast<int>(cl.pr.n() + cl.pr.q()), 0, top - D))
    if (with_p || std::all_of(m.begin() + static_cast<long>(cl.pr.n()), m.end(), [](int e) { return e == 0; })) ms.push_back(m);
  return ms;
}

LevelOpt optimise_level(const ClosedLoop& cl, const GiNaC::ex& V, int d, double back, double known) {
  const R1 r = r1_data(cl, V, d);
  const Solution s = solve(r1_program(r, std::nullopt));
  LevelOpt o;
  const bool fallback = !s.ok() && known > 0 && back > 0;
  if (!s.ok() && !fallback) return o.why = unsolved_text(s, "(R1), max gamma"), o;
  o.ok = true;
  o.gamma = fallback ? known : s.v[0];
  if (!fallback) o.lambda.assign(s.v.begin() + 1, s.v.end());
  if (back <= 0 || !(o.gamma > 0)) return o;
  double l1 = 0;
  for (double v : o.lambda) l1 += std::abs(v);
  Program p = r1_program(r, round_sig(o.gamma * (1 - back), 12));  // an interior lambda: slack for the V step
  if (!fallback) p.bound = 10 * l1 + 1;
  const Solution m = solve(p);
  if (fallback && (!m.ok() || m.t <= 0)) return LevelOpt{false, 0, {}, unsolved_text(s, "(R1), max gamma")};
  if (!m.ok() || m.t <= 0) return o;
  o.gamma = cln::double_approx(round_sig(o.gamma * (1 - back), 12));
  o.lambda = m.v;
  return o;
}

namespace {

// (R1) for one form of lambda: max gamma, then gamma rounded down, backing off.
bool certify_form(const ClosedLoop& cl, const GiNaC::ex& V, int d, bool lambda_p, Level& L) {
  const std::string form = lambda_p ? " (lambda in x and p)" : "";
  const R1 r = r1_data(cl, V, d, lambda_p);
  const Solution s = solve(r1_program(r, std::nullopt));
  L.solve_s += s.sol.seconds;
  if (!s.ok()) return L.tried.push_back(unsolved_text(s, "(R1), max gamma" + form)), false;
  L.gamma_opt = s.v[0];
  double l1 = 0;
  for (std::size_t k = 1; k < s.v.size(); ++k) l1 += std::abs(s.v[k]);
  if (!(L.gamma_opt > 0)) return L.tried.push_back(fmt::format("(R1){}: the largest gamma is {:.6g}, not positive", form, L.gamma_opt)), false;
  Rational last = -1;
  for (double back : {0.0, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 1e-2, 1e-1}) {  // gamma rounded down to 5 digits, backing off when rounding fails
    const Rational g = floor_sig(L.gamma_opt * (1 - back), 5);
    if (g == last) continue;
    last = g;
    if (try_gamma(cl, r, g, 10 * l1 + 1, L)) return true;
  }
  return false;
}

}  // namespace

// With parameters, lambda free of p first: (R1) is then affine in p (for F
// affine in p) and the Newton polytope prunes every monomial with p from the
// basis; then lambda in (x, p).
Level certify_level(const ClosedLoop& cl, const GiNaC::ex& V, int d, const std::string& key) {
  Level L;
  L.cert.V = V;
  L.cert.d = d;
  std::string why;
  if (!certify_hypotheses(cl, V, key, L.cert, why)) return L.tried.push_back(why), L;
  for (bool lambda_p : {false, true}) {
    if (lambda_p && cl.pr.q() == 0) break;
    if (certify_form(cl, V, d, lambda_p, L)) return L.ok = true, L;
  }
  return L;
}

}  // namespace tfgen::roa

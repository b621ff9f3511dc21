// The V-s iteration of spec section 3, with the equality form of (R1) for
// both inclusions (lambda, mu free polynomials):
//   (a) V fixed: gamma and lambda by (R1); V <- V / gamma (lambda still holds);
//       beta and mu by (x'x)^k (q - beta) - mu (1 - V) SOS, so {q < beta} in {V < 1};
//   (b) lambda, mu fixed: V of the given degree and beta by
//       (x'x)^d (V - 1) + lambda V' SOS, (x'x)^k (q - beta) - mu (1 - V) SOS,
//       V - eps sum_k (x'x)^k SOS, -(quadratic part of V') - eps x'x SOS; max beta.
// k = deg V / 2: both terms of the beta constraint have degree deg V + 2 with
// mu quadratic (k + 1 makes the program of degree deg V + 4: on the examples
// a beta larger by at most 0.4 %, for several times the solver's time).
// Each round keeps the previous V feasible, so beta does not decrease.
#include "roa/iterate.hpp"

#include "roa/level.hpp"

#include "emit/numbers.hpp"

#include <cln/real.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tfgen::roa {
namespace {

// V - eps sum_k (x'x)^k and -V'_2 - eps x'x SOS (V is scaled to level 1); exact, as every datum
const GiNaC::numeric kEps(1, 10000000);
// The multipliers of step (a) are taken at gamma, beta this much below their
// optima, where the programs have slack: at the optimum they pin V (the zero
// set of the (R1) polynomial is a whole ray for a homogeneous lambda V').
constexpr double kBack = 2e-2;
constexpr double kBetaMax = 100;  // far below Program::bound

struct Ctx {
  const ClosedLoop& cl;
  Symbols x, xp;
  GiNaC::ex q;
  int degree, d, k;
  std::vector<Mono> mv;  // the monomials of V (x-degree 2 .. degree)
  std::vector<Multiplier> mult1, mult4;
};

GiNaC::ex from_doubles(const Ctx& c, const std::vector<Mono>& ms, const std::vector<double>& v, std::size_t off) {
  GiNaC::ex e = 0;
  for (std::size_t j = 0; j < ms.size(); ++j) e += GiNaC::numeric(round_sig(v[off + j], 12)) * convex::mono_ex(ms[j], c.xp);
  return e;
}

Terms T(const Ctx& c, const GiNaC::ex& e) { return convex::terms_of(e, c.xp); }

// (a): beta and mu for V fixed; mu of degree 2k + 2 - deg V.
bool beta_step(const Ctx& c, const GiNaC::ex& V, double& beta, GiNaC::ex& mu) {
  // mu without constant or linear terms: no square of the basis (monomials with a state) makes them
  const auto mmu = convex::monomials(static_cast<int>(c.xp.size()), 2, std::max(2, 2 * c.k + 2 - c.degree));
  const GiNaC::ex sk = norm_power(c.x, c.k);
  SosCon con{"beta step", {T(c, sk * c.q), {}}, {}, {}};
  con.p.c[0] = T(c, -sk);
  for (std::size_t j = 0; j < mmu.size(); ++j) con.p.c[j + 1] = T(c, -convex::mono_ex(mmu[j], c.xp) * (1 - V));
  con.basis = basis_for(con.p, {}, c.cl.pr.n());
  Program p;
  p.vars = mmu.size() + 1;
  p.objective[0] = 1;
  p.cons.push_back(con);
  const Solution s = solve(p);
  if (!s.ok()) return false;
  beta = s.v[0];
  mu = from_doubles(c, mmu, s.v, 1);
  if (!(beta > 0)) return false;
  Program m;  // an interior mu: beta fixed a little below its optimum, the margin maximised
  SosCon cm = con;
  cm.p.c.clear();
  for (const auto& [mono, v] : T(c, -sk * GiNaC::numeric(round_sig(beta * (1 - kBack), 12)))) cm.p.c0[mono] += v;
  for (std::size_t j = 0; j < mmu.size(); ++j) cm.p.c[j] = con.p.c.at(j + 1);
  m.vars = mmu.size();
  m.margin = true;
  m.cons.push_back(cm);
  const Solution si = solve(m);
  if (si.ok() && si.t > 0) mu = from_doubles(c, mmu, si.v, 0);
  return true;
}

// sum_{k=1}^{degree/2} (x'x)^k: V minus eps times this SOS keeps V's Gram
// matrix positive definite on every monomial of degree 1 .. degree/2.
GiNaC::ex v_floor(const Ctx& c) {
  GiNaC::ex s = 0;
  for (int k = 1; k <= c.degree / 2; ++k) s += norm_power(c.x, k);
  return s;
}

// (b): V and beta for lambda, mu fixed.
bool v_step(const Ctx& c, const GiNaC::ex& lambda, const GiNaC::ex& mu, GiNaC::ex& V, double& beta) {
  const GiNaC::ex sd = norm_power(c.x, c.d), sk = norm_power(c.x, c.k), xx = norm_power(c.x, 1);
  SosCon c1{"(R1) at level 1", {T(c, -sd), {}}, {}, c.mult1}, c2{"beta", {T(c, sk * c.q - mu), {}}, {}, {}},
      c3{"V - eps sum_k (x'x)^k", {T(c, -kEps * v_floor(c)), {}}, {}, {}}, c4{"-V'_2 - eps x'x", {T(c, -kEps * xx), {}}, {}, c.mult4};
  c2.p.c[0] = T(c, -sk);
  for (std::size_t j = 0; j < c.mv.size(); ++j) {
    const GiNaC::ex m = convex::mono_ex(c.mv[j], c.xp), md = vdot(m, c.cl.F, c.x);
    c1.p.c[j + 1] = T(c, sd * m + lambda * md);
    c2.p.c[j + 1] = T(c, mu * m);
    c3.p.c[j + 1] = T(c, m);
    c4.p.c[j + 1] = T(c, -homogeneous_part(md, c.x, 2));
  }
  Program p;
  p.vars = c.mv.size() + 1;
  p.objective[0] = 1;
  for (SosCon* con : {&c1, &c2, &c3, &c4}) con->basis = basis_for(con->p, con->mult, c.cl.pr.n()), p.cons.push_back(*con);
  const Solution s = solve(p);
  if (!s.ok()) std::printf("V-s iteration: stopped: %s\n", unsolved_text(s, "the V step").c_str());
  if (!s.ok() || !(s.v[0] > 0)) return false;
  beta = s.v[0];
  V = from_doubles(c, c.mv, s.v, 1);
  return true;
}

// V rounded to 8 significant digits, tiny terms dropped: what is certified.
GiNaC::ex rounded(const Ctx& c, const GiNaC::ex& V) {
  const Terms t = T(c, V);
  double mx = 0;
  for (const auto& [m, v] : t) mx = std::max(mx, std::abs(cln::double_approx(v)));
  GiNaC::ex out = 0;
  for (const auto& [m, v] : t)
    if (std::abs(cln::double_approx(v)) > 1e-6 * mx) out += GiNaC::numeric(round_sig(cln::double_approx(v), 8)) * convex::mono_ex(m, c.xp);
  return out;
}

}  // namespace

Search search_V(const ClosedLoop& cl, const GiNaC::ex& V0, int degree, int iterations, int d, const std::string& shape) {
  Ctx c{cl, cl.x(), cl.xp(), shape.empty() ? V0 : parse_V(cl, shape, "--shape"), degree, 0, degree / 2, {}, {}, {}};
  if (!quadratic_matrix(c.q, c.x, cl.pr.p).size() || !convex::ldl_definiteness(quadratic_matrix(c.q, c.x, cl.pr.p)).pd)
    throw InputError("--shape: q must be a positive-definite quadratic form in the states");
  for (const auto& m : convex::monomials(static_cast<int>(c.xp.size()), 2, degree))
    if (std::all_of(m.begin() + static_cast<long>(cl.pr.n()), m.end(), [](int e) { return e == 0; })) c.mv.push_back(m);
  Search out;
  GiNaC::ex Vt = 0;  // a template V of the degree: the degrees of (R1)
  for (const auto& m : c.mv) Vt += convex::mono_ex(m, c.xp);
  c.d = d ? d : default_d(cl, Vt) + 1;  // one more than the degrees need: lambda not a constant
  out.d = c.d;
  c.mult1 = box_multipliers(cl.pr, 2 * c.d + degree);
  c.mult4 = box_multipliers(cl.pr, 3);
  GiNaC::ex V = V0;
  double best = -1, last = -1;
  int stale = 0;
  int rounds = 0;
  for (int it = 0; it < iterations; ++it) {
    const LevelOpt L = optimise_level(cl, V, it == 0 ? default_d(cl, V) : c.d, kBack, it == 0 ? 0 : 1);
    if (!L.ok || !(L.gamma > 0)) {
      std::printf("V-s iteration %d: stopped at (R1): %s\n", it + 1, L.ok ? "gamma not positive" : L.why.c_str());
      break;
    }
    V = GiNaC::expand(V / GiNaC::numeric(round_sig(L.gamma, 12)));
    GiNaC::ex lambda = 0;
    const auto lm = lambda_monomials(cl, V, it == 0 ? default_d(cl, V) : c.d);
    for (std::size_t j = 0; j < lm.size(); ++j) lambda += GiNaC::numeric(round_sig(L.lambda[j], 12)) * convex::mono_ex(lm[j], c.xp);
    double beta = 0;
    GiNaC::ex mu;
    if (!beta_step(c, V, beta, mu)) {
      std::printf("V-s iteration %d: stopped at the beta step (not solved)\n", it + 1);
      break;
    }
    ++rounds;
    std::printf("V-s iteration %d: beta = %.6g (degree %d)\n", it + 1, beta, high_degree(V, c.x));
    if (beta > kBetaMax) break;  // beta at the variables' bound: the step is not to be trusted
    if (beta > best) best = beta, out.candidates.insert(out.candidates.begin(), rounded(c, V)), out.beta.push_back(beta);
    // two rounds in a row without a relative gain of 1e-3: the first V step of a
    // higher degree starts from the quadratic V and often gains nothing yet
    stale = last > 0 && beta < last * (1 + 1e-3) ? stale + 1 : 0;
    if (stale >= 2) break;
    last = beta;
    if (it == 0 && degree > 2) {  // the first (R1) has V0's degrees: lambda padded with zeros is valid for d
      const int d0 = default_d(cl, V);
      if (d0 != c.d) lambda = GiNaC::expand(lambda * norm_power(c.x, c.d - d0));
    }
    GiNaC::ex Vn;
    double bn = 0;
    if (!v_step(c, lambda, mu, Vn, bn)) break;
    V = Vn;
  }
  if (best <= 0) throw NotEstablished("the V-s iteration found no iterate (the first (R1) or beta step was not solved)");
  out.V = out.candidates.front();
  out.how = fmt::format("V-s iteration: degree {}, {} round(s), beta {:.6g}", degree, rounds, best);
  return out;
}

}  // namespace tfgen::roa

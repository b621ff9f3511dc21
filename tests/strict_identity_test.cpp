// The certificate of every strict-feedback controller (spec section 3):
//   V = 1/2 sum z_i^2 + 1/2 theta_tilde' Gamma^-1 theta_tilde,
//   dV/dt = -sum (c_i + kappa_i |w_i|^2) z_i^2,
// with dz/dt from the TRUE plant (spec section 1: f, phi, beta of the file,
// a true theta) and the laws u, theta_hat' = Gamma tau_n, the reference
// derivatives yr[j]' = yr[j+1]. The time derivative is taken by the dual
// numbers of strict_support.hpp (not Dag::diff): exactly in rationals for
// every rational problem, in CLN at 60 digits (to 1e-40) for the others,
// at seeded points; and symbolically (GiNaC, normal to 0) for two problems.
// A design with one term of alpha_2 dropped must fail it.
#include "emit/to_ginac.hpp"
#include "strict_support.hpp"

#include <catch2/catch.hpp>
#include <cln/float_io.h>
#include <cln/real_io.h>
#include <cln/rational_ring.h>

#include <cstdio>
#include <sstream>

using namespace tfgen;
using namespace tfgen::strict;
using namespace strict_test;

namespace {

// x = A^-1 b by Gauss elimination (A symmetric positive definite: no pivoting needed).
template <class T>
std::vector<T> solve(std::vector<std::vector<T>> A, std::vector<T> b) {
  const std::size_t p = b.size();
  for (std::size_t k = 0; k < p; ++k)
    for (std::size_t i = k + 1; i < p; ++i) {
      const T m = A[i][k] / A[k][k];
      for (std::size_t j = k; j < p; ++j) A[i][j] = A[i][j] - m * A[k][j];
      b[i] = b[i] - m * b[k];
    }
  std::vector<T> x(p);
  for (std::size_t i = p; i-- > 0;) {
    T s = b[i];
    for (std::size_t j = i + 1; j < p; ++j) s = s - A[i][j] * x[j];
    x[i] = s / A[i][i];
  }
  return x;
}

// GiNaC's value of e at the point (exact for rational e; 70 digits otherwise).
cln::cl_R ginac_value(const GiNaC::ex& e, const GiNaC::exmap& at, bool exact) {
  GiNaC::ex v = e.subs(at);
  if (!exact) v = v.evalf();
  REQUIRE(GiNaC::is_a<GiNaC::numeric>(v));
  const GiNaC::numeric num = GiNaC::ex_to<GiNaC::numeric>(v);
  REQUIRE(num.is_real());
  return cln::the<cln::cl_R>(num.to_cl_N());
}

struct Residual {
  cln::cl_R value, scale;  // dV/dt + sum (c_i + kappa_i |w_i|^2) z_i^2, and the size of its terms
};

// The identity at one point, in exact rationals (`exact`) or CLN floats of 60 digits.
Residual residual(const Problem& pr, Design& d, const ExactPoint& pt, bool exact, const cln::cl_RA& yr_next) {
  const std::size_t n = d.n, p = d.p, n_in = d.unit.slots().in.size();
  Elementary<cln::cl_R> fns;
  fns.precision = cln::float_format(60);
  const auto leaf = [&](std::uint32_t v) -> cln::cl_R {
    return v < n_in ? cln::cl_R(pt.in[v]) : cln::cl_R(pt.par[v - Slots::kParamBase]);
  };
  const auto rat = [](const Rational& r) { return cln::cl_R(r); };
  // The laws and w_i at the point.
  std::vector<NodeId> roots = d.unit.outputs();
  for (const auto& w : d.w)
    for (const auto& e : w) roots.push_back(e.id());
  const std::vector<cln::cl_R> val = evaluate<cln::cl_R>(d.unit.dag(), roots, leaf, rat, fns);
  const cln::cl_R u = val[0];
  const std::vector<cln::cl_R> th_dot(val.begin() + 1, val.begin() + 1 + static_cast<long>(p));
  // The true plant (spec section 1), from the file's expressions through GiNaC.
  GiNaC::Digits = 70;
  GiNaC::exmap at;
  for (std::size_t i = 0; i < n; ++i) at[pr.x[i]] = GiNaC::numeric(pt.in[i]);
  std::vector<cln::cl_R> xdot(n);
  for (std::size_t i = 0; i < n; ++i) {
    cln::cl_R s = ginac_value(pr.f[i], at, exact);
    s = s + (i + 1 < n ? cln::cl_R(pt.in[i + 1]) : ginac_value(pr.beta, at, exact) * u);
    for (std::size_t a = 0; a < p; ++a) s = s + ginac_value(pr.phi[i][a], at, exact) * cln::cl_R(pt.theta[a]);
    xdot[i] = s;
  }
  // dz_i/dt along it: x_k' = xdot_k, yr[j]' = yr[j+1], theta_hat' = Gamma tau_n, parameters constant.
  using D = Dual<cln::cl_R>;
  const auto dleaf = [&](std::uint32_t v) -> D {
    if (v < n) return {cln::cl_R(pt.in[v]), xdot[v]};
    if (v < 2 * n + 1) return {cln::cl_R(pt.in[v]), v < 2 * n ? cln::cl_R(pt.in[v + 1]) : cln::cl_R(yr_next)};
    if (v < n_in) return {cln::cl_R(pt.in[v]), th_dot[v - (2 * n + 1)]};
    return {cln::cl_R(pt.par[v - Slots::kParamBase]), 0};
  };
  std::vector<NodeId> zs;
  for (const auto& z : d.z) zs.push_back(z.id());
  const DualElementary<cln::cl_R, Elementary<cln::cl_R>> dfns{fns};
  const std::vector<D> z = evaluate<D>(d.unit.dag(), zs, dleaf, [](const Rational& r) { return D{r, 0}; }, dfns);
  // dV/dt = sum z_i z_i' - theta_tilde' Gamma^-1 theta_hat'
  std::vector<std::vector<cln::cl_R>> G(p, std::vector<cln::cl_R>(p));
  for (std::size_t a = 0; a < p; ++a)
    for (std::size_t b = 0; b < p; ++b) G[a][b] = pt.Gamma[a][b];
  const std::vector<cln::cl_R> Ginv_thdot = solve(G, th_dot);
  Residual r{0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    cln::cl_R w2 = 0;
    for (std::size_t a = 0; a < p; ++a) w2 = w2 + val[1 + p + n + i * p + a] * val[1 + p + n + i * p + a];
    const cln::cl_R gain = cln::cl_R(pt.par[i]) + (pr.damping ? cln::cl_R(pt.par[n + i]) * w2 : cln::cl_R(0));
    r.value = r.value + z[i].v * z[i].d + gain * z[i].v * z[i].v;
    r.scale = r.scale + cln::abs(z[i].v * z[i].d) + gain * z[i].v * z[i].v;
  }
  for (std::size_t a = 0; a < p; ++a) {
    const cln::cl_R t = (cln::cl_R(pt.theta[a]) - cln::cl_R(pt.in[2 * n + 1 + a])) * Ginv_thdot[a];
    r.value = r.value - t;
    r.scale = r.scale + cln::abs(t);
  }
  return r;
}

std::string str(const cln::cl_R& x) {
  std::ostringstream s;
  s << cln::double_approx(x);
  return s.str();
}

// At `points` seeded points: the largest |residual| / scale (0 when exactly 0).
double worst_residual(const std::string& file, int points, const DesignOptions& opt = {}) {
  const Problem pr = load(file);
  Design d = design(pr, opt);
  const bool exact = is_rational(pr);
  std::mt19937_64 rng(15);
  double worst = 0;
  for (int k = 0; k < points; ++k) {
    const ExactPoint pt = exact_point(rng, d);
    const Residual r = residual(pr, d, pt, exact, rand_rational(rng, -8, 8));
    if (exact) {
      // Exact rationals: the identity holds or it does not.
      INFO(file << " point " << k << ": residual " << str(r.value));
      if (!cln::zerop(r.value)) worst = std::max(worst, cln::double_approx(cln::abs(r.value) / (r.scale + 1)));
      REQUIRE(cln::instanceof(r.value, cln::cl_RA_ring));  // no float crept in
    } else {
      worst = std::max(worst, cln::double_approx(cln::abs(r.value) / (r.scale + 1)));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("strict: the Lyapunov identity of spec section 3 at seeded points, every problem", "[strict][identity]") {
  for (const auto& file : kProblems) {
    const bool exact = is_rational(load(file));
    const double worst = worst_residual(file, exact ? 12 : 20);
    std::printf("identity %-36s %s: worst |dV/dt + sum gain z^2| / scale = %.3e\n", file.c_str(),
                exact ? "exact rationals" : "CLN 60 digits  ", worst);
    INFO(file);
    if (exact) CHECK(worst == 0);
    else CHECK(worst <= 1e-40);
  }
}

TEST_CASE("strict: a design with the tuning term of alpha_2 dropped fails the identity", "[strict][identity]") {
  DesignOptions broken;
  broken.drop_tuning_term_of_alpha = 2;
  for (const char* file : {"examples/strict/kkk_x1sq.json", "tests/strict/n5_elementary.json",
                           "tests/strict/n4_rational_p3.json"}) {
    const double worst = worst_residual(file, 6, broken);
    std::printf("identity, broken design, %-32s worst %.3e\n", file, worst);
    INFO(file);
    CHECK(worst > 1e-20);  // the identity's tolerance is 1e-40 (exact: 0)
  }
}

// The identity as an identity: every slot, the true theta and the gains are
// symbols (Gamma symmetric), dz/dt by GiNaC's diff, the residual brought to 0 by normal().
TEST_CASE("strict: the identity symbolically, kkk_x1sq and n2_poly_damped", "[strict][identity]") {
  for (const char* file : {"examples/strict/kkk_x1sq.json", "tests/strict/n2_poly_damped.json"}) {
    const Problem pr = load(file);
    Design d = design(pr);
    const std::size_t n = d.n, p = d.p;
    const Slots& S = d.unit.slots();
    std::vector<GiNaC::symbol> in, par;
    for (const auto& s : S.in) in.emplace_back(s);
    for (const auto& s : S.par) par.emplace_back(s);
    const auto gamma_index = [&](std::size_t a, std::size_t b) {  // Gamma[b][a] is Gamma[a][b]
      return n + d.kappa.size() + std::min(a, b) * p + std::max(a, b);
    };
    const auto symbol = [&](std::uint32_t v) -> GiNaC::ex {
      if (S.is_input(v)) return in[v];
      const std::size_t j = v - Slots::kParamBase;
      if (j >= n + d.kappa.size()) {
        const std::size_t k = j - n - d.kappa.size();
        return par[gamma_index(k / p, k % p)];
      }
      return par[j];
    };
    ToGinac to(d.unit.dag(), symbol);
    const GiNaC::ex u = to(d.u.id());
    std::vector<GiNaC::symbol> theta;
    for (std::size_t a = 0; a < p; ++a) theta.emplace_back("theta_true" + std::to_string(a + 1));
    GiNaC::exmap xs;  // the file's states are the slots x[i]
    for (std::size_t i = 0; i < n; ++i) xs[pr.x[i]] = in[i];
    std::vector<GiNaC::ex> xdot(n), thdot(p);
    for (std::size_t i = 0; i < n; ++i) {  // spec section 1 with the true theta
      GiNaC::ex e = (i + 1 < n ? GiNaC::ex(in[i + 1]) : pr.beta.subs(xs) * u) + pr.f[i].subs(xs);
      for (std::size_t a = 0; a < p; ++a) e += pr.phi[i][a].subs(xs) * theta[a];
      xdot[i] = e;
    }
    for (std::size_t a = 0; a < p; ++a) thdot[a] = to(d.theta_hat_dot[a].id());
    GiNaC::matrix G(p, p);
    for (std::size_t a = 0; a < p; ++a)
      for (std::size_t b = 0; b < p; ++b) G(a, b) = par[gamma_index(a, b)];
    const GiNaC::matrix Ginv = G.inverse();
    GiNaC::ex Vdot = 0, target = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const GiNaC::ex z = to(d.z[i].id());
      GiNaC::ex zdot = 0;
      for (std::size_t k = 0; k < n; ++k) zdot += z.diff(in[k]) * xdot[k];
      for (std::size_t j = 0; j < n; ++j) zdot += z.diff(in[n + j]) * in[n + j + 1];
      for (std::size_t a = 0; a < p; ++a) zdot += z.diff(in[2 * n + 1 + a]) * thdot[a];
      Vdot += z * zdot;
      GiNaC::ex w2 = 0;
      for (std::size_t a = 0; a < p; ++a) w2 += GiNaC::pow(to(d.w[i][a].id()), 2);
      target -= (par[i] + (pr.damping ? par[n + i] * w2 : 0)) * z * z;
    }
    for (std::size_t a = 0; a < p; ++a)
      for (std::size_t b = 0; b < p; ++b) Vdot -= (theta[a] - in[2 * n + 1 + a]) * Ginv(a, b) * thdot[b];
    const GiNaC::ex r = GiNaC::normal(GiNaC::expand(Vdot - target));
    std::printf("identity symbolically %-32s: normal(dV/dt + sum gain z^2) = %s\n", file, r.is_zero() ? "0" : "nonzero");
    INFO(file);
    CHECK(r.is_zero());
  }
}

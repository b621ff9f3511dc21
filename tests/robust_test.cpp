// The robust design (spec section 4, issue 5): the compiled eval against a
// 50-digit CLN evaluation of the DAG at points in all three regions of the
// switching σ-modification, and the exact Lyapunov identity in its robust
// form,
//   V̇ = [ideal right-hand side] − g_0 sgn(b_m) b̂_m (ẏ_r + ᾱ_1)² z_1²
//        (b_m when ρ = 1) + σ_θ θ̃ᵀθ̂ + |b_m| σ_ρ ρ̃ ρ̂,
// along the true closed loop, in exact rational arithmetic with the real
// switching σ (not a stand-in): θ̂ is drawn on a sphere of rational radius
// (inverse stereographic projection of a rational point), so ‖θ̂‖, 1/‖θ̂‖ and
// σ^{(k)}(‖θ̂‖) are all rational and the residual must be exactly zero.
// σ and its derivatives are computed from their own definition,
// S_r' = (2r+1)!/(r!)² t^r (1 − t)^r, not from the generator's code
// (robust_support.hpp).
#include "robust_cases.hpp"
#include "robust_support.hpp"

#include "emit/evaluate.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>
#include <cln/float.h>
#include <cln/real.h>

#include <cstdio>

using namespace tfgen;
using namespace tfgen_test;

TEST_CASE("robust design: compiled eval matches CLN-50 in all three sigma regions", "[robust]") {
  for (const RobustCase& rc : kRobustCases) {
    const Spec spec = make_spec(rc.n, rc.rho, rc.known, DesignKind::Robust, "");
    const auto D = derive(spec);
    const Layout& L = D->layout;
    REQUIRE(static_cast<int>(L.in.size()) == rc.n_in);
    REQUIRE(static_cast<int>(L.par.size()) == rc.n_par);
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> U(-1.0, 1.0), pos(0.5, 1.5);
    double worst = 0;
    int regions[3][3] = {};
    for (int trial = 0; trial < 90; ++trial) {
      std::vector<double> in(L.in.size()), par(L.par.size());
      for (auto& x : in) x = U(rng);
      in[L.rho_hat()] = (trial % 2 ? -1 : 1) * pos(rng);
      for (auto& x : par) x = pos(rng);
      for (int i = 0; i < L.q; ++i)
        for (int j = 0; j < L.q; ++j) par[L.slot(L.Gamma(i + 1, j + 1))] = i == j ? pos(rng) : 0.0;
      par[L.slot(L.sgn_b())] = trial % 3 ? 1.0 : -1.0;
      // Region 0: s < M, 1: M < s < 2M, 2: s > 2M, for θ̂ and for ρ̂.
      double s2 = 0;
      for (int j = 1; j <= L.q; ++j) s2 += in[L.theta_hat(j)] * in[L.theta_hat(j)];
      const double s = std::sqrt(s2), sr = std::fabs(in[L.rho_hat()]);
      const int rt = trial % 3, rr = (trial / 3) % 3;
      const double ft[3] = {1.3, 0.7, 0.4}, fr[3] = {1.3, 0.7, 0.4};
      par[L.slot(L.M_theta())] = s * ft[rt];
      par[L.slot(L.M_rho())] = sr * fr[rr];
      // Count the regions actually reached, as the generated code sees them.
      ++regions[region(s, par[L.slot(L.M_theta())])][region(sr, par[L.slot(L.M_rho())])];
      std::vector<double> out(L.out.size());
      rc.eval(in.data(), par.data(), out.data());
      std::vector<F> inF, parF;
      for (double x : in) inF.push_back(fl(x));
      for (double x : par) parF.push_back(fl(x));
      F s2F = fl(0.0);
      for (int j = 1; j <= L.q; ++j) s2F = s2F + inF[L.theta_hat(j)] * inF[L.theta_hat(j)];
      const std::vector<F> aux = aux_values(L, inF, parF, D->sigma_smoothness, F(cln::sqrt(s2F)));
      const auto ref = evaluate<F>(
          *D->dag, D->out,
          [&](std::uint32_t v) {
            if (L.is_input(v)) return inF[v];
            if (L.is_aux(v)) return aux[v - L.in.size()];
            return parF[v - Layout::kParamBase];
          },
          [](const Rational& r) { return fl(r); });
      for (std::size_t i = 0; i < out.size(); ++i) {
        REQUIRE(std::isfinite(out[i]));
        const double r = cln::double_approx(ref[i]);
        const double e = cln::double_approx(cln::abs(ref[i] - fl(out[i])));
        worst = std::max(worst, e / std::max(1.0, std::fabs(r)));
      }
    }
    for (auto& row : regions)
      for (int c : row) CHECK(c > 0);  // every pair of σ regions was visited
    std::printf("robust eval vs CLN-50: %-10s worst error %.3e (relative to max(1, |out|))\n", rc.id, worst);
    INFO("case " << rc.id);
    CHECK(worst < 1e-12);
  }
}

// V̇ − right-hand side at one random state of the true closed loop, exact;
// *scale_out gets the size of the terms (to show how large a miss is).
// M_θ = f_θ ‖θ̂‖ and M_ρ = f_ρ |ρ̂| place the state in a σ region of each law:
// f > 1: σ = 0; 1/2 < f < 1: the connecting polynomial; f < 1/2: σ = σ_s.
Rational robust_residual(const Spec& spec, std::uint64_t seed, double* scale_out, Fault fault = Fault::None,
                         const Rational& f_theta = Rational(7) / 10, const Rational& f_rho = Rational(7) / 10) {
  using Q = Rational;
  const auto D = derive(spec, fault);
  const Layout& L = D->layout;
  const int n = L.n, m = L.m, rho = L.rho, q = L.q, r = D->sigma_smoothness;
  std::mt19937_64 rng(seed);
  const auto R = [&](int lo8, int hi8) { return rand_rational(rng, lo8, hi8); };
  std::vector<Q> theta(spec.theta_size());
  for (int i = 0; i < spec.theta_size(); ++i) {
    if (auto it = spec.known.find(i); it != spec.known.end()) theta[i] = it->second;
    else do theta[i] = R(-16, 16); while (i == 0 && cln::zerop(theta[i]));
  }
  const auto a = [&](int i) { return theta[m + 1 + (n - 1 - i)]; };
  const auto b = [&](int j) { return theta[m - j]; };
  const Q b_m = theta[0];
  std::vector<Q> in(L.in.size()), par(L.par.size(), Q(0)), x(n), k(n), eta(n), lambda(n);
  for (auto& v : x) v = R(-16, 16);
  in[L.y()] = x[0];
  for (int j = 0; j <= rho; ++j) in[L.yr(j)] = R(-16, 16);
  const Q yr_next = R(-16, 16);
  for (int i = 0; i < n; ++i) {
    in[L.eta(i + 1)] = eta[i] = R(-16, 16);
    in[L.lambda(i + 1)] = lambda[i] = R(-16, 16);
    par[L.slot(L.k(i + 1))] = k[i] = R(4, 24);
  }
  // θ̂ = radius · (2t, |t|² − 1)/(|t|² + 1): a rational point of rational norm.
  const Q radius = R(8, 64);
  {
    std::vector<Q> t(q - 1);
    Q t2 = 0;
    for (auto& ti : t) ti = R(-16, 16), t2 = t2 + ti * ti;
    for (int i = 0; i + 1 < q; ++i) in[L.theta_hat(i + 1)] = radius * 2 * t[i] / (t2 + 1);
    in[L.theta_hat(q)] = radius * (t2 - 1) / (t2 + 1);
  }
  in[L.rho_hat()] = R(2, 16);
  std::vector<Q> c(rho + 1), d(rho + 1);
  for (int i = 1; i <= rho; ++i) {
    par[L.slot(L.c(i))] = c[i] = R(2, 16);
    par[L.slot(L.d(i))] = d[i] = R(2, 16);
  }
  std::vector<Q> Gdiag(q);
  for (int i = 0; i < q; ++i) par[L.slot(L.Gamma(i + 1, i + 1))] = Gdiag[i] = R(2, 16);
  const Q gamma = par[L.slot(L.gamma())] = R(2, 16);
  const Q sgn_b = par[L.slot(L.sgn_b())] = cln::minusp(b_m) ? Q(-1) : Q(1);
  const Q g0 = par[L.slot(L.g0())] = R(2, 16);
  par[L.slot(L.sigma_s_theta())] = R(2, 16);
  par[L.slot(L.sigma_s_rho())] = R(2, 16);
  Q s2 = Q(0);
  for (int j = 1; j <= q; ++j) s2 = s2 + in[L.theta_hat(j)] * in[L.theta_hat(j)];
  const Q s = radius;
  REQUIRE(s2 == s * s);
  par[L.slot(L.M_theta())] = s * f_theta;
  par[L.slot(L.M_rho())] = cln::abs(in[L.rho_hat()]) * f_rho;
  const std::vector<Q> aux = aux_values(L, in, par, r, s);
  const auto value = [&](std::uint32_t v) {
    if (L.is_input(v)) return in[v];
    if (L.is_aux(v)) return aux[v - L.in.size()];
    return par[v - Layout::kParamBase];
  };
  const auto outs = evaluate<Q>(*D->dag, D->out, value, [](const Rational& x0) { return x0; });
  const Q u = outs[0];
  const std::vector<Q> theta_hat_dot(outs.begin() + 1, outs.begin() + 1 + q);
  const Q rho_hat_dot = outs[1 + q];
  const std::vector<Q> eta_dot(outs.begin() + 2 + q, outs.begin() + 2 + q + n);
  const std::vector<Q> lambda_dot(outs.begin() + 2 + q + n, outs.begin() + 2 + q + 2 * n);
  std::vector<Q> x_dot(n);
  const Q y = x[0];
  for (int i = 0; i < n; ++i) {
    x_dot[i] = (i + 1 < n ? x[i + 1] : Q(0)) - a(n - 1 - i) * y;
    if (i >= rho - 1) x_dot[i] = x_dot[i] + b(m - (i - (rho - 1))) * u;
  }
  const auto A0 = [&](const std::vector<Q>& v) {
    std::vector<Q> rr(n);
    for (int i = 0; i < n; ++i) rr[i] = (i + 1 < n ? v[i + 1] : Q(0)) - k[i] * v[0];
    return rr;
  };
  const auto x_hat = [&](const std::vector<Q>& et, const std::vector<Q>& la) {
    std::vector<Q> rr(n, Q(0)), Ae = et, Al = la;
    for (int i = 0; i <= n; ++i) {
      const Q ai = i < n ? a(i) : Q(1);
      for (int l = 0; l < n; ++l) rr[l] = rr[l] - ai * Ae[l];
      if (i <= m)
        for (int l = 0; l < n; ++l) rr[l] = rr[l] + b(i) * Al[l];
      Ae = A0(Ae);
      Al = A0(Al);
    }
    return rr;
  };
  const auto xh = x_hat(eta, lambda);
  Q eps_sq = Q(0);
  std::vector<Q> eps(n);
  for (int i = 0; i < n; ++i) eps[i] = x[i] - xh[i], eps_sq = eps_sq + eps[i] * eps[i];
  const Q eps2 = n >= 2 ? eps[1] : Q(0);
  // Rates of the inputs, and of the function variables by the chain rule
  // through ‖θ̂‖ and |ρ̂| (their definition, independent of the design).
  Q s_dot = Q(0);
  for (int j = 1; j <= q; ++j) s_dot = s_dot + in[L.theta_hat(j)] * theta_hat_dot[j - 1];
  s_dot = s_dot / s;
  const Q sr_dot = cln::minusp(in[L.rho_hat()]) ? Q(-rho_hat_dot) : rho_hat_dot;
  const auto tangent = [&](std::uint32_t v) -> Q {
    if (L.is_aux(v)) {
      const std::size_t i = v - L.in.size();
      if (i <= static_cast<std::size_t>(rho)) {
        return sigma_k(s, par[L.slot(L.M_theta())], par[L.slot(L.sigma_s_theta())], r, static_cast<int>(i) + 1) * s_dot;
      }
      if (i == static_cast<std::size_t>(rho + 1)) return -s_dot / (s * s);
      if (i <= static_cast<std::size_t>(2 * rho + 2))
        return sigma_k(cln::abs(in[L.rho_hat()]), par[L.slot(L.M_rho())], par[L.slot(L.sigma_s_rho())], r,
                       static_cast<int>(i - (rho + 2)) + 1) * sr_dot;
      return Q(0);
    }
    if (!L.is_input(v)) return Q(0);
    if (v == L.y()) return x_dot[0];
    for (int j = 0; j <= rho; ++j)
      if (v == L.yr(j)) return j < rho ? in[L.yr(j + 1)] : yr_next;
    for (int i = 1; i <= n; ++i) {
      if (v == L.eta(i)) return eta_dot[i - 1];
      if (v == L.lambda(i)) return lambda_dot[i - 1];
    }
    for (int i = 1; i <= q; ++i)
      if (v == L.theta_hat(i)) return theta_hat_dot[i - 1];
    return rho_hat_dot;
  };
  std::vector<NodeId> roots;
  for (int i = 1; i <= rho; ++i) roots.push_back(D->z[i].id());
  for (int i = 1; i <= rho; ++i) roots.push_back(D->w[i].id());
  roots.push_back(D->alpha_bar1.id());
  struct DF {
    Q v, d;
    DF operator+(const DF& o) const { return {v + o.v, d + o.d}; }
    DF operator*(const DF& o) const { return {v * o.v, v * o.d + d * o.v}; }
  };
  const auto duals = evaluate<DF>(
      *D->dag, roots, [&](std::uint32_t v) { return DF{value(v), tangent(v)}; },
      [](const Rational& x0) { return DF{x0, Q(0)}; });
  Q lhs = Q(0), rhs = Q(0), scale = Q(0);
  for (int i = 1; i <= rho; ++i) {
    const DF& z = duals[i - 1];
    const Q w = duals[rho + i - 1].v;
    lhs = lhs + z.v * z.d - eps_sq / (4 * d[i]);
    const Q term = c[i] * z.v * z.v + d[i] * w * w * z.v * z.v + w * z.v * eps2 + eps_sq / (4 * d[i]);
    rhs = rhs - term;
    scale = scale + cln::abs(z.v * z.d) + cln::abs(term);
  }
  std::vector<Q> theta_tilde(q);
  for (int i = 0; i < q; ++i) {
    theta_tilde[i] = theta[D->unknown[i]] - in[L.theta_hat(i + 1)];
    lhs = lhs - theta_tilde[i] * theta_hat_dot[i] / Gdiag[i];  // Γ diagonal here
  }
  const Q rho_tilde = 1 / b_m - in[L.rho_hat()];
  lhs = lhs - cln::abs(b_m) / gamma * rho_tilde * rho_hat_dot;
  // The robust extra terms.
  const Q yab = in[L.yr(1)] + duals[2 * rho].v;
  const Q bm_used = rho == 1 ? b_m : in[L.theta_hat(1)];
  rhs = rhs - g0 * sgn_b * bm_used * yab * yab * duals[0].v * duals[0].v;
  Q th_th = Q(0);
  for (int i = 0; i < q; ++i) th_th = th_th + theta_tilde[i] * in[L.theta_hat(i + 1)];
  rhs = rhs + aux[0] * th_th + cln::abs(b_m) * aux[static_cast<std::size_t>(rho + 2)] * rho_tilde * in[L.rho_hat()];
  *scale_out = cln::double_approx(scale + cln::abs(lhs));
  return lhs - rhs;
}

TEST_CASE("robust design: the exact Lyapunov identity of spec section 4", "[robust]") {
  for (const RobustCase& rc : kRobustCases) {
    const Spec spec = make_spec(rc.n, rc.rho, rc.known, DesignKind::Robust, "");
    // Every pair of σ regions (θ̂ law × ρ̂ law), one random state each.
    const Rational f[3] = {Rational(13) / 10, Rational(7) / 10, Rational(3) / 10};
    std::uint64_t seed = 0;
    for (const Rational& ft : f)
      for (const Rational& fr : f) {
        double scale = 0;
        const Rational res = robust_residual(spec, ++seed, &scale, Fault::None, ft, fr);
        INFO("case " << rc.id << " seed " << seed << ": residual " << cln::double_approx(res) << ", scale " << scale);
        CHECK(cln::zerop(res));
      }
    std::printf("robust Lyapunov identity: %-10s holds exactly at 9 states (all sigma regions)\n", rc.id);
  }
}

TEST_CASE("robust design: the identity rejects a design without Upsilon_2's sigma_rho term", "[robust]") {
  for (const RobustCase& rc : kRobustCases) {
    if (rc.rho < 2) continue;
    const Spec spec = make_spec(rc.n, rc.rho, rc.known, DesignKind::Robust, "");
    double scale = 0;
    const Rational res = robust_residual(spec, 1, &scale, Fault::DropUpsilonRho);
    INFO("case " << rc.id << ": residual " << cln::double_approx(res) << ", scale " << scale);
    CHECK(!cln::zerop(res));  // the correct design: exactly zero
  }
}

#include "design.hpp"

#include <stdexcept>

namespace tfgen {
namespace {

// Σ of a list of expressions as one DAG node (avoids O(k²) partial sums).
Ex sum_of(Dag* g, const Vec& xs) {
  std::vector<std::pair<NodeId, Rational>> terms;
  terms.reserve(xs.size());
  for (const auto& x : xs) terms.emplace_back(x.id(), 1);
  return {g, g->sum(terms)};
}

Ex dot(Dag* g, const Vec& a, const Vec& b) {
  Vec prods;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!a[i].is_zero() && !b[i].is_zero()) prods.push_back(a[i] * b[i]);
  return sum_of(g, prods);
}

}  // namespace

std::unique_ptr<Design> derive(const Spec& spec, Fault fault) {
  if (spec.design != DesignKind::Ideal)
    throw std::logic_error("the robust design is not implemented yet");
  auto D = std::make_unique<Design>(spec);
  Design& d = *D;
  const Layout& L = d.layout;
  Dag* g = d.dag.get();
  const int n = L.n, m = L.m, rho = L.rho, q = L.q;
  const auto V = [&](std::uint32_t v) { return d.var(v); };
  const Ex zero{g, g->zero()};
  const auto C = [&](const Rational& r) { return Ex{g, g->constant(r)}; };

  // Inputs.
  const Ex y = V(L.y()), rho_hat = V(L.rho_hat());
  Vec yr, eta, lambda, theta_hat, k;
  for (int j = 0; j <= rho; ++j) yr.push_back(V(L.yr(j)));
  for (int i = 1; i <= n; ++i) {
    eta.push_back(V(L.eta(i)));
    lambda.push_back(V(L.lambda(i)));
    k.push_back(V(L.k(i)));
  }
  for (int i = 1; i <= q; ++i) theta_hat.push_back(V(L.theta_hat(i)));
  std::vector<Vec> Gamma(q, Vec(q, zero));
  for (int i = 0; i < q; ++i)
    for (int j = 0; j < q; ++j) Gamma[i][j] = V(L.Gamma(i + 1, j + 1));
  const Ex gamma = V(L.gamma()), sgn_b = V(L.sgn_b());
  const auto c = [&](int i) { return V(L.c(i)); };
  const auto dd = [&](int i) { return V(L.d(i)); };
  const auto Gamma_times = [&](const Vec& x) {
    Vec r(q, zero);
    for (int i = 0; i < q; ++i) r[i] = dot(g, Gamma[i], x);
    return r;
  };

  // K-filters (Table 2.1): A0 x = (−k_i x_1 + x_{i+1})_i.
  const auto A0 = [&](const Vec& x) {
    Vec r(n, zero);
    for (int i = 0; i < n; ++i) r[i] = (i + 1 < n ? x[i + 1] : zero) - k[i] * x[0];
    return r;
  };
  std::vector<Vec> A0j_eta{eta};  // A0^j η, j = 0..n
  for (int j = 1; j <= n; ++j) A0j_eta.push_back(A0(A0j_eta.back()));
  std::vector<Vec> v{lambda};  // v_j = A0^j λ, j = 0..m
  for (int j = 1; j <= m; ++j) v.push_back(A0(v.back()));
  const auto row2 = [&](const Vec& x) { return n >= 2 ? x[1] : zero; };  // n = 1: no row 2

  // ω over the full θ = [b_m..b_0, a_{n-1}..a_0] (2.36), ξ_2 = −(A0^n η)_2.
  Vec omega_full;
  for (int i = 0; i <= m; ++i) omega_full.push_back(row2(v[m - i]));
  for (int l = 0; l < n; ++l) {  // a_{n-1-l}: Ξ column −A0^{n-1-l} η
    Ex e = -row2(A0j_eta[n - 1 - l]);
    if (l == 0) e -= y;
    omega_full.push_back(e);
  }
  Vec xi2_terms{-row2(A0j_eta[n])};
  for (int i = 0; i < spec.theta_size(); ++i) {
    if (auto it = spec.known.find(i); it != spec.known.end())
      xi2_terms.push_back(it->second * omega_full[i]);  // known drift ξ_2'
    else
      d.unknown.push_back(i);
  }
  d.xi2 = sum_of(g, xi2_terms);
  for (int i : d.unknown) d.omega.push_back(omega_full[i]);
  d.omega_bar = d.omega;
  d.omega_bar[0] = zero;  // b_m is θ̂'s first entry
  const Vec& omega = d.omega;

  // Step 1 (2.41), (2.48), (2.46), (2.54), (2.55).
  d.z.assign(rho + 1, zero);
  d.alpha.assign(rho + 1, zero);
  d.beta.assign(rho + 1, zero);
  d.w.assign(rho + 1, zero);
  d.tau.assign(rho + 1, Vec(q, zero));
  d.z[1] = y - yr[0];
  d.alpha_bar1 = sum_of(g, {-(c(1) + dd(1)) * d.z[1], -d.xi2, -dot(g, d.omega_bar, theta_hat)});
  d.alpha[1] = rho_hat * d.alpha_bar1;
  d.w[1] = C(-1);
  const Ex yr1_plus_abar = yr[1] + d.alpha_bar1;
  d.rho_hat_dot = -(gamma * sgn_b * yr1_plus_abar * d.z[1]);
  for (int j = 0; j < q; ++j) d.tau[1][j] = omega[j] * d.z[1];
  d.tau[1][0] = rho == 1 ? zero  // ρ = 1: b̂_m is neither used nor adapted (spec 3)
                         : (omega[0] - rho_hat * yr1_plus_abar) * d.z[1];

  // Steps i = 2..ρ.
  const Vec eta_dot = [&] {
    Vec r = A0(eta);
    r[n - 1] += y;
    return r;
  }();
  const Ex y_dot_hat = d.xi2 + dot(g, omega, theta_hat);  // ξ_2 + ωᵀθ̂
  std::vector<Vec> dalpha_dtheta(rho + 1, Vec(q, zero));  // ∂α_i/∂θ̂
  for (int i = 2; i <= rho; ++i) {
    const Ex& a = d.alpha[i - 1];
    for (int j = 0; j < q; ++j) dalpha_dtheta[i - 1][j] = a.diff(L.theta_hat(j + 1));
    d.w[i] = a.diff(L.y());
    d.z[i] = v[m][i - 1] - rho_hat * yr[i - 1] - a;
    for (int j = 0; j < q; ++j) d.tau[i][j] = d.tau[i - 1][j] - d.w[i] * omega[j] * d.z[i];
    if (fault == Fault::DropTauTerm && i == 2) d.tau[i] = d.tau[i - 1];

    // β_i: every known-rate term of α̇_{i-1}, plus k_i v_{m,1}.
    Vec bt{d.w[i] * y_dot_hat};
    for (int l = 1; l <= n; ++l) {
      const Ex da = a.diff(L.eta(l));
      if (!da.is_zero()) bt.push_back(da * eta_dot[l - 1]);
    }
    for (int j = 0; j < rho; ++j) {  // y_r^{(j)} → y_r^{(j+1)}
      const Ex da = a.diff(L.yr(j));
      if (!da.is_zero()) bt.push_back(da * yr[j + 1]);
    }
    if (!a.diff(L.yr(rho)).is_zero()) throw std::logic_error("alpha depends on yr[rho]");
    const Ex kv = k[i - 1] * v[m][0];
    bt.push_back(fault == Fault::FlipBetaFilterTerm && i == 2 ? -kv : kv);
    for (int l = 1; l <= n; ++l) {  // λ̇_l = −k_l λ_1 + λ_{l+1}
      const Ex da = a.diff(L.lambda(l));
      if (da.is_zero()) continue;
      if (l == n) throw std::logic_error("alpha depends on lambda[n]");
      bt.push_back(da * (lambda[l] - k[l - 1] * lambda[0]));
    }
    bt.push_back((yr[i - 1] + a.diff(L.rho_hat())) * d.rho_hat_dot);
    d.beta[i] = sum_of(g, bt);

    // α_i (summary after (2.90)).
    Vec at;
    at.push_back(i == 2 ? -(theta_hat[0] * d.z[1]) : -d.z[i - 1]);
    at.push_back(-((c(i) + dd(i) * d.w[i].pow(2)) * d.z[i]));
    at.push_back(d.beta[i]);
    at.push_back(dot(g, dalpha_dtheta[i - 1], Gamma_times(d.tau[i])));
    const Vec Gamma_omega = Gamma_times(omega);
    for (int j = 2; j <= i - 1; ++j)
      at.push_back(-(dot(g, dalpha_dtheta[j - 1], Gamma_omega) * d.w[i] * d.z[j]));
    d.alpha[i] = sum_of(g, at);
  }

  // Control and update laws.
  const Ex v_m_rho1 = rho + 1 <= n ? v[m][rho] : zero;  // v_{m,ρ+1}
  d.u = d.alpha[rho] - v_m_rho1 + rho_hat * yr[rho];
  d.theta_hat_dot = Gamma_times(d.tau[rho]);
  Vec lambda_dot = A0(lambda);
  lambda_dot[n - 1] += d.u;

  d.out.push_back(d.u.id());
  for (const auto& x : d.theta_hat_dot) d.out.push_back(x.id());
  d.out.push_back(d.rho_hat_dot.id());
  for (const auto& x : eta_dot) d.out.push_back(x.id());
  for (const auto& x : lambda_dot) d.out.push_back(x.id());
  for (int i = 1; i <= rho; ++i) d.out.push_back(d.z[i].id());
  return D;
}

}  // namespace tfgen

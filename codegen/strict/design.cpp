// Spec section 2: the recursion for i = 1 .. n on the DAG, derivatives by
// the DAG's memoised chain rule.
#include "strict/design.hpp"

#include "emit/from_ginac.hpp"

#include <fmt/format.h>

namespace tfgen::strict {
namespace {

using Vec = std::vector<Ex>;

// The slots, in the contract's order (problem.hpp: x, yr, theta_hat are DAG variables 0 ..).
void add_slots(Design& d, bool damping) {
  Unit& U = d.unit;
  for (std::size_t i = 1; i <= d.n; ++i) d.x.push_back(U.input(fmt::format("x[{}]", i)));
  for (std::size_t j = 0; j <= d.n; ++j) d.yr.push_back(U.input(fmt::format("yr[{}]", j)));
  for (std::size_t a = 1; a <= d.p; ++a) d.theta_hat.push_back(U.input(fmt::format("theta_hat[{}]", a)));
  for (std::size_t i = 1; i <= d.n; ++i) d.c.push_back(U.parameter(fmt::format("c[{}]", i)));
  if (damping)
    for (std::size_t i = 1; i <= d.n; ++i) d.kappa.push_back(U.parameter(fmt::format("kappa[{}]", i)));
  d.Gamma.assign(d.p, {});
  for (std::size_t a = 0; a < d.p; ++a)
    for (std::size_t b = 0; b < d.p; ++b) d.Gamma[a].push_back(U.parameter(fmt::format("Gamma[{}][{}]", a + 1, b + 1)));
}

// f_i, phi_i and beta of the problem as DAG nodes in x[1..n].
void add_plant(Design& d, const Problem& pr) {
  std::vector<std::pair<GiNaC::symbol, std::uint32_t>> vars;
  for (std::size_t i = 0; i < d.n; ++i) vars.emplace_back(pr.x[i], d.unit.slots().in_var(i));
  Dag& g = d.unit.dag();
  const auto node = [&](const GiNaC::ex& e) { return Ex(&g, from_ginac(g, e, vars)); };
  for (std::size_t i = 0; i < d.n; ++i) {
    d.f.push_back(node(pr.f[i]));
    d.phi.emplace_back();
    for (const auto& e : pr.phi[i]) d.phi[i].push_back(node(e));
  }
  d.beta_of.push_back(node(pr.beta));
}

Ex dot(const Vec& a, const Vec& b) {
  Ex s = a.at(0) * b.at(0);
  for (std::size_t k = 1; k < a.size(); ++k) s += a[k] * b[k];
  return s;
}

Vec times(const std::vector<Vec>& M, const Vec& v) {
  Vec out;
  for (const auto& row : M) out.push_back(dot(row, v));
  return out;
}

// The gradient of e with respect to theta_hat.
Vec d_theta_hat(const Design& d, const Ex& e) {
  Vec g;
  for (std::size_t a = 0; a < d.p; ++a) g.push_back(e.diff(static_cast<std::uint32_t>(2 * d.n + 1 + a)));
  return g;
}

std::uint32_t x_var(std::size_t k) { return static_cast<std::uint32_t>(k); }
std::uint32_t yr_var(const Design& d, std::size_t j) { return static_cast<std::uint32_t>(d.n + j); }

}  // namespace

Design design(const Problem& pr, const DesignOptions& options) {
  Design d;
  d.n = pr.n();
  d.p = pr.p();
  add_slots(d, pr.damping);
  add_plant(d, pr);
  Dag& g = d.unit.dag();
  const Ex zero(&g, g.zero());
  const std::size_t n = d.n, p = d.p;
  Ex alpha_prev = zero, z_prev = zero;          // alpha_0 = 0, z_0 = 0
  Vec tau(p, zero);                             // tau_0 = 0
  std::vector<Vec> dalpha_dtheta;               // d alpha_{k-1} / d theta_hat, k = 1 .. i-1
  for (std::size_t i = 0; i < n; ++i) {         // step i + 1 of the spec
    const Ex z = d.x[i] - d.yr[i] - alpha_prev;  // z_i = x_i - y_r^(i-1) - alpha_{i-1}
    Vec w = d.phi[i];                           // w_i = phi_i - sum_k (d alpha_{i-1}/d x_k) phi_k
    for (std::size_t k = 0; k < i; ++k) {
      const Ex da = alpha_prev.diff(x_var(k));
      for (std::size_t a = 0; a < p; ++a) w[a] -= da * d.phi[k][a];
    }
    for (std::size_t a = 0; a < p; ++a) tau[a] += w[a] * z;  // tau_i = tau_{i-1} + w_i z_i
    Ex gain = d.c[i];                                          // c_i (+ kappa_i |w_i|^2, Section 4.3)
    if (pr.damping) gain += d.kappa[i] * dot(w, w);
    Ex alpha = -z_prev - gain * z - d.f[i] - dot(w, d.theta_hat);
    for (std::size_t k = 0; k < i; ++k)  // (d alpha_{i-1}/d x_k)(x_{k+1} + f_k) + (d alpha_{i-1}/d y_r^(k-1)) y_r^(k)
      alpha += alpha_prev.diff(x_var(k)) * (d.x[k + 1] + d.f[k]) + alpha_prev.diff(yr_var(d, k)) * d.yr[k + 1];
    const Vec grad = d_theta_hat(d, alpha_prev);
    if (options.drop_tuning_term_of_alpha != static_cast<int>(i + 1))
      alpha += dot(grad, times(d.Gamma, tau));  // (d alpha_{i-1}/d theta_hat) Gamma tau_i
    const Vec Gw = times(d.Gamma, w);
    for (std::size_t k = 1; k < i; ++k)  // sum_{k=2}^{i-1} (d alpha_{k-1}/d theta_hat) Gamma w_i z_k
      alpha += dot(dalpha_dtheta[k], Gw) * d.z[k];
    dalpha_dtheta.push_back(grad);
    d.z.push_back(z);
    d.w.push_back(w);
    d.alpha.push_back(alpha);
    z_prev = z;
    alpha_prev = alpha;
  }
  // u = [alpha_n + y_r^(n)] / beta(x),  theta_hat' = Gamma tau_n
  d.u = (alpha_prev + d.yr[n]) * d.beta_of[0].pow(-1);
  d.theta_hat_dot = times(d.Gamma, tau);
  d.unit.output("u", d.u);
  for (std::size_t a = 0; a < p; ++a) d.unit.output(fmt::format("theta_hat_dot[{}]", a + 1), d.theta_hat_dot[a]);
  for (std::size_t i = 0; i < n; ++i) d.unit.output(fmt::format("z[{}]", i + 1), d.z[i]);
  return d;
}

}  // namespace tfgen::strict

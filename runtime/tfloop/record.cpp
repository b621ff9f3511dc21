#include "tfloop/record.hpp"

#include "linalg/linalg.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace tfgen::rt {

namespace {

std::vector<std::string> trajectory_columns(const ClosedLoop& loop) {
  std::vector<std::string> columns = {"t", "y", "yr", "u"};
  const auto& names = loop.state_names();
  for (int i = 0; i < loop.ref0(); ++i) columns.push_back(names[i]);  // x, eta, lambda, theta_hat, rho_hat
  for (int i = 1; i <= loop.rho(); ++i) columns.push_back(fmt::format("z[{}]", i));
  columns.push_back("V");
  for (int j = 1; j <= loop.rho(); ++j) columns.push_back(fmt::format("yr[{}]", j));
  return columns;
}

}  // namespace

TrajectoryWriter::TrajectoryWriter(const std::string& path, const ClosedLoop& loop)
    : loop_(loop), csv_(path, trajectory_columns(loop)) {}

void TrajectoryWriter::write(const double* s, const Signals& g) {
  csv_.add(g.t);
  csv_.add(g.y);
  csv_.add(g.yr);
  csv_.add(g.u);
  csv_.add(s, static_cast<std::size_t>(loop_.ref0()));
  csv_.add(g.z.data(), static_cast<std::size_t>(g.z.size()));
  csv_.add(g.V);
  csv_.add(s + loop_.ref0() + 1, static_cast<std::size_t>(loop_.rho()));
  csv_.end_row();
}

namespace {

// The maxima of one point, a sample or a step.
void add_norms(RunStats& r, const Signals& g) {
  const double e = std::fabs(g.y - g.yr);
  r.e_inf = std::max(r.e_inf, e);
  if (g.t >= r.tail_from - 1e-12) r.e_inf_tail = std::max(r.e_inf_tail, e);
  r.u_inf = std::max(r.u_inf, std::fabs(g.u));
  r.z_inf = std::max(r.z_inf, g.z.norm());
  r.theta_tilde_inf = std::max(r.theta_tilde_inf, g.theta_tilde);
  if (g.omega.size()) r.omega_inf = std::max(r.omega_inf, g.omega.norm());
  r.phi_inf = std::max(r.phi_inf, std::fabs(g.phi));
  r.psi_inf = std::max(r.psi_inf, std::fabs(g.psi));
  r.V_max = std::max(r.V_max, g.V);
}

// One trapezoid of ∫e² and ∫u², from the last point integrated to g.t.
void add_integrals(RunStats& r, const Signals& g) {
  const double e = g.y - g.yr, e2 = e * e, u2 = g.u * g.u, h = g.t - r.t_int;
  if (!(h > 0)) return;
  r.e_sq += 0.5 * h * (r.e2_int + e2);
  r.u_sq += 0.5 * h * (r.u2_int + u2);
  r.t_int = g.t, r.e2_int = e2, r.u2_int = u2;
}

}  // namespace

void RunStats::add(const ClosedLoop& loop, const double* s, const Signals& g) {
  if (samples == 0) {
    V0 = V_prev = V_max = g.V;
    z0 = g.z.norm();
    eps0 = g.eps.norm();
    eps0_P = std::sqrt(g.eps.dot(loop.P() * g.eps));
    t_int = g.t, e2_int = (g.y - g.yr) * (g.y - g.yr), u2_int = g.u * g.u;
  }
  ++samples;
  add_norms(*this, g);
  // The last piece of the integrals: a dense-output step may overshoot
  // t_end, and the sample at t_end closes them (the other samples do not
  // count, so the integrals do not depend on --sample).
  if (g.t >= t_final - 1e-12 && g.t > t_int) add_integrals(*this, g);
  const double inc = g.V - V_prev;
  if (inc > V_max_increase) V_max_increase = inc, t_V_max_increase = g.t;
  if (inc > V_tol) V_increased = true;
  V_prev = V_last = g.V;
  int_z2 = std::max(int_z2, s[loop.int_z2()]);  // a quadrature: it only grows
}

void RunStats::add_step(const ClosedLoop& loop, const double* s, const Signals& g) {
  ++steps;
  add_norms(*this, g);
  add_integrals(*this, g);
  int_z2 = std::max(int_z2, s[loop.int_z2()]);
}

std::vector<Bound> RunStats::bounds(const ClosedLoop& loop) const {
  const Gains& G = loop.gains();
  const double c0 = G.c.minCoeff();
  const double lmax_Gamma = linalg::symmetric_eigenvalues(G.Gamma).maxCoeff();
  const double d0 = 1.0 / (1.0 / G.d.array()).sum();  // 1/d_0 = Σ 1/d_i
  // (2.126), in the a-posteriori form of its proof: from
  //   d/dt ½|z|² ≤ −c_0|z|² + φ²/(4 d_0) + |z||ψ|
  // and Young's inequality |z||ψ| ≤ (c_0/2)|z|² + ψ²/(2 c_0), Lemma 1 gives
  //   |z(t)| ≤ |z(0)| e^{−c_0 t/2} + sqrt(‖φ‖∞²/(2 c_0 d_0) + ‖ψ‖∞²/c_0²).
  // The thesis's form has no ψ: it assumes ρ̂ b̂_m = 1, which the update laws
  // do not keep (docs/runtime.md).
  const double z_inf_2126 = z0 + std::sqrt(phi_inf * phi_inf / (2 * c0 * d0) + psi_inf * psi_inf / (c0 * c0));
  // Theorem 2 (2.106), of which (2.116) is the z(0) = 0, Γ = γI case:
  //   ‖z‖₂ ≤ sqrt(V(0) / c_0),  c_0 = min c_i.
  // (2.121): ‖z‖∞ ≤ sqrt(2 V(0));  (2.122): ‖θ̃‖∞ ≤ sqrt(λ̄(Γ) 2 V(0)).
  return {{"z_l2", "(2.106)/(2.116)", std::sqrt(V0 / c0), std::sqrt(int_z2)},
          {"z_inf", "(2.121)", std::sqrt(2.0 * V0), z_inf},
          {"z_inf_2126", "(2.126), with measured ‖φ‖∞ and ‖ψ‖∞", z_inf_2126, z_inf},
          {"theta_tilde_inf", "(2.122)", std::sqrt(lmax_Gamma * 2.0 * V0), theta_tilde_inf}};
}

nlohmann::json RunStats::to_json(const ClosedLoop& loop) const {
  using nlohmann::json;
  const double T = t_int > 0 ? t_int : 1.0;  // the RMS values are over [0, t_int]
  const Gains& G = loop.gains();
  const double c0 = G.c.minCoeff();
  const double d0 = 1.0 / (1.0 / G.d.array()).sum();
  json j;
  j["metrics"] = {{"samples", samples},
                  {"e_inf", e_inf},
                  {"e_rms", std::sqrt(e_sq / T)},
                  {"e_l2", std::sqrt(e_sq)},
                  {"e_inf_tail", e_inf_tail < 0 ? json(nullptr) : json(e_inf_tail)},
                  {"tail_from", tail_from},
                  {"u_inf", u_inf},
                  {"u_rms", std::sqrt(u_sq / T)},
                  {"u_l2", std::sqrt(u_sq)},
                  {"steps_observed", steps},
                  {"z_l2", std::sqrt(int_z2)},
                  {"z_inf", z_inf},
                  {"theta_tilde_inf", theta_tilde_inf},
                  {"omega_inf", omega_inf}};
  j["lyapunov"] = {{"V0", V0},
                   {"V_final", V_last},
                   {"V_max", V_max},
                   {"V_increased", V_increased},
                   {"V_tolerance", V_tol},
                   {"largest_increase", V_max_increase},
                   {"t_largest_increase", t_V_max_increase}};
  json b = {{"c0", c0}, {"z0", z0}, {"eps0", eps0}, {"eps0_P", eps0_P}};
  for (const Bound& x : bounds(loop))
    b[x.key] = {{"value", x.value}, {"simulated", x.simulated}, {"holds", x.holds()}, {"equation", x.equation}};
  b["z_inf_2126"].update({{"phi_inf", phi_inf}, {"psi_inf", psi_inf}, {"d0", d0}});
  j["bounds"] = std::move(b);
  return j;
}

}  // namespace tfgen::rt

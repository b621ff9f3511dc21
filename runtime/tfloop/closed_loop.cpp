#include "tfloop/closed_loop.hpp"

#include <cmath>
#include <stdexcept>

namespace tfgen::rt {

namespace {
std::string idx(const char* base, int i) { return std::string(base) + "[" + std::to_string(i) + "]"; }

std::vector<std::string> make_state_names(int n, int q, int n_ref) {
  std::vector<std::string> v;
  for (int i = 1; i <= n; ++i) v.push_back(idx("x", i));
  for (int i = 1; i <= n; ++i) v.push_back(idx("eta", i));
  for (int i = 1; i <= n; ++i) v.push_back(idx("lambda", i));
  for (int i = 1; i <= q; ++i) v.push_back(idx("theta_hat", i));
  v.push_back("rho_hat");
  for (int j = 0; j < n_ref; ++j) v.push_back(idx("yr", j));
  v.push_back("int_z2");
  return v;
}
}  // namespace

Gains kappa_gains(const Eigen::VectorXd& k, int rho, int q, double kappa) {
  Gains g;
  g.k = k;
  g.c = Eigen::VectorXd::Constant(rho, kappa);
  g.d = Eigen::VectorXd::Constant(rho, kappa);
  g.Gamma = kappa * Eigen::MatrixXd::Identity(q, q);
  g.gamma = kappa;
  return g;
}

Eigen::MatrixXd make_A0(const Eigen::VectorXd& k) {
  const int n = static_cast<int>(k.size());
  Eigen::MatrixXd A0 = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) A0(i, i + 1) = 1.0;
  A0.col(0) -= k;
  return A0;
}

Eigen::MatrixXd lyapunov_P(const Eigen::MatrixXd& A0) {
  // (I ⊗ A0ᵀ + A0ᵀ ⊗ I) vec(P) = −vec(I), column-major vec.
  const int n = static_cast<int>(A0.rows());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd K(n * n, n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) K.block(i * n, j * n, n, n) = I(i, j) * A0.transpose() + A0(j, i) * I;
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(I.data(), n * n);
  const Eigen::VectorXd p = K.fullPivLu().solve(rhs);
  Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(p.data(), n, n);
  return 0.5 * (P + P.transpose());
}

ClosedLoop::ClosedLoop(const Controller& ctl, Plant plant, std::vector<int> unknown, Gains gains, Reference ref,
                       Perturbation perturb)
    : ctl_(ctl),
      plant_(std::move(plant)),
      unknown_(std::move(unknown)),
      gains_(std::move(gains)),
      ref_(std::move(ref)),
      perturb_(std::move(perturb)),
      rng_(perturb_.seed) {
  const int n = plant_.n, r = plant_.rho(), qq = q();
  if (ctl_.n != n || ctl_.rho != r || ctl_.q != qq)
    throw std::runtime_error("controller " + ctl_.name + " does not match the plant (n, rho, q)");
  if (ref_.order() < r + 1) throw std::runtime_error("reference filter order must be at least rho + 1");
  int_z2_ = ref0() + ref_.order();

  A0_ = make_A0(gains_.k);
  P_ = lyapunov_P(A0_);
  Gamma_inv_ = gains_.Gamma.inverse();
  theta_ = plant_.theta();
  theta_u_.resize(qq);
  for (int i = 0; i < qq; ++i) theta_u_[i] = theta_[unknown_[i]];

  // Parameters, by slot name.
  par_.assign(ctl_.par.size(), 0.0);
  for (int i = 0; i < n; ++i) par_[ctl_.par_slot(idx("k", i + 1))] = gains_.k[i];
  for (int i = 0; i < r; ++i) {
    par_[ctl_.par_slot(idx("c", i + 1))] = gains_.c[i];
    par_[ctl_.par_slot(idx("d", i + 1))] = gains_.d[i];
  }
  for (int i = 0; i < qq; ++i)
    for (int j = 0; j < qq; ++j) par_[ctl_.par_slot(idx("Gamma", i + 1) + "[" + std::to_string(j + 1) + "]")] = gains_.Gamma(i, j);
  par_[ctl_.par_slot("gamma")] = gains_.gamma;
  par_[ctl_.par_slot("sgn_b")] = plant_.b[0] > 0 ? 1.0 : -1.0;

  s_y_ = ctl_.in_slot("y");
  s_rho_hat_ = ctl_.in_slot("rho_hat");
  for (int j = 0; j <= r; ++j) s_yr_.push_back(ctl_.in_slot(idx("yr", j)));
  for (int i = 1; i <= n; ++i) {
    s_eta_.push_back(ctl_.in_slot(idx("eta", i)));
    s_lambda_.push_back(ctl_.in_slot(idx("lambda", i)));
  }
  for (int i = 1; i <= qq; ++i) {
    s_theta_.push_back(ctl_.in_slot(idx("theta_hat", i)));
    o_theta_dot_.push_back(ctl_.out_slot(idx("theta_hat_dot", i)));
  }
  for (int i = 1; i <= r; ++i) o_z_.push_back(ctl_.out_slot(idx("z", i)));
  o_u_ = ctl_.out_slot("u");
  o_rho_hat_dot_ = ctl_.out_slot("rho_hat_dot");
  if (!perturb_.slot.empty()) perturb_slot_ = ctl_.in_slot(perturb_.slot);
  in_.assign(ctl_.in.size(), 0.0);
  out_.assign(ctl_.out.size(), 0.0);
  out_clean_.assign(ctl_.out.size(), 0.0);
  names_ = make_state_names(n, qq, ref_.order());
  init_jacobian();
}



int ClosedLoop::state_index(const std::string& name) const {
  const auto& names = state_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

std::vector<double> ClosedLoop::default_state() const {
  std::vector<double> s(size(), 0.0);
  s[rho_hat0()] = 1.0;
  return s;
}

void ClosedLoop::fill_inputs(const double* s, double t, double* in) const {
  in[s_y_] = s[x0()] + plant_.disturbance(t);
  for (int j = 0; j <= rho(); ++j) in[s_yr_[j]] = s[ref0() + j];
  for (int i = 0; i < n(); ++i) {
    in[s_eta_[i]] = s[eta0() + i];
    in[s_lambda_[i]] = s[lambda0() + i];
  }
  for (int i = 0; i < q(); ++i) in[s_theta_[i]] = s[theta0() + i];
  in[s_rho_hat_] = s[rho_hat0()];
}

void ClosedLoop::eval(const double* s, double t, bool perturbed, double* out) {
  fill_inputs(s, t, in_.data());
  if (perturbed && perturb_slot_ >= 0) {
    const double e = perturb_.random ? std::uniform_real_distribution<double>(-perturb_.eps, perturb_.eps)(rng_)
                                     : perturb_.eps;
    in_[perturb_slot_] += e;
  }
  ctl_.eval(in_.data(), par_.data(), out);
  ++evals_;
}

void ClosedLoop::rhs(const double* s, double t, double* ds) {
  double* out = out_.data();
  eval(s, t, /*perturbed=*/true, out);
  const double u = out[o_u_];
  const double y = s[x0()] + plant_.disturbance(t);
  plant_.derivative(s + x0(), s[x0()], u, ds + x0());
  // K-filters (Table 2.1): (A0 v)_i = −k_i v_1 + v_{i+1}; the filters always
  // see the true states (a perturbation enters the control law only).
  const int nn = n();
  for (int i = 0; i < nn; ++i) {
    const double eta_next = i + 1 < nn ? s[eta0() + i + 1] : 0.0;
    const double lam_next = i + 1 < nn ? s[lambda0() + i + 1] : 0.0;
    ds[eta0() + i] = -gains_.k[i] * s[eta0()] + eta_next + (i == nn - 1 ? y : 0.0);
    ds[lambda0() + i] = -gains_.k[i] * s[lambda0()] + lam_next + (i == nn - 1 ? u : 0.0);
  }
  for (int i = 0; i < q(); ++i) ds[theta0() + i] = out[o_theta_dot_[i]];
  ds[rho_hat0()] = out[o_rho_hat_dot_];
  ref_.derivative(t, s + ref0(), ds + ref0());
  // ‖z‖₂ integrates the true z, from the unperturbed law (one more
  // evaluation, only when a perturbation is active).
  const double* zs = out;
  if (perturb_slot_ >= 0) {
    eval(s, t, /*perturbed=*/false, out_clean_.data());
    zs = out_clean_.data();
  }
  double z2 = 0;
  for (int i = 0; i < rho(); ++i) z2 += zs[o_z_[i]] * zs[o_z_[i]];
  ds[int_z2_] = z2;
}

void ClosedLoop::powers(const double* v, Eigen::MatrixXd& out) const {
  // Columns v, A0 v, ..., A0^n v, with (A0 w)_i = −k_i w_1 + w_{i+1}.
  const int nn = n();
  out.resize(nn, nn + 1);
  for (int i = 0; i < nn; ++i) out(i, 0) = v[i];
  for (int j = 0; j < nn; ++j)
    for (int i = 0; i < nn; ++i) out(i, j + 1) = -gains_.k[i] * out(0, j) + (i + 1 < nn ? out(i + 1, j) : 0.0);
}

void ClosedLoop::x_hat(Eigen::VectorXd& xh) const {
  // x̂ = −A0^n η − Σ_i a_i A0^i η + Σ_j b_j A0^j λ   ((2.14), Ξ, ξ, v_j of spec section 2)
  const int nn = n(), m = plant_.m;
  xh = -eta_pow_.col(nn);
  for (int i = 0; i < nn; ++i) xh -= plant_.a[nn - 1 - i] * eta_pow_.col(i);
  for (int j = 0; j <= m; ++j) xh += plant_.b[m - j] * lam_pow_.col(j);
}

Signals ClosedLoop::observe(const double* s, double t) {
  Signals g;
  observe_into(s, t, g);
  return g;
}

void ClosedLoop::observe_step(const double* s, double t, Signals& g) {
  const std::mt19937_64 rng = rng_;
  const std::size_t evals = evals_;
  observe_into(s, t, g);
  rng_ = rng, evals_ = evals;
}

void ClosedLoop::observe_into(const double* s, double t, Signals& g) {
  g.t = t;
  double* out = out_.data();
  if (perturb_slot_ >= 0) {  // u as applied; z from the true inputs
    eval(s, t, /*perturbed=*/true, out);
    g.u = out[o_u_];
    eval(s, t, /*perturbed=*/false, out);
  } else {
    eval(s, t, /*perturbed=*/false, out);
    g.u = out[o_u_];
  }
  g.y = s[x0()] + plant_.disturbance(t);
  g.yr = s[ref0()];
  g.z.resize(rho());
  for (int i = 0; i < rho(); ++i) g.z[i] = out[o_z_[i]];

  const int nn = n(), m = plant_.m;
  const Eigen::Map<const Eigen::VectorXd> x(s + x0(), nn), th(s + theta0(), q());
  powers(s + eta0(), eta_pow_);
  powers(s + lambda0(), lam_pow_);
  x_hat(x_hat_);
  g.eps.resize(nn);
  g.eps.noalias() = x - x_hat_;
  // V of spec section 5.
  Eigen::VectorXd& th_t = theta_tilde_;
  th_t.resize(q());
  th_t.noalias() = theta_u_ - th;
  g.theta_tilde = th_t.norm();
  const double rho_t = 1.0 / plant_.b[0] - s[rho_hat0()];
  const double sum_inv_4d = (1.0 / (4.0 * gains_.d.array())).sum();
  work_.resize(q());
  work_.noalias() = Gamma_inv_ * th_t;
  const double th_Gamma_th = th_t.dot(work_);
  work_.resize(nn);
  work_.noalias() = P_ * g.eps;
  g.V = 0.5 * g.z.squaredNorm() + 0.5 * th_Gamma_th + std::fabs(plant_.b[0]) / (2.0 * gains_.gamma) * rho_t * rho_t +
        sum_inv_4d * g.eps.dot(work_);

  // ω over all of θ (spec section 2; row 2 is absent when n = 1), then
  // restricted to the unknown entries.
  auto row2 = [nn](const Eigen::MatrixXd& M, int col) { return nn >= 2 ? M(1, col) : 0.0; };
  Eigen::VectorXd& full = omega_full_;
  full.resize(nn + m + 1);
  for (int j = 0; j <= m; ++j) full[m - j] = row2(lam_pow_, j);                   // b_j ↔ v_{j,2}
  for (int i = 0; i < nn; ++i) full[m + 1 + (nn - 1 - i)] = -row2(eta_pow_, i);  // a_i ↔ −(A0^i η)_2
  full[m + 1] -= g.y;
  const double xi2 = -row2(eta_pow_, nn);  // ξ = −A0^n η
  g.omega.resize(q());
  for (int i = 0; i < q(); ++i) g.omega[i] = full[unknown_[i]];

  // θ̂ over all of θ: known entries carry their (true) values.
  Eigen::VectorXd& th_full = theta_full_;
  th_full = theta_;
  for (int i = 0; i < q(); ++i) th_full[unknown_[i]] = th[i];
  const Gains& G = gains_;
  g.alpha_bar1 = -(G.c[0] + G.d[0]) * g.z[0] - xi2 - full.tail(nn + m).dot(th_full.tail(nn + m));
  const double b_m = plant_.b[0], rho_hat = s[rho_hat0()];
  const double dyr_ab1 = s[ref0() + 1] + g.alpha_bar1;
  double omega_th = 0;
  for (int i = 0; i < q(); ++i)
    if (unknown_[i] != 0 || rho() >= 2) omega_th += g.omega[i] * th_t[i];
  const double b_tilde = rho() >= 2 ? b_m - th_full[0] : 0.0;
  g.phi = (nn >= 2 ? g.eps[1] : 0.0) + omega_th;
  g.psi = (rho_hat * b_tilde + b_m * rho_t) * dyr_ab1;
}

void ClosedLoop::initialize_trajectory(std::vector<double>& s) const {
  // Each z_{i+1} is affine in y_r^{(i)} with slope −ρ̂ (ideal design); a
  // secant step solves it, and a few more cover an implicit (robust) α_i.
  ClosedLoop& self = const_cast<ClosedLoop&>(*this);
  std::vector<double> out(ctl_.out.size());
  auto z_at = [&](int i) {
    self.eval(s.data(), 0.0, false, out.data());
    return out[o_z_[i]];
  };
  s[ref0()] = s[x0()] + plant_.disturbance(0.0);  // (2.112)
  for (int i = 1; i < rho(); ++i) {               // (2.113), (2.114), ...
    double& v = s[ref0() + i];
    v = 0.0;
    const double f0 = z_at(i);
    v = 1.0;
    const double slope = z_at(i) - f0;  // −ρ̂(0) in the ideal design
    if (slope == 0.0 || !std::isfinite(slope) || !std::isfinite(f0))
      throw std::runtime_error("trajectory initialization: z_" + std::to_string(i + 1) + " does not depend on yr[" +
                               std::to_string(i) + "] (rho_hat(0) = 0?)");
    v = -f0 / slope;
    // Newton steps with the secant slope: nothing to do when z is affine, and
    // they absorb the rounding of the first step.
    for (int it = 0; it < 3; ++it) {
      const double f = z_at(i);
      if (f == 0.0) break;
      v -= f / slope;
    }
  }
}

}  // namespace tfgen::rt

// The Jacobian of the closed loop of spec section 5 (closed_loop.hpp), by the
// chain rule. Every input slot of the law reads one state entry (y reads
// x[1], plus the disturbance p(t)), so ∂out/∂s is ∂out/∂in with its columns
// moved to those entries; the rest of the loop is linear:
//   x'      = Ap x + bp u                 (observer form, a_i y with y = x_1)
//   η'      = A0 η + e_n y,  λ' = A0 λ + e_n u                    (Table 2.1)
//   θ̂', ρ̂'  = the law's outputs
//   y_r'    = Ar y_r + br r(t)            (the reference filter)
//   (∫|z|²)' = |z|²
#include "tfloop/closed_loop.hpp"

#include <cmath>

namespace tfgen::rt {

void ClosedLoop::init_jacobian() {
  const int nn = n();
  in_state_.assign(ctl_.in.size(), -1);
  in_state_[s_y_] = x0();
  for (int j = 0; j <= rho(); ++j) in_state_[s_yr_[j]] = ref0() + j;
  for (int i = 0; i < nn; ++i) in_state_[s_eta_[i]] = eta0() + i, in_state_[s_lambda_[i]] = lambda0() + i;
  for (int i = 0; i < q(); ++i) in_state_[s_theta_[i]] = theta0() + i;
  in_state_[s_rho_hat_] = rho_hat0();
  // The linear parts, column by column from unit vectors (exact: they are linear).
  std::vector<double> e(nn), d(nn);
  Ap_.resize(nn, nn), bp_.resize(nn);
  for (int j = 0; j < nn; ++j) {
    std::fill(e.begin(), e.end(), 0.0);
    e[j] = 1;
    plant_.derivative(e.data(), j == 0 ? 1.0 : 0.0, 0.0, d.data());
    for (int i = 0; i < nn; ++i) Ap_(i, j) = d[i];
  }
  std::fill(e.begin(), e.end(), 0.0);
  plant_.derivative(e.data(), 0.0, 1.0, d.data());
  for (int i = 0; i < nn; ++i) bp_[i] = d[i];
  const int nf = ref_.order();
  Ar_ = Eigen::MatrixXd::Zero(nf, nf);
  for (int i = 0; i + 1 < nf; ++i) Ar_(i, i + 1) = 1;
  for (int i = 0; i < nf; ++i) Ar_(nf - 1, i) = -ref_.D[nf - i];
  br_ = Eigen::VectorXd::Zero(nf);
  br_[nf - 1] = ref_.D[nf];
  jc_.assign(ctl_.out.size() * ctl_.in.size(), 0.0);
  jin_.assign(ctl_.in.size(), 0.0);
  jout_.assign(2 * ctl_.out.size(), 0.0);
}

bool ClosedLoop::exact_jacobian() const { return ctl_.jacobian != nullptr; }

// ∂out/∂in: the generated jacobian, else central differences of eval (h = 1e-6 (1 + |in_i|)).
void ClosedLoop::law_jacobian(const double* in, double* jc) {
  if (ctl_.jacobian) {
    ctl_.jacobian(in, par_.data(), jc);
    return;
  }
  const std::size_t ni = ctl_.in.size(), no = ctl_.out.size();
  std::copy(in, in + ni, jin_.begin());
  for (std::size_t i = 0; i < ni; ++i) {
    const double h = 1e-6 * (1 + std::fabs(in[i]));
    jin_[i] = in[i] + h;
    ctl_.eval(jin_.data(), par_.data(), jout_.data());
    jin_[i] = in[i] - h;
    ctl_.eval(jin_.data(), par_.data(), jout_.data() + no);
    jin_[i] = in[i];
    for (std::size_t k = 0; k < no; ++k) jc[k * ni + i] = (jout_[k] - jout_[no + k]) / (2 * h);
  }
}

void ClosedLoop::jacobian(const double* s, double t, double* Jp, double* dfdt) {
  const int N = size(), nn = n(), ni = static_cast<int>(ctl_.in.size()), nf = ref_.order();
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(Jp, N, N);
  J.setZero();
  fill_inputs(s, t, in_.data());
  if (perturb_slot_ >= 0 && !perturb_.random) in_[perturb_slot_] += perturb_.eps;  // the law as applied
  ctl_.eval(in_.data(), par_.data(), out_.data());
  law_jacobian(in_.data(), jc_.data());
  // Row k of ∂out/∂s, and its y column alone (for the disturbance's ∂/∂t).
  Eigen::VectorXd grad(N);
  std::vector<double> dy(N, 0.0);
  auto law_row = [&](int k) {
    grad.setZero();
    for (int i = 0; i < ni; ++i)
      if (in_state_[i] >= 0) grad[in_state_[i]] += jc_[k * ni + i];
    return grad;
  };
  const Eigen::VectorXd du = law_row(o_u_);
  const double du_dy = jc_[o_u_ * ni + s_y_];
  // plant
  J.block(x0(), x0(), nn, nn) = Ap_;
  for (int i = 0; i < nn; ++i) J.row(x0() + i) += bp_[i] * du.transpose(), dy[x0() + i] = bp_[i] * du_dy;
  // K-filters
  const Eigen::MatrixXd& A0 = A0_;
  J.block(eta0(), eta0(), nn, nn) = A0;
  J(eta0() + nn - 1, x0()) += 1, dy[eta0() + nn - 1] = 1;
  J.block(lambda0(), lambda0(), nn, nn) = A0;
  J.row(lambda0() + nn - 1) += du.transpose(), dy[lambda0() + nn - 1] = du_dy;
  // update laws
  for (int i = 0; i < q(); ++i)
    J.row(theta0() + i) = law_row(o_theta_dot_[i]).transpose(), dy[theta0() + i] = jc_[o_theta_dot_[i] * ni + s_y_];
  J.row(rho_hat0()) = law_row(o_rho_hat_dot_).transpose(), dy[rho_hat0()] = jc_[o_rho_hat_dot_ * ni + s_y_];
  // reference filter, and ∫|z|² (2 Σ z_k ∂z_k/∂s)
  J.block(ref0(), ref0(), nf, nf) = Ar_;
  for (int k = 0; k < rho(); ++k) {
    const double z = out_[o_z_[k]];
    J.row(int_z2_) += 2 * z * law_row(o_z_[k]).transpose();
    dy[int_z2_] += 2 * z * jc_[o_z_[k] * ni + s_y_];
  }
  // ∂/∂t: the disturbance p(t) through y, the reference signal r(t).
  const double dt = 1e-6 * (1 + std::fabs(t));
  const double dp = (plant_.disturbance(t + dt) - plant_.disturbance(t - dt)) / (2 * dt);
  const double dr = ref_.r ? (ref_.r(t + dt) - ref_.r(t - dt)) / (2 * dt) : 0.0;
  for (int i = 0; i < N; ++i) dfdt[i] = dy[i] * dp;
  for (int i = 0; i < nf; ++i) dfdt[ref0() + i] += br_[i] * dr;
  ++evals_;
}

}  // namespace tfgen::rt

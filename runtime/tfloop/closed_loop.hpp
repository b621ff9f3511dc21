// The closed loop of spec section 5: plant, K-filters (Table 2.1), reference
// generator, the generated control law and update laws, and the Lyapunov
// function V of the design, evaluated with the true θ the simulator knows.
//
// State vector, in this order:
//   x[1..n]          plant, observer form
//   eta[1..n]        η̇ = A0 η + e_n y
//   lambda[1..n]     λ̇ = A0 λ + e_n u
//   theta_hat[1..q]  θ̂̇ = Γ τ_ρ            (from the generated eval)
//   rho_hat          ρ̂̇ = −γ sgn(b_m)(ẏ_r + ᾱ_1) z_1
//   yr[0..N_f−1]     reference filter phase vector
//   int_z2           ∫ |z|² dt, for ‖z‖₂
#pragma once

#include "sim/controller.hpp"
#include "tfloop/plant.hpp"
#include "tfloop/reference.hpp"

#include <Eigen/Dense>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace tfgen::rt {

struct Gains {
  Eigen::VectorXd k;      // K(s) = s^n + k_1 s^{n−1} + ... + k_n
  Eigen::VectorXd c, d;   // c_1..c_ρ, d_1..d_ρ
  Eigen::MatrixXd Gamma;  // q × q, symmetric positive definite
  double gamma = 0;       // adaptation gain of ρ̂
};

// Chapter 5's convention: c_i = d_i = γ = κ, Γ = κ I.
Gains kappa_gains(const Eigen::VectorXd& k, int rho, int q, double kappa);

// Adds eps (constant) or a fresh uniform sample in [−eps, eps] (random) to
// one input of the control law at every evaluation (Figure 5.1).
struct Perturbation {
  std::string slot;  // empty: none
  double eps = 0;
  bool random = false;
  std::uint64_t seed = 1;
};

// What the loop looks like at one instant.
struct Signals {
  double t = 0, y = 0, yr = 0, u = 0, V = 0;
  Eigen::VectorXd z;      // z_1..z_ρ, from an unperturbed evaluation
  Eigen::VectorXd eps;    // ε = x − x̂
  Eigen::VectorXd omega;  // ω restricted to unknown entries (spec section 2)
  double theta_tilde = 0; // |θ̃| = |θ − θ̂| over the unknown entries
  // The two inputs of the z-subsystem, d/dt ½|z|² = −Σ(c_i + d_i w_i²) z_i²
  // − Σ w_i z_i φ − ψ z_1 (from the identity of spec section 5 with
  // θ̂̇ = Γτ_ρ): φ = ε_2 + ωᵀθ̃ and ψ = (ρ̂ b̃_m + b_m ρ̃)(ẏ_r + ᾱ_1)
  // (for ρ = 1 the b_m entries drop out: b̂_m is not adapted).
  double phi = 0, psi = 0;
  double alpha_bar1 = 0;  // ᾱ_1 = −(c_1 + d_1) z_1 − ξ_2 − ω̄ᵀθ̂
};

class ClosedLoop {
 public:
  // `unknown`: θ indices of θ̂'s entries, in order (spec section 1).
  ClosedLoop(const Controller& ctl, Plant plant, std::vector<int> unknown, Gains gains, Reference ref,
             Perturbation perturb = {});

  int n() const { return plant_.n; }
  int rho() const { return plant_.rho(); }
  int q() const { return static_cast<int>(unknown_.size()); }
  int size() const { return int_z2_ + 1; }
  // Offsets into the state vector.
  int x0() const { return 0; }
  int eta0() const { return n(); }
  int lambda0() const { return 2 * n(); }
  int theta0() const { return 3 * n(); }
  int rho_hat0() const { return 3 * n() + q(); }
  int ref0() const { return rho_hat0() + 1; }
  int int_z2() const { return int_z2_; }
  // Names of the state entries, as the slot names of spec section 7.
  const std::vector<std::string>& state_names() const { return names_; }
  // Index of a state entry by name (x[1], eta[2], theta_hat[1], rho_hat,
  // yr[0], ...); −1 when absent.
  int state_index(const std::string& name) const;

  // The thesis's default: plant, filters and θ̂ at 0, ρ̂(0) = 1.
  std::vector<double> default_state() const;
  // Trajectory initialization (2.112)–(2.114), general form (spec section 5):
  // y_r(0) = y(0), then y_r^{(i)}(0) so that z_{i+1}(0) = 0, i = 1..ρ−1.
  // Throws std::runtime_error if ρ̂(0) makes it ill-posed.
  void initialize_trajectory(std::vector<double>& s) const;

  // ds = f(t, s); evaluates the control law once.
  void rhs(const double* s, double t, double* ds);
  // J = ∂(ds/dt)/∂s (row-major, size() × size()) and dfdt = ∂(ds/dt)/∂t at
  // (t, s), by the chain rule (jacobian.cpp): the controller's ∂out/∂in (its
  // generated jacobian, else central differences of eval) through the slots,
  // and the loop's linear parts (plant, K-filters, reference filter) exactly.
  void jacobian(const double* s, double t, double* J, double* dfdt);
  // Whether jacobian() uses the controller's generated jacobian.
  bool exact_jacobian() const;
  // Signals at (t, s); V uses the true θ. observe_into reuses g's buffers
  // (no allocation once g has been filled: the sampling path).
  Signals observe(const double* s, double t);
  void observe_into(const double* s, double t, Signals& g);
  // observe_into at an integration step: the loop is left as it was (the
  // random perturbation's stream and the evaluation count), so observing
  // every step does not change the run.
  void observe_step(const double* s, double t, Signals& g);

  const Plant& plant() const { return plant_; }
  const Gains& gains() const { return gains_; }
  const Reference& reference() const { return ref_; }
  const Controller& controller() const { return ctl_; }
  const Eigen::MatrixXd& A0() const { return A0_; }
  const Eigen::MatrixXd& P() const { return P_; }
  const Eigen::VectorXd& theta_unknown() const { return theta_u_; }
  const std::vector<int>& unknown() const { return unknown_; }  // θ indices of θ̂
  std::size_t evaluations() const { return evals_; }
  // The law's parameter vector (k, c, d, Γ, γ, sgn_b in the controller's slots).
  const std::vector<double>& params() const { return par_; }
  // The law's input vector at (t, s), unperturbed (N_IN entries, slot order).
  void inputs(const double* s, double t, double* in) const { fill_inputs(s, t, in); }

 private:
  void fill_inputs(const double* s, double t, double* in) const;
  void eval(const double* s, double t, bool perturbed, double* out);
  void powers(const double* v, Eigen::MatrixXd& out) const;  // [v, A0 v, ..., A0^n v]
  void x_hat(Eigen::VectorXd& xh) const;  // (2.14) x̂ = ξ + Ωᵀθ, from eta_pow_, lam_pow_
  void init_jacobian();                    // the linear parts and the slot map of jacobian()
  void law_jacobian(const double* in, double* jc);  // ∂out/∂in, N_OUT × N_IN

  Controller ctl_;
  Plant plant_;
  std::vector<int> unknown_;
  Gains gains_;
  Reference ref_;
  Perturbation perturb_;
  int perturb_slot_ = -1;
  std::mt19937_64 rng_;
  int int_z2_ = 0;
  Eigen::MatrixXd A0_, P_, Gamma_inv_;
  Eigen::VectorXd theta_u_, theta_;
  // Workspace of observe().
  Eigen::MatrixXd eta_pow_, lam_pow_;
  Eigen::VectorXd omega_full_, theta_full_, x_hat_, theta_tilde_, work_;
  std::vector<double> par_;
  std::vector<double> in_, out_, out_clean_;  // out_clean_: the unperturbed law, for ‖z‖₂
  // Slots.
  int s_y_, s_rho_hat_, o_u_, o_rho_hat_dot_;
  std::vector<int> s_yr_, s_eta_, s_lambda_, s_theta_, o_theta_dot_, o_z_;
  std::size_t evals_ = 0;
  std::vector<std::string> names_;
  // jacobian(): the state entry each input slot reads (-1: none), the plant
  // x' = Ap x + bp u, the reference filter r' = Ar r + br r(t), workspace.
  std::vector<int> in_state_;
  Eigen::MatrixXd Ap_, Ar_;
  Eigen::VectorXd bp_, br_;
  std::vector<double> jc_, jin_, jout_;
};

// P A0 + A0ᵀ P = −I (Kronecker form); A0 Hurwitz.
Eigen::MatrixXd lyapunov_P(const Eigen::MatrixXd& A0);
// A0 = A − k e_1ᵀ (spec section 2).
Eigen::MatrixXd make_A0(const Eigen::VectorXd& k);

}  // namespace tfgen::rt

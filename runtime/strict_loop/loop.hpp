// The closed loop of `tfsim strict` (spec sections 1-3): the true plant
// x' = plant(x, u; θ) (NAME_plant.hpp: in x[1..n], u; par theta[1..p]; out
// x_dot[1..n]), the controller (NAME.hpp: in x, yr[0..n], theta_hat; par c,
// kappa, Gamma; out u, theta_hat_dot, z) and the reference. The loop's state
// is X = (x, θ̂, Q) with Q' = Σ c_i z_i²: spec section 3 says
// V(t) − V(0) + Q(t) = 0 without damping (≤ 0 with it), the check of a run.
#pragma once

#include "sim/controller.hpp"
#include "strict_loop/reference.hpp"

#include <string>
#include <vector>

namespace tfgen::rt::strict {

// What the runtime needs of the problem file (spec section 4).
struct Problem {
  std::string name;
  std::vector<std::string> states, theta;
  bool damping = false;
  int n() const { return static_cast<int>(states.size()); }
  int p() const { return static_cast<int>(theta.size()); }
};

struct Gains {
  std::vector<double> c, kappa;  // n each (kappa: damping only)
  std::vector<double> Gamma;     // p × p, row-major, symmetric positive definite
};

// One sample of the loop at (X, t).
struct Sample {
  std::vector<double> yr, z, theta_hat_dot;  // n + 1, n, p
  double u = 0, e = 0, V = 0;                // e = y − y_r
};

class Loop {
 public:
  // Checks the slots of the plant and the controller against the problem
  // and the gains: BadInput naming the mismatch.
  Loop(Problem problem, Controller plant, Controller controller, Gains gains, std::vector<double> theta,
       Reference reference);

  const Problem& problem() const { return pb_; }
  int n() const { return pb_.n(); }
  int p() const { return pb_.p(); }
  int size() const { return n() + p() + 1; }  // X = (x, θ̂, Q)
  const Gains& gains() const { return gains_; }
  const std::vector<double>& theta() const { return theta_; }
  const Reference& reference() const { return ref_; }

  // X' = f(X, t).
  void rhs(const double* X, double t, double* dX) const;
  // ∂f/∂X (row-major) and ∂f/∂t by central differences.
  void jacobian(const double* X, double t, double* J, double* dfdt) const;
  Sample observe(const double* X, double t) const;
  // V = ½ Σ z_i² + ½ θ̃ᵀ Γ⁻¹ θ̃, θ̃ = θ − θ̂ (spec section 3).
  double lyapunov(const double* z, const double* theta_hat) const;

 private:
  // u, θ̂̇ and z at (X, t) from the controller; yr filled.
  void control(const double* X, double t, double* yr, double* out) const;
  Problem pb_;
  Controller plant_, ctl_;
  Gains gains_;
  std::vector<double> theta_, par_, Gamma_inv_;
  Reference ref_;
  int u_ = 0;                          // output slots
  std::vector<int> th_dot_, z_;
};

// The slot names of the contract.
std::vector<std::string> controller_inputs(int n, int p);
std::vector<std::string> controller_parameters(int n, int p, bool damping);

}  // namespace tfgen::rt::strict

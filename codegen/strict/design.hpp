// The tuning-functions design of spec section 2 (KKK95 Section 4.2, Table
// 4.1, with known drift f_i and the optional nonlinear damping of Section
// 4.3) built on the DAG of a Unit: alpha_i, w_i, tau_i, z_i, u and the
// update law theta_hat' = Gamma tau_n, for any n and p.
//
// Slots (the contract of issue 15):
//   in:  x[1] .. x[n], yr[0] .. yr[n], theta_hat[1] .. theta_hat[p]
//   par: c[1] .. c[n], kappa[1] .. kappa[n] (damping only), Gamma[1][1] .. Gamma[p][p]
//   out: u, theta_hat_dot[1] .. theta_hat_dot[p], z[1] .. z[n]
#pragma once

#include "emit/unit.hpp"
#include "strict/problem.hpp"

#include <vector>

namespace tfgen::strict {

struct DesignOptions {
  // Test only: drop the term (d alpha_{i-1}/d theta_hat) Gamma tau_i from
  // alpha_i for this i (0: the design as specified). The identity of spec
  // section 3 must then fail (tests/strict_test.cpp).
  int drop_tuning_term_of_alpha = 0;
};

struct Design {
  Unit unit;                          // slots and outputs, in the order above
  std::size_t n = 0, p = 0;
  std::vector<Ex> x, yr, theta_hat;   // the inputs
  std::vector<Ex> c, kappa;           // kappa empty without damping
  std::vector<std::vector<Ex>> Gamma; // p x p
  std::vector<Ex> z, alpha;           // z_1..z_n, alpha_1..alpha_n
  std::vector<std::vector<Ex>> w;     // w_1..w_n, p entries each
  std::vector<Ex> f, beta_of;         // f_i as DAG nodes; beta_of[0] = beta(x)
  std::vector<std::vector<Ex>> phi;
  Ex u;
  std::vector<Ex> theta_hat_dot;      // Gamma tau_n
};

Design design(const Problem& pr, const DesignOptions& options = {});

}  // namespace tfgen::strict

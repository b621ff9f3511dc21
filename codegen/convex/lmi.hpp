// LMI synthesis of u = K x (spec section 2, (6.4)-(6.13)).
#pragma once

#include "convex/ldl.hpp"
#include "convex/problem.hpp"
#include "convex/sdp.hpp"

#include <Eigen/Dense>

namespace tfgen::convex {

struct Linear {
  RatMatrix A, B;      // exact where the Jacobians are
  bool from_file = false;
};

// A, B from the file, or the Jacobians of f and g at x = 0 with p at the
// centre of its box.
Linear linearize(const Problem& pr);
// The same at the parameter values p (one per parameter of the file).
Linear linearize_at(const Problem& pr, const std::vector<Rational>& p);

struct LmiCheck {  // independent of the solver, on K and P as emitted
  double max_real_eig = 0;   // of A + B K
  double min_eig_P = 0;
  double max_eig_lyap = 0;   // of P(A+BK) + (A+BK)^T P + 2 lambda P
  double norm_K = 0;         // largest singular value of K
  bool exact = false;        // the last two, exactly, by LDL^T
  bool ok = false;
  std::string why;            // where the exact check fails
};

// The margin t of a solve (of the problem scaled in time) that counts as a
// found gain; below it CSDP's answer is no evidence of feasibility.
constexpr double kMinMargin = 1e-7;

struct LmiResult {
  Linear lin;
  Rational decay;
  double gain_bound = 0;  // 0: none
  Eigen::MatrixXd Q, L, K, P;
  double margin = 0;  // t of the solve
  SdpSolution sdp;
  std::string sizes;
  LmiCheck check;
};

// Q >= tI, -(AQ + BL + (.)^T + 2 lambda Q) >= tI, Q <= I, ||L|| <= mu;
// max t (6.6). Throws InputError when no gain is found.
LmiResult synthesize_lmi(const Problem& pr, const Rational& decay, double gain_bound = 0);

LmiCheck check_lmi(const RatMatrix& A, const RatMatrix& B, const Eigen::MatrixXd& K, const Eigen::MatrixXd& P,
                   const Rational& decay);

}  // namespace tfgen::convex

// The hypotheses of Theorem 6 (spec 3.1-3.3) besides G >= 0, decided exactly
// on polynomials in the states x (and parameters p). One rule for the problem
// file's checks before solving (density_input.cpp) and for the certificate
// checker (certificate.cpp): each returns "" when the hypothesis holds, else
// one line saying why it is not proved (the caller prefixes the key: "b: ").
#pragma once

#include "convex/poly.hpp"

#include <string>
#include <vector>

namespace tfgen::convex {

using Symbols = std::vector<GiNaC::symbol>;

// b positive definite (spec 3.3): a quadratic form in x, free of p, whose
// matrix has an exact LDL^T with positive pivots; then b >= beta |x|^2 (d_b = 2).
std::string b_positive_definite(const GiNaC::ex& b, const Symbols& x, const Symbols& p);

// e > 0 on all of R^n, proved as e = e(0) + sum of positive multiples of even
// monomials (every exponent even) with e(0) > 0, so e >= e(0) > 0. `what`
// names e in the message ("h", "a"). A positive constant passes.
std::string positive_by_even_terms(const GiNaC::ex& e, const Symbols& x, const std::string& what);

// f(0, p) = 0 for every p, and the closed loop's F(0, p) = 0: "" or which
// component fails. `what` names the vector ("f", "F = f a + g c").
std::string vanishes_at_origin(const std::vector<GiNaC::ex>& v, const Symbols& x, const std::string& what);

// The degree d_h with h >= beta |x|^d_h for |x| >= 1 (precondition: h passes
// positive_by_even_terms): the smallest pure power x_i^e over i when every
// state has one, else 0 (h >= h(0) only).
int guaranteed_growth(const GiNaC::ex& h, const Symbols& x);

// Integrability of rho F / |x| on |x| >= 1 (spec 3.3): alpha d_b > D - 1 + n
// with d_b = 2 and D = deg_x F~ - d_h (F = F~ / h).
struct Integrability {
  int D = 0, bound = 0;  // bound = D - 1 + n; holds iff 2 alpha > bound
  bool holds = false;
  std::string text;  // "alpha*2 = 1 <= D - 1 + n = 2 (D = 1, n = 2)"
};
Integrability integrability(int degree_F_tilde, const GiNaC::ex& h, const Rational& alpha, const Symbols& x);

// The x-degree of a polynomial in (x, p) (0 for 0).
int x_degree(const GiNaC::ex& e, const Symbols& x);

}  // namespace tfgen::convex

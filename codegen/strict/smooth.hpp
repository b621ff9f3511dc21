// Spec section 1: f_i, phi_i and beta are smooth functions, and beta != 0.
// The design differentiates them (alpha_i holds derivatives of f_k, phi_k
// up to order n - k, u divides by beta), so each must be defined and smooth
// at the points the loop starts from: x = 0 (checked by tfgen strict when
// it reads the file) and the initial state (checked by tfsim strict).
//
// The check is structural and exact: every node of the expression's DAG is
// evaluated at the point (exact rationals; CLN floats at 70 digits where a
// function of a rational is irrational), and every operation must be
// analytic there: a division by a nonzero value, log, sqrt and a^r
// (r not an integer) of a positive value; sin, cos, exp, tanh everywhere.
// A composition of analytic functions is analytic, so then every partial
// derivative of every order exists at the point (in particular the n the
// design takes). Refused, with one line naming the key: division by zero,
// 0/0 (sin(x1)/x1 is undefined as written: a series or polynomial is not),
// log of 0 or of a negative number, sqrt or a^r at 0 (not differentiable)
// or of a negative number, and beta vanishing at the point.
#pragma once

#include "emit/dag.hpp"
#include "strict/problem.hpp"

#include <string>
#include <vector>

namespace tfgen::strict {

// A point of the state space: x_1..x_n exactly, and how messages name it
// ("x = 0", "x(0) = (0.5, 0, 0)").
struct Point {
  std::vector<Rational> x;
  std::string name;
};

Point origin(const Problem& pr);

// InputError "KEY: 'TEXT' is not defined at NAME (...)" for the first f_i,
// phi_i or beta that is not analytic at the point, or beta(point) = 0.
void check_smooth(const Problem& pr, const Point& at);

}  // namespace tfgen::strict

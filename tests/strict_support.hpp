// Shared by the strict-feedback tests: the problems, seeded points, and
// forward-mode dual numbers (the time derivative along the true plant,
// written here independently of Dag::diff).
#pragma once

#include "emit/evaluate.hpp"
#include "strict/design.hpp"
#include "strict/problem.hpp"

#include <cln/float.h>
#include <cln/rational.h>
#include <cln/real.h>

#include <random>
#include <string>
#include <vector>

namespace strict_test {

// The problems of the tests: n = 1 .. 5, p = 1 .. 3, elementary
// functions, known drift, beta(x) != 1, damping on and off.
inline const std::vector<std::string> kProblems = {
    "examples/strict/kkk_x1sq.json",     "examples/strict/pendulum.json",  "examples/strict/dc_motor.json",
    "tests/strict/n1_exp_damped.json",   "tests/strict/n2_poly_damped.json", "tests/strict/n4_rational_p3.json",
    "tests/strict/n5_elementary.json"};

inline tfgen::strict::Problem load(const std::string& rel) {
  return tfgen::strict::read_problem(std::string(TFGEN_SOURCE_DIR) + "/" + rel);
}

// A random rational k/8 in [lo8/8, hi8/8].
inline cln::cl_RA rand_rational(std::mt19937_64& rng, int lo8, int hi8) {
  return cln::cl_RA(std::uniform_int_distribution<int>(lo8, hi8)(rng)) / 8;
}

// A seeded point of the design's slots, exact: inputs in [-1/2, 1/2]
// (yr in [-1, 1]), c in [1, 3], kappa in [0, 1], Gamma = A A'/8 + I; and a
// true theta in [-2, 2].
struct ExactPoint {
  std::vector<cln::cl_RA> in, par, theta;
  std::vector<std::vector<cln::cl_RA>> Gamma;
};

inline ExactPoint exact_point(std::mt19937_64& rng, const tfgen::strict::Design& d) {
  ExactPoint pt;
  for (std::size_t i = 0; i < d.n; ++i) pt.in.push_back(rand_rational(rng, -4, 4));
  for (std::size_t j = 0; j <= d.n; ++j) pt.in.push_back(rand_rational(rng, -8, 8));
  for (std::size_t a = 0; a < d.p; ++a) pt.in.push_back(rand_rational(rng, -8, 8));
  for (std::size_t i = 0; i < d.n; ++i) pt.par.push_back(rand_rational(rng, 8, 24));
  for (std::size_t i = 0; i < d.kappa.size(); ++i) pt.par.push_back(rand_rational(rng, 0, 8));
  std::vector<std::vector<cln::cl_RA>> A(d.p, std::vector<cln::cl_RA>(d.p));
  for (auto& row : A)
    for (auto& a : row) a = rand_rational(rng, -8, 8);
  pt.Gamma.assign(d.p, std::vector<cln::cl_RA>(d.p));
  for (std::size_t a = 0; a < d.p; ++a)
    for (std::size_t b = 0; b < d.p; ++b) {
      cln::cl_RA s = a == b ? 1 : 0;
      for (std::size_t k = 0; k < d.p; ++k) s = s + A[a][k] * A[b][k] / 8;
      pt.Gamma[a][b] = s;
    }
  for (const auto& row : pt.Gamma)
    for (const auto& g : row) pt.par.push_back(g);
  for (std::size_t a = 0; a < d.p; ++a) pt.theta.push_back(rand_rational(rng, -16, 16));
  return pt;
}

// (value, time derivative), forward mode.
template <class T>
struct Dual {
  T v, d;
};
template <class T>
Dual<T> operator+(const Dual<T>& a, const Dual<T>& b) { return {a.v + b.v, a.d + b.d}; }
template <class T>
Dual<T> operator*(const Dual<T>& a, const Dual<T>& b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }

// The chain rule of each function, by hand: (f(a), f'(a) a').
template <class T, class F>
struct DualElementary {
  F f;  // the arithmetic's own functions (Elementary<T>)
  Dual<T> apply(tfgen::Fn fn, const tfgen::Rational& r, const Dual<T>& a) const {
    using tfgen::Fn;
    const T y = f.apply(fn, r, a.v);
    switch (fn) {
      case Fn::Sin: return {y, f.apply(Fn::Cos, r, a.v) * a.d};
      case Fn::Cos: return {y, T(-1) * f.apply(Fn::Sin, r, a.v) * a.d};
      case Fn::Exp: return {y, y * a.d};
      case Fn::Log: return {y, f.inverse(a.v) * a.d};
      case Fn::Tanh: return {y, (T(1) + T(-1) * y * y) * a.d};
      case Fn::Sqrt: return {y, f.inverse(T(2) * y) * a.d};
      case Fn::Pow: return {y, T(r) * y * f.inverse(a.v) * a.d};
    }
    throw std::logic_error("unknown function");
  }
  Dual<T> inverse(const Dual<T>& a) const {
    const T i = f.inverse(a.v);
    return {i, T(-1) * i * i * a.d};
  }
};

}  // namespace strict_test

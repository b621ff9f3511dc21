// The switching σ of the robust design (spec section 4) from its own
// definition, S_r' = (2r+1)!/(r!)² t^r (1 − t)^r, not from the generator's
// code: the values of the function variables (Layout::aux) at a point, in
// 120-digit CLN floats or exactly. Shared by robust_test and jacobian_test.
#pragma once

#include "tf/layout.hpp"

#include <cln/dfloat.h>
#include <cln/float.h>
#include <cln/real.h>

#include <vector>

namespace tfgen_test {

using F = cln::cl_F;
using tfgen::Layout;
using tfgen::Rational;

inline const cln::float_format_t kPrec = cln::float_format(120);
inline F fl(double x) { return cln::cl_float(cln::cl_DF(x), kPrec); }
inline F fl(const Rational& r) { return cln::cl_float(r, kPrec); }

// A rational in the number type of a test: a 120-digit float or exact.
template <class T> T num(const Rational& r);
template <> inline F num<F>(const Rational& r) { return fl(r); }
template <> inline Rational num<Rational>(const Rational& r) { return r; }

// Coefficients (t^0..t^{2r+1}) of S_r from S_r' = (2r+1)!/(r!)² t^r (1−t)^r, S_r(0) = 0.
inline std::vector<Rational> smoothstep_from_integral(int r) {
  std::vector<Rational> dpoly(2 * r + 1, 0);  // t^r (1 − t)^r
  Rational binom = 1;
  for (int j = 0; j <= r; ++j) {
    dpoly[r + j] = binom * (j % 2 ? -1 : 1);
    binom = binom * (r - j) / (j + 1);
  }
  Rational c = 1;
  for (int i = 2; i <= 2 * r + 1; ++i) c = c * i;
  Rational rf = 1;
  for (int i = 2; i <= r; ++i) rf = rf * i;
  c = c / (rf * rf);
  std::vector<Rational> S(2 * r + 2, 0);
  for (std::size_t i = 0; i < dpoly.size(); ++i) S[i + 1] = c * dpoly[i] / static_cast<int>(i + 1);
  return S;
}

// σ^{(k)}(s) for the switching function with M, σ_s and smoothness r.
template <class T>
T sigma_k(const T& s, const T& M, const T& ss, int r, int k) {
  if (s <= M) return num<T>(0);
  if (s >= 2 * M) return k == 0 ? ss : num<T>(0);
  std::vector<Rational> c = smoothstep_from_integral(r);
  for (int step = 0; step < k; ++step) {
    std::vector<Rational> d(c.size() - 1, 0);
    for (std::size_t i = 1; i < c.size(); ++i) d[i - 1] = c[i] * static_cast<int>(i);
    c = d;
  }
  const T t = s / M - 1;
  T acc = num<T>(0), tp = num<T>(1);
  for (const auto& ci : c) acc = acc + num<T>(ci) * tp, tp = tp * t;
  T scale = ss;
  for (int i = 0; i < k; ++i) scale = scale / M;
  return scale * acc;
}

// Values of the function variables (Layout::aux) at a point with s = ‖θ̂‖.
template <class T>
std::vector<T> aux_values(const Layout& L, const std::vector<T>& in, const std::vector<T>& par, int r, const T& s) {
  const T sr = cln::abs(in[L.rho_hat()]);
  const auto P = [&](std::uint32_t v) { return par[v - Layout::kParamBase]; };
  std::vector<T> a;
  for (int k = 0; k <= L.rho; ++k) a.push_back(sigma_k(s, P(L.M_theta()), P(L.sigma_s_theta()), r, k));
  a.push_back(cln::zerop(s) ? num<T>(0) : num<T>(1) / s);
  for (int k = 0; k <= L.rho; ++k) a.push_back(sigma_k(sr, P(L.M_rho()), P(L.sigma_s_rho()), r, k));
  a.push_back(cln::minusp(in[L.rho_hat()]) ? num<T>(-1) : num<T>(1));
  return a;
}

// Which σ region s lies in: 0 for s ≤ M, 1 between, 2 for s ≥ 2M.
inline int region(double s, double M) { return s <= M ? 0 : s >= 2 * M ? 2 : 1; }

}  // namespace tfgen_test

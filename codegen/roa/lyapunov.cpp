// V: the default x'Px of the linearisation (spec section 2), a given V, V'
// and the degrees the programs need.
#include "roa/closed_loop.hpp"

#include "convex/ldl.hpp"
#include "emit/numbers.hpp"
#include "linalg/linalg.hpp"

#include <Eigen/Dense>
#include <cln/real.h>
#include <fmt/format.h>

#include <optional>

namespace tfgen::roa {
namespace {

// M y = r exactly (Gauss-Jordan); nullopt when M is singular.
std::optional<std::vector<Rational>> solve_square(RatMatrix M, std::vector<Rational> r) {
  const std::size_t k = M.size();
  for (std::size_t col = 0; col < k; ++col) {
    std::size_t p = col;
    while (p < k && cln::zerop(M[p][col])) ++p;
    if (p == k) return std::nullopt;
    std::swap(M[p], M[col]);
    std::swap(r[p], r[col]);
    for (std::size_t i = 0; i < k; ++i) {
      if (i == col || cln::zerop(M[i][col])) continue;
      const Rational f = M[i][col] / M[col][col];
      for (std::size_t j = col; j < k; ++j) M[i][j] -= f * M[col][j];
      r[i] -= f * r[col];
    }
  }
  for (std::size_t i = 0; i < k; ++i) r[i] /= M[i][i];
  return r;
}

// The first eigenvalue of A with Re >= 0, as text ("1 + 0.5i").
std::string unstable_eigenvalue(const RatMatrix& A) {
  Eigen::MatrixXd E(A.size(), A.size());
  for (std::size_t i = 0; i < A.size(); ++i)
    for (std::size_t j = 0; j < A.size(); ++j) E(i, j) = cln::double_approx(A[i][j]);
  const Eigen::VectorXcd ev = linalg::eigenvalues(E);
  for (int i = 0; i < ev.size(); ++i)
    if (ev(i).real() >= -1e-12) return fmt::format("{:.6g}{:+.6g}i", ev(i).real(), ev(i).imag());
  return "on the imaginary axis or right of it";
}

}  // namespace

GiNaC::ex default_V(const ClosedLoop& cl) {
  const RatMatrix A = linearisation(cl);
  const std::size_t n = A.size();
  std::vector<std::pair<std::size_t, std::size_t>> idx;  // P_ij, i <= j
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) idx.emplace_back(i, j);
  const auto var = [&](std::size_t i, std::size_t j) {
    if (i > j) std::swap(i, j);
    for (std::size_t k = 0; k < idx.size(); ++k)
      if (idx[k] == std::make_pair(i, j)) return k;
    return idx.size();
  };
  RatMatrix M(idx.size(), std::vector<Rational>(idx.size(), 0));
  std::vector<Rational> r(idx.size(), 0);
  for (std::size_t e = 0; e < idx.size(); ++e) {  // (A'P + PA)_ij = sum_k A_ki P_kj + P_ik A_kj = -delta_ij
    const auto [i, j] = idx[e];
    for (std::size_t k = 0; k < n; ++k) M[e][var(k, j)] += A[k][i], M[e][var(i, k)] += A[k][j];
    r[e] = i == j ? -1 : 0;
  }
  const auto P = solve_square(M, r);
  const std::string why = "the linearisation A = dF/dx(0) is not Hurwitz (eigenvalue " + unstable_eigenvalue(A) +
                          "): there is no region of attraction to certify";
  if (!P) throw InputError("f: " + why);
  RatMatrix Pm(n, std::vector<Rational>(n, 0));
  GiNaC::ex V = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      Pm[i][j] = (*P)[var(i, j)];
      V += GiNaC::numeric(Pm[i][j]) * cl.pr.x[i] * cl.pr.x[j];
    }
  if (!convex::ldl_definiteness(Pm).pd) throw InputError("f: " + why);  // A'P + PA = -I with P > 0 iff A Hurwitz
  return GiNaC::expand(V);
}

GiNaC::ex parse_V(const ClosedLoop& cl, const std::string& text, const std::string& key) {
  GiNaC::symtab t;
  for (std::size_t i = 0; i < cl.pr.n(); ++i) t[cl.pr.states[i]] = cl.pr.x[i];
  const GiNaC::ex V = GiNaC::expand(convex::parse_expr(text, t, key));
  if (!convex::is_rational_polynomial(V, cl.pr.x))
    throw InputError(key + ": '" + text + "' is not a polynomial in the states with rational coefficients");
  GiNaC::exmap zero;
  for (const auto& s : cl.pr.x) zero[s] = 0;
  if (!V.subs(zero).is_zero()) throw InputError(key + ": V(0) must be 0");
  if (V.is_zero()) throw InputError(key + ": V is zero, not positive definite");
  return V;
}

GiNaC::ex vdot(const GiNaC::ex& V, const std::vector<GiNaC::ex>& F, const Symbols& x) {
  GiNaC::ex e = 0;
  for (std::size_t i = 0; i < x.size(); ++i) e += V.diff(x[i]) * F[i];
  return GiNaC::expand(e);
}

RatMatrix quadratic_matrix(const GiNaC::ex& V, const Symbols& x, const Symbols& p) {
  Symbols xp(x);
  xp.insert(xp.end(), p.begin(), p.end());
  const Terms t = convex::terms_of(V, xp);
  RatMatrix M(x.size(), std::vector<Rational>(x.size(), 0));
  for (const auto& [m, c] : t) {
    if (convex::degree(m) != 2) return {};
    std::vector<std::size_t> at;
    for (std::size_t k = 0; k < m.size(); ++k)
      for (int e = 0; e < m[k]; ++e) at.push_back(k);
    if (at[0] >= x.size() || at[1] >= x.size()) return {};  // a parameter
    if (at[0] == at[1]) M[at[0]][at[0]] = c;
    else M[at[0]][at[1]] = M[at[1]][at[0]] = c / 2;
  }
  return M;
}

namespace {
std::vector<int> x_degrees(const GiNaC::ex& e, const Symbols& x) {
  std::vector<int> ds;
  const GiNaC::ex s = GiNaC::expand(e);
  const GiNaC::ex terms = GiNaC::is_a<GiNaC::add>(s) ? s : GiNaC::ex(GiNaC::lst{s});
  for (std::size_t i = 0; i < terms.nops(); ++i) {
    int d = 0;
    for (const auto& v : x) d += terms.op(i).degree(v);
    if (!terms.op(i).is_zero()) ds.push_back(d);
  }
  return ds;
}
}  // namespace

int low_degree(const GiNaC::ex& e, const Symbols& x) {
  const auto ds = x_degrees(e, x);
  return ds.empty() ? 0 : *std::min_element(ds.begin(), ds.end());
}

int high_degree(const GiNaC::ex& e, const Symbols& x) {
  const auto ds = x_degrees(e, x);
  return ds.empty() ? 0 : *std::max_element(ds.begin(), ds.end());
}

GiNaC::ex homogeneous_part(const GiNaC::ex& e, const Symbols& x, int k) {
  const GiNaC::ex s = GiNaC::expand(e);
  const GiNaC::ex terms = GiNaC::is_a<GiNaC::add>(s) ? s : GiNaC::ex(GiNaC::lst{s});
  GiNaC::ex out = 0;
  for (std::size_t i = 0; i < terms.nops(); ++i) {
    int d = 0;
    for (const auto& v : x) d += terms.op(i).degree(v);
    if (d == k) out += terms.op(i);
  }
  return out;
}

}  // namespace tfgen::roa

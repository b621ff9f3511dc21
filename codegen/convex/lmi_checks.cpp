// The checks of spec 2.1 after the solve, without the solver: the poles in
// the region at every point of the box, the exact Lyapunov inequality, the H2
// norm from the Lyapunov equation, the H-infinity norm by bisection on the
// Hamiltonian's imaginary-axis eigenvalues.
#include "convex/lmi_design.hpp"

#include "emit/numbers.hpp"
#include "linalg/linalg.hpp"

#include <cln/real.h>

#include <algorithm>
#include <cmath>

namespace tfgen::convex {

Eigen::MatrixXd eigen_of(const RatMatrix& M) {
  Eigen::MatrixXd E(M.size(), M.empty() ? 0 : M[0].size());
  for (std::size_t i = 0; i < M.size(); ++i)
    for (std::size_t j = 0; j < M[i].size(); ++j) E(i, j) = cln::double_approx(M[i][j]);
  return E;
}

// ||C (sI - A)^-1 Bw||_2^2 = trace(C X C^T) with A X + X A^T + Bw Bw^T = 0
// (the controllability Gramian), solved as (I (x) A + A (x) I) vec X = -vec Bw Bw^T.
double h2_norm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bw, const Eigen::MatrixXd& C) {
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  // vec column-major: vec(A X) = (I (x) A) vec X, vec(X A^T) = (A (x) I) vec X.
  Eigen::MatrixXd KK(n * n, n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) KK.block(i * n, j * n, n, n) = A(i, j) * I + (i == j ? A : Eigen::MatrixXd::Zero(n, n));
  const Eigen::MatrixXd BB = Bw * Bw.transpose();
  const Eigen::VectorXd x = KK.fullPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(BB.data(), n * n));
  const Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  return std::sqrt(std::max(0.0, (C * X * C.transpose()).trace()));
}

namespace {

// H = [[A, Bw Bw^T / g^2], [-C^T C, -A^T]] has an eigenvalue on the imaginary
// axis iff g <= ||G||_inf (A Hurwitz, no feedthrough).
bool imaginary_eigenvalue(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bw, const Eigen::MatrixXd& C, double g) {
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, Bw * Bw.transpose() / (g * g), -C.transpose() * C, -A.transpose();
  const Eigen::VectorXcd ev = linalg::eigenvalues(H);
  for (int i = 0; i < ev.size(); ++i)
    if (std::abs(ev(i).real()) < 1e-9 * (1 + std::abs(ev(i)))) return true;
  return false;
}

}  // namespace

double hinf_norm(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bw, const Eigen::MatrixXd& C) {
  // Below: the gain at s = 0; above: doubled until the Hamiltonian has no imaginary eigenvalue.
  double lo = linalg::largest_singular_value(C * A.fullPivLu().solve(Bw)), hi = 2 * lo + 1e-12;
  while (imaginary_eigenvalue(A, Bw, C, hi) && hi < 1e300) hi *= 2;
  for (int k = 0; k < 200 && hi - lo > 1e-10 * hi; ++k) {
    const double mid = (lo + hi) / 2;
    (imaginary_eigenvalue(A, Bw, C, mid) ? lo : hi) = mid;
  }
  return hi;
}

Rational certified_decay(const DesignOptions& o) {
  Rational d = o.decay;
  for (const auto& g : o.regions)
    if (g.kind == Region::HalfPlane && g.a > cln::double_approx(d)) d = exact(g.a);
  return d;
}

VertexCheck check_vertex(const Plant& pl, const Eigen::MatrixXd& K, const Eigen::MatrixXd& P, const DesignOptions& o) {
  VertexCheck v;
  for (const auto& p : pl.p) v.p.push_back(cln::double_approx(p));
  v.poles = linalg::eigenvalues(eigen_of(pl.lin.A) + eigen_of(pl.lin.B) * K);
  const double decay = cln::double_approx(o.decay);
  v.in_regions = true;
  for (int i = 0; i < v.poles.size(); ++i) {
    v.in_regions = v.in_regions && v.poles(i).real() < -decay;
    for (const auto& g : o.regions) v.in_regions = v.in_regions && in_region(g, v.poles(i));
  }
  if (P.size()) v.lyap = check_lmi(pl.lin.A, pl.lin.B, K, P, certified_decay(o));
  return v;
}

}  // namespace tfgen::convex

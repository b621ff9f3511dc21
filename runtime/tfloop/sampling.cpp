#include "tfloop/sampling.hpp"

#include "linalg/linalg.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

namespace tfgen::rt {

namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

// The blocks of the linearised loop at (t, s): plant x' = A x + b u, controller
// c' = F c + e_λn u + B_y y with u held, u = U_c c + U_y y.
struct Blocks {
  Mat A, F;
  Vec b, By, Uc;
  double Uy = 0, max_re = 0;  // max Re λ of the continuous loop's (x, c) block
  int n = 0, nc = 0, lam_n = 0;  // lam_n: the row of λ_n in c
};

Blocks blocks(ClosedLoop& loop, const double* s, double t) {
  const int N = loop.size(), n = loop.n(), c0 = loop.eta0(), nc = loop.ref0() - c0;
  std::vector<double> Jv(static_cast<std::size_t>(N * N)), dfdt(static_cast<std::size_t>(N));
  loop.jacobian(s, t, Jv.data(), dfdt.data());
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(Jv.data(), N, N);
  Blocks B;
  B.n = n, B.nc = nc, B.lam_n = loop.lambda0() + n - 1 - c0;
  // ∂u/∂s is the λ_n row less A0's: λ_n' = −k_n λ_1 + u.
  Vec du = J.row(loop.lambda0() + n - 1).transpose();
  du[loop.lambda0()] += loop.gains().k[n - 1];
  B.Uc = du.segment(c0, nc);
  B.Uy = du[loop.x0()];
  // The plant: x' = Ap x + bp u, so J_xx = Ap + bp U_y e_1ᵀ; bp from J_x,c = bp U_c at a nonzero U_c entry.
  std::vector<double> e(n, 0.0), d(n);
  loop.plant().derivative(e.data(), 0.0, 1.0, d.data());
  B.b = Eigen::Map<const Vec>(d.data(), n);
  B.A = J.block(loop.x0(), loop.x0(), n, n);
  B.A.col(0) -= B.b * B.Uy;
  // The controller at held u: its rows of J less u's share (λ_n only); ∂c'/∂y is the x_1 column.
  B.F = J.block(c0, c0, nc, nc);
  B.F.row(B.lam_n) -= B.Uc.transpose();
  B.By = J.block(c0, loop.x0(), nc, 1);
  B.By[B.lam_n] -= B.Uy;
  Mat C(n + nc, n + nc);  // x and c are contiguous from x0 = 0
  C = J.block(loop.x0(), loop.x0(), n + nc, n + nc);
  B.max_re = linalg::eigenvalues(C).real().maxCoeff();
  return B;
}

// R(z) and P(z) of the step at z = T F.
void stage_polynomials(const Mat& Z, FirmwareStep step, Mat& R, Mat& P) {
  const Mat I = Mat::Identity(Z.rows(), Z.cols());
  if (step == FirmwareStep::Euler) {
    R = I + Z, P = I;
    return;
  }
  const Mat Z2 = Z * Z, Z3 = Z2 * Z;
  R = I + Z + Z2 / 2 + Z3 / 6 + Z3 * Z / 24;
  P = I + Z / 2 + Z2 / 6 + Z3 / 24;
}

}  // namespace

PeriodRadius period_spectral_radius(ClosedLoop& loop, const double* s, double t, double T, FirmwareStep step) {
  const Blocks B = blocks(loop, s, t);
  const int n = B.n, nc = B.nc;
  // e^{A T} and Γ(T) from the exponential of [[A, b], [0, 0]] T.
  Mat E = Mat::Zero(n + 1, n + 1);
  E.topLeftCorner(n, n) = B.A * T;
  E.topRightCorner(n, 1) = B.b * T;
  const Mat X = E.exp();
  const Mat Phi = X.topLeftCorner(n, n);
  const Vec Gb = X.topRightCorner(n, 1);
  Mat R, P;
  stage_polynomials(B.F * T, step, R, P);
  Vec eu = Vec::Zero(nc);
  eu[B.lam_n] = 1;
  Mat M(n + nc, n + nc);
  // u_k = U_c c + U_y x_1
  M.topLeftCorner(n, n) = Phi;
  M.topLeftCorner(n, n).col(0) += Gb * B.Uy;
  M.topRightCorner(n, nc) = Gb * B.Uc.transpose();
  const Mat TP = T * P;
  M.bottomLeftCorner(nc, n) = Mat::Zero(nc, n);
  M.bottomLeftCorner(nc, n).col(0) = TP * (eu * B.Uy + B.By);
  M.bottomRightCorner(nc, nc) = R + TP * eu * B.Uc.transpose();
  const double cont = std::exp(T * B.max_re);
  if (!M.allFinite()) return {INFINITY, cont};
  return {linalg::eigenvalues(M).cwiseAbs().maxCoeff(), cont};
}

double sampling_limit(ClosedLoop& loop, const std::vector<std::pair<double, std::vector<double>>>& states,
                      FirmwareStep step, double t_lo, double t_hi) {
  auto stable = [&](double T) {
    for (const auto& [t, s] : states) {
      const PeriodRadius r = period_spectral_radius(loop, s.data(), t, T, step);
      if (r.sampled > std::max(1.0, r.continuous) * (1 + 1e-3)) return false;
    }
    return true;
  };
  if (!stable(t_lo)) return t_lo;
  if (stable(t_hi)) return t_hi;
  double lo = std::log(t_lo), hi = std::log(t_hi);
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (stable(std::exp(mid)) ? lo : hi) = mid;
  }
  return std::exp(lo);
}

}  // namespace tfgen::rt

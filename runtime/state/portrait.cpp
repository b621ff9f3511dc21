#include "state/portrait.hpp"

#include "linalg/linalg.hpp"
#include "state/run.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace tfgen::rt::state {

std::vector<std::vector<double>> boundary_points(const Plane& pl, int per_side) {
  std::vector<std::vector<double>> pts;
  const double ci[4] = {pl.lo_i, pl.hi_i, pl.hi_i, pl.lo_i}, cj[4] = {pl.lo_j, pl.lo_j, pl.hi_j, pl.hi_j};
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < per_side; ++k) {  // from corner `side` towards the next, the next corner excluded
      const double s = static_cast<double>(k) / per_side;
      std::vector<double> x = pl.base;
      x[static_cast<std::size_t>(pl.i)] = ci[side] + s * (ci[(side + 1) % 4] - ci[side]);
      x[static_cast<std::size_t>(pl.j)] = cj[side] + s * (cj[(side + 1) % 4] - cj[side]);
      pts.push_back(x);
    }
  return pts;
}

namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

Vec field(const System& sys, const std::vector<double>& p, const Vec& x) {
  Vec dx(x.size());
  sys.rhs(x.data(), p.data(), dx.data());
  return dx;
}

// ∂x'/∂x by central differences.
Mat jacobian(const System& sys, const std::vector<double>& p, const Vec& x) {
  const auto n = x.size();
  Mat J(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double h = 1e-6 * std::max(1.0, std::fabs(x[k]));
    Vec a = x, b = x;
    a[k] += h, b[k] -= h;
    J.col(k) = (field(sys, p, a) - field(sys, p, b)) / (2 * h);
  }
  return J;
}

// Newton's method from x; false when it does not reach |x'| < 1e-10. Two
// more steps then polish x to rounding (an equilibrium at 0 comes out 0).
bool newton(const System& sys, const std::vector<double>& p, Vec& x) {
  int polish = 2;
  for (int it = 0; it < 60 && polish > 0; ++it) {
    const Vec F = field(sys, p, x);
    if (!F.allFinite()) return false;
    if (F.norm() < 1e-10) --polish;
    const Vec step = jacobian(sys, p, x).fullPivLu().solve(F);
    if (!step.allFinite()) return false;
    x -= step;
    if (x.norm() > 1e8) return false;
  }
  return field(sys, p, x).norm() < 1e-10;
}

std::string type_of(const std::vector<std::complex<double>>& ev) {
  int neg = 0, pos = 0;
  for (const auto& l : ev) {
    if (std::fabs(l.real()) < 1e-9) return "degenerate";
    (l.real() < 0 ? neg : pos)++;
  }
  return pos == 0 ? "stable" : neg == 0 ? "unstable" : "saddle";
}

}  // namespace

std::vector<Equilibrium> equilibria(const System& sys, const std::vector<double>& p, const Plane& pl) {
  constexpr int kGrid = 12;  // starts per axis
  const auto n = static_cast<Eigen::Index>(pl.base.size());
  std::vector<Vec> found;
  for (int a = 0; a <= kGrid; ++a)
    for (int b = 0; b <= kGrid; ++b) {
      Vec x = Eigen::Map<const Vec>(pl.base.data(), n);
      x[pl.i] = pl.lo_i + (pl.hi_i - pl.lo_i) * a / kGrid;
      x[pl.j] = pl.lo_j + (pl.hi_j - pl.lo_j) * b / kGrid;
      if (!newton(sys, p, x)) continue;
      const double slack = 1e-9 * (1 + std::fabs(pl.hi_i - pl.lo_i) + std::fabs(pl.hi_j - pl.lo_j));
      if (x[pl.i] < pl.lo_i - slack || x[pl.i] > pl.hi_i + slack || x[pl.j] < pl.lo_j - slack || x[pl.j] > pl.hi_j + slack)
        continue;
      for (auto& v : x) v = std::fabs(v) < 1e-14 ? 0.0 : v;  // no "-0" or 1e-17 in the report
      if (std::none_of(found.begin(), found.end(), [&](const Vec& y) { return (y - x).norm() < 1e-6; }))
        found.push_back(x);
    }
  std::sort(found.begin(), found.end(), [](const Vec& a, const Vec& b) {
    return std::lexicographical_compare(a.data(), a.data() + a.size(), b.data(), b.data() + b.size());
  });
  std::vector<Equilibrium> out;
  for (const Vec& x : found) {
    Equilibrium e;
    e.x.assign(x.data(), x.data() + x.size());
    const Eigen::VectorXcd ev = linalg::eigenvalues(jacobian(sys, p, x));
    for (Eigen::Index k = 0; k < n; ++k) e.eigenvalues.push_back(ev[k]);
    std::sort(e.eigenvalues.begin(), e.eigenvalues.end(),
              [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
    e.type = type_of(e.eigenvalues);
    out.push_back(e);
  }
  return out;
}

}  // namespace tfgen::rt::state

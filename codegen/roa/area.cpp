#include "roa/area.hpp"

#include "linalg/linalg.hpp"

#include <Eigen/Dense>
#include <cln/real.h>

#include <array>
#include <cmath>

namespace tfgen::roa {
namespace {

struct Poly2 {  // V(x1, x2) in doubles
  static constexpr int kMaxDegree = 15;
  std::vector<std::pair<std::array<int, 2>, double>> t;
  double operator()(double a, double b) const {  // powers by products (std::pow took half of a run)
    std::array<double, kMaxDegree + 1> pa{}, pb{};
    pa[0] = pb[0] = 1;
    for (int k = 1; k <= kMaxDegree; ++k) pa[k] = pa[k - 1] * a, pb[k] = pb[k - 1] * b;
    double s = 0;
    for (const auto& [e, c] : t) s += c * pa[e[0]] * pb[e[1]];
    return s;
  }
};

// The first r > 0 with V(r u) >= gamma along the direction u.
double first_crossing(const Poly2& V, double c, double s, double gamma) {
  double hi = 1e-3;
  while (V(hi * c, hi * s) < gamma && hi < 1e6) hi *= 2;
  const int steps = 400;
  double lo = 0;
  for (int k = 1; k <= steps; ++k) {  // the first step of a fine march that crosses, then bisection
    const double r = hi * k / steps;
    if (V(r * c, r * s) >= gamma) {
      hi = r;
      break;
    }
    lo = r;
  }
  for (int k = 0; k < 60; ++k) {
    const double m = (lo + hi) / 2;
    (V(m * c, m * s) >= gamma ? hi : lo) = m;
  }
  return (lo + hi) / 2;
}

}  // namespace

SetSize set_size(const ClosedLoop& cl, const GiNaC::ex& V, const Rational& gamma) {
  SetSize out;
  const double g = cln::double_approx(gamma);
  const RatMatrix P = quadratic_matrix(V, cl.x(), cl.pr.p);
  if (!P.empty()) {
    Eigen::MatrixXd E(P.size(), P.size());
    for (std::size_t i = 0; i < P.size(); ++i)
      for (std::size_t j = 0; j < P.size(); ++j) E(i, j) = cln::double_approx(P[i][j]);
    const Eigen::VectorXd ev = linalg::symmetric_eigenvalues(E);
    for (int i = ev.size() - 1; i >= 0; --i) out.semi_axes.push_back(std::sqrt(g / ev(i)));
    if (P.size() == 2) out.area = M_PI * g / std::sqrt(E.determinant()), out.how = "exact: pi gamma / sqrt(det P)";
    return out;
  }
  if (cl.pr.n() != 2) return out;
  Poly2 p;
  for (const auto& [m, c] : convex::terms_of(V, cl.xp())) {
    if (m[0] > Poly2::kMaxDegree || m[1] > Poly2::kMaxDegree) return out;  // no area (V has degree <= 6)
    p.t.push_back({{m[0], m[1]}, cln::double_approx(c)});
  }
  const int rays = 3600;
  for (int k = 0; k < rays; ++k) {
    const double th = 2 * M_PI * (k + 0.5) / rays, r = first_crossing(p, std::cos(th), std::sin(th), g);
    out.area += 0.5 * r * r * (2 * M_PI / rays);
  }
  out.how = "polar integration over 3600 rays (the part of {V < gamma} star-shaped about 0)";
  return out;
}

}  // namespace tfgen::roa

#include "sim/poly.hpp"

#include "linalg/linalg.hpp"

#include <Eigen/Dense>

#include <stdexcept>

namespace tfgen::rt {

Poly poly_mul(const Poly& a, const Poly& b) {
  Poly r(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

std::vector<std::complex<double>> poly_roots(const Poly& p) {
  if (p.empty() || p[0] == 0.0) throw std::invalid_argument("poly_roots: zero leading coefficient");
  const int d = static_cast<int>(p.size()) - 1;
  if (d == 0) return {};
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(d, d);
  for (int j = 0; j < d; ++j) C(0, j) = -p[j + 1] / p[0];
  for (int i = 1; i < d; ++i) C(i, i - 1) = 1.0;
  const Eigen::VectorXcd ev = linalg::eigenvalues(C);
  return {ev.data(), ev.data() + d};
}

bool is_hurwitz(const Poly& p) {
  for (const auto& r : poly_roots(p))
    if (!(r.real() < 0.0)) return false;
  return true;
}

}  // namespace tfgen::rt

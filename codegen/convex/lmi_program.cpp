#include "convex/lmi_program.hpp"

namespace tfgen::convex {

LmiVars LmiProgram::zero() const {
  return {Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(m, n), Eigen::MatrixXd::Zero(nw, nw),
          Eigen::VectorXd::Zero(ns)};
}

LmiVars LmiProgram::values(const std::vector<double>& y) const {
  LmiVars v = zero();
  std::size_t k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) v.Q(i, j) = v.Q(j, i) = y[k++];
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) v.L(i, j) = y[k++];
  for (int i = 0; i < ns; ++i) v.s(i) = y[k++];
  for (int i = 0; i < nw; ++i)
    for (int j = i; j < nw; ++j) v.W(i, j) = v.W(j, i) = y[k++];
  return v;
}

LmiVars LmiProgram::unit(int i) const {
  std::vector<double> y(static_cast<std::size_t>(count()), 0);
  y[static_cast<std::size_t>(i)] = 1;
  return values(y);
}

Sdp LmiProgram::sdp() const {
  Sdp s;
  const LmiVars z = zero();
  std::vector<Eigen::MatrixXd> F0;
  for (const auto& b : blocks) {
    F0.push_back(b.F(z));
    s.blocks.push_back({static_cast<int>(F0.back().rows()), false});
  }
  const auto entries = [](int b, const Eigen::MatrixXd& M, double sign, std::vector<SdpEntry>& out) {
    for (int i = 0; i < M.rows(); ++i)
      for (int j = i; j < M.cols(); ++j)
        if (M(i, j) != 0) out.push_back({b, i, j, sign * M(i, j)});
  };
  for (std::size_t b = 0; b < blocks.size(); ++b) entries(static_cast<int>(b), F0[b], -1, s.C);
  for (int i = 0; i < count(); ++i) {
    const LmiVars e = unit(i);
    std::vector<SdpEntry> row;
    for (std::size_t b = 0; b < blocks.size(); ++b) entries(static_cast<int>(b), blocks[b].F(e) - F0[b], 1, row);
    s.A.push_back(row);
    s.a.push_back(objective(e));
  }
  return s;
}

}  // namespace tfgen::convex

// A program of linear matrix inequalities in the variables of spec 2.1
// (Q symmetric n x n, L m x n, scalars s, W symmetric w x w), each block an
// affine map F with F(v) >= 0, and a linear objective to minimise; turned
// into CSDP's dual form (sdp.hpp): y the variables, Z = sum y_i A_i - C with
// A_i = F(e_i) - F(0) and C = -F(0).
#pragma once

#include "convex/sdp.hpp"

#include <Eigen/Dense>

#include <functional>
#include <string>
#include <vector>

namespace tfgen::convex {

struct LmiVars {
  Eigen::MatrixXd Q, L, W;
  Eigen::VectorXd s;
};

struct LmiProgram {
  int n = 0, m = 0, ns = 0, nw = 0;  // sizes of Q, L (m x n), s, W
  struct Block {
    std::function<Eigen::MatrixXd(const LmiVars&)> F;  // affine, symmetric
    std::string name;
  };
  std::vector<Block> blocks;
  std::function<double(const LmiVars&)> objective;  // linear, minimised

  int count() const { return n * (n + 1) / 2 + m * n + ns + nw * (nw + 1) / 2; }
  LmiVars zero() const;
  LmiVars unit(int i) const;                       // the i-th variable = 1
  LmiVars values(const std::vector<double>& y) const;
  Sdp sdp() const;
};

}  // namespace tfgen::convex

// Phase portraits (thesis Figures 6.3-6.5, 7.1): initial states on the
// boundary of a box in the plane of two states, and the equilibria of the
// closed loop in that box (Newton from a grid of starts, classified by the
// eigenvalues of the Jacobian).
#pragma once

#include "state/system.hpp"

#include <complex>
#include <string>
#include <vector>

namespace tfgen::rt::state {

// The plane of states i and j over [lo_i, hi_i] x [lo_j, hi_j]; every other
// state keeps its value in `base`.
struct Plane {
  int i = 0, j = 1;
  double lo_i = -1, hi_i = 1, lo_j = -1, hi_j = 1;
  std::vector<double> base;  // n values
};

// 4 * per_side points, counter-clockwise from (lo_i, lo_j), corners once.
std::vector<std::vector<double>> boundary_points(const Plane& plane, int per_side);

struct Equilibrium {
  std::vector<double> x;
  std::string type;  // "stable", "unstable", "saddle" or "degenerate" (an eigenvalue with |Re| < 1e-9)
  std::vector<std::complex<double>> eigenvalues;  // of the closed loop's Jacobian, by central differences
};

// The equilibria x' = 0 whose (i, j) coordinates lie in the plane's box, in
// lexicographic order, each once (to 1e-6).
std::vector<Equilibrium> equilibria(const System& sys, const std::vector<double>& p, const Plane& plane);

}  // namespace tfgen::rt::state

// The size of a certified set of two states (spec section 2's output).
#pragma once

#include "roa/closed_loop.hpp"

#include <string>
#include <vector>

namespace tfgen::roa {

struct SetSize {
  double area = 0;
  std::string how;                 // "exact: pi gamma / sqrt(det P)" or "polar integration, 3600 rays"
  std::vector<double> semi_axes;   // quadratic V (any n)
};

// Quadratic V: the area (n = 2) exactly and the semi-axes sqrt(gamma / eig P);
// otherwise (n = 2) the area of the part of {V < gamma} star-shaped about 0,
// by a deterministic polar integration. Area 0 for n != 2.
SetSize set_size(const ClosedLoop& cl, const GiNaC::ex& V, const Rational& gamma);

}  // namespace tfgen::roa

// The V-s iteration (spec region-of-attraction.md section 3): a V of degree
// 2, 4 or 6 that certifies a larger set, by alternating two convex programs.
#pragma once

#include "roa/closed_loop.hpp"

#include <string>

namespace tfgen::roa {

struct Search {
  GiNaC::ex V;       // the best iterate (rational coefficients), scaled to level about 1
  std::string how;   // "V-s iteration: degree 4, 6 round(s), beta 1.3"
  std::vector<double> beta;  // the improving betas
  std::vector<GiNaC::ex> candidates;  // every improving iterate, the best first (V is the first)
  int d = 1;                 // the d of (R1) used (the final certificate's too)
};

// From V0 (quadratic, positive definite), at most `iterations` rounds; every
// iterate kept is a valid (numerical) certificate; the caller certifies the
// best one exactly by (R1). shape: q as text ("" = V0). d: of (R1) (0 = default).
Search search_V(const ClosedLoop& cl, const GiNaC::ex& V0, int degree, int iterations, int d, const std::string& shape);

}  // namespace tfgen::roa

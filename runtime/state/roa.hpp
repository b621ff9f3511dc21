// A certified region of attraction beside the simulation (spec
// region-of-attraction.md section 5): the set Omega_gamma = {x : V(x, p) < gamma}
// (its connected component around 0)
// of a certificate NAME.roa.json (section 4), which samples fall inside it,
// whether every one of those converged (they must: a certified set is an inner
// estimate), how much of the sampled basin it covers, and the curve
// {V = gamma} in a plane for the figures.
#pragma once

#include "state/basin.hpp"

#include <string>
#include <vector>

namespace tfgen::rt::state {

struct RoaTerm {
  double c = 0;
  std::vector<int> e;  // exponents over (x1..xn, p1..pq)
};

struct RoaSet {
  std::string file, V_text, gamma_text;  // as the certificate writes them
  std::vector<RoaTerm> V;
  double gamma = 0;  // the certificate's rational gamma rounded down
  int n = 0;         // states (the parameters follow them in RoaTerm::e)

  // V(x, p) in doubles; `bound` (optional) receives a bound on its rounding error.
  double value(const double* x, const double* p, double* bound = nullptr) const;
  // x is in the set the certificate covers, the connected component of {V < gamma}
  // that holds 0: the segment from 0 to x lies in {V < gamma}, even with the
  // rounding of V's evaluation against it (for a star-shaped set: x in the set).
  // t_max < 1: the segment from 0 to t_max x.
  bool inside(const double* x, const double* p, double t_max = 1) const;
  // V(t x, p) = sum_k h_k t^k: the h_k at (x, p), and a bound on the rounding error on t in [0, 1].
  std::vector<double> along_ray(const double* x, const double* p, double& err) const;
};

// What a basin (one parameter value) says of the certified set.
struct RoaCount {
  long long inside = 0, inside_converged = 0, converged = 0;
  std::vector<long long> failed;  // samples inside that did not converge, in draw order
  // (inside and converged) / converged: the share of the sampled basin the set covers; NaN without a converged sample.
  double coverage() const;
};

RoaCount roa_count(const RoaSet& set, const BasinResult& basin, const std::vector<double>& p);

// The boundary of the certified set (the part of {V = gamma} whose points x
// have the segment [0, 0.98 x] inside) in the plane of states (i, j) through
// `base`, over [lo_i, hi_i] x [lo_j, hi_j]: marching squares on a cells x cells grid,
// each segment two "xi,xj" lines and a blank line (gnuplot's data blocks),
// after a header line "NAME_i,NAME_j".
std::string roa_curve(const RoaSet& set, const std::vector<std::string>& names, const std::vector<double>& base,
                      const std::vector<double>& p, int i, int j, double lo_i, double hi_i, double lo_j, double hi_j,
                      int cells = 200);

}  // namespace tfgen::rt::state

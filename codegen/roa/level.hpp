// The largest certified level of a fixed V (spec region-of-attraction.md
// section 2): (R1) (x'x)^d (V - gamma) + lambda V' - sum_j s_j c_j is SOS,
// maximised over gamma, gamma rounded down to a short rational, and the
// exact certificate of section 4: V positive, V' negative definite near 0.
#pragma once

#include "roa/closed_loop.hpp"

#include <optional>
#include <string>
#include <vector>

namespace tfgen::roa {

struct Block {  // weight * basis' gram basis
  std::string weight = "1";
  std::vector<Mono> basis;
  RatMatrix gram;
};

struct RoaCertificate {
  GiNaC::ex V, lambda;
  Rational gamma;
  int d = 1;
  std::vector<Block> blocks;      // (R1): weight 1, then the box multipliers
  std::vector<Block> v_positive;  // V = z'Gz, G > 0 (one block)
  int local_degree = 2;
  std::vector<Block> vdot_local;  // -(lowest part of V') = z'Gz + sum s_j c_j, G > 0
};

// The Putinar multipliers of the parameter box (7.7) for a constraint of
// (x, p)-degree `top`: s_j(x) on the state monomials of degree 1..(top-1)/2.
std::vector<Multiplier> box_multipliers(const convex::Problem& pr, int top);

// The d of (R1) when none is given: the smallest d >= 1 with 2d + deg V >= deg V'.
int default_d(const ClosedLoop& cl, const GiNaC::ex& V);

// V > 0 (its own SOS with G > 0) and V' < 0 near 0; nullopt with `why`.
// A quadratic V that is not positive definite is an InputError naming `key`.
bool certify_hypotheses(const ClosedLoop& cl, const GiNaC::ex& V, const std::string& key, RoaCertificate& c,
                        std::string& why);

struct Level {
  bool ok = false;
  double gamma_opt = 0;            // the solver's optimum of (R1)
  RoaCertificate cert;
  std::vector<std::string> tried;  // every failed attempt, in order
  double solve_s = 0;
};

// The largest gamma of (R1) for V and d, rounded down and certified exactly
// (backing off when the rounding fails). InputError for a bad d; the
// hypotheses first (certify_hypotheses).
Level certify_level(const ClosedLoop& cl, const GiNaC::ex& V, int d, const std::string& key);

// The solver's optimum of (R1) alone, with its lambda (the V-s iteration).
struct LevelOpt {
  bool ok = false;
  double gamma = 0;
  std::vector<double> lambda;  // on lambda_monomials
  std::string why;
};
// With back > 0: gamma = gamma* (1 - back) and lambda of the maximal-margin
// solve there (an interior point), when it is solved. known > 0: a level the
// caller knows feasible (the V step's 1): when the maximisation is not solved
// (CSDP can stall at the optimum's degenerate face), gamma* = known.
LevelOpt optimise_level(const ClosedLoop& cl, const GiNaC::ex& V, int d, double back = 0, double known = 0);
// The monomials of lambda: degree 0 .. 2d + deg V - deg V' (with_p: in x and p, else in x).
std::vector<Mono> lambda_monomials(const ClosedLoop& cl, const GiNaC::ex& V, int d, bool with_p = false);

// (x'x)^d as a GiNaC expression.
GiNaC::ex norm_power(const Symbols& x, int d);

// v rounded down (toward -inf) to `digits` significant digits, exactly.
Rational floor_sig(double v, int digits);
Rational round_sig(double v, int digits);

}  // namespace tfgen::roa

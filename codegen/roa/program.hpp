// A sum-of-squares program over free decision variables (spec
// region-of-attraction.md sections 2-3): every constraint is a polynomial
// affine in the variables that must equal z^T Q z + sum_j s_j c_j with
// Q >= 0 and S_j >= 0 (Putinar multipliers of a parameter box, (7.7)).
// Built on convex/'s SDP (CSDP in a child process) and monomial bases.
#pragma once

#include "convex/certificate.hpp"
#include "convex/sos.hpp"

#include <map>
#include <string>
#include <vector>

namespace tfgen::roa {

using convex::Basis;
using convex::Mono;
using convex::Multiplier;
using convex::RatMatrix;
using convex::Rational;
using convex::Terms;
using Matrix = std::vector<std::vector<double>>;

// c0 + sum_k v_k c[k].
struct AffineTerms {
  Terms c0;
  std::map<std::size_t, Terms> c;
  Terms support() const;               // every monomial some v can make nonzero (coefficients 1)
  Terms at(const std::vector<Rational>& v) const;  // exactly, for given values
};

struct SosCon {  // p(v) - sum_j s_j c_j = z^T Q z
  std::string what;  // "(R1)", "V - eps x'x", ... for messages
  AffineTerms p;
  Basis basis;
  std::vector<Multiplier> mult;
};

// The basis of a constraint: the Newton-pruned monomials of its support
// with the multipliers' (convex::sos_basis).
Basis basis_for(const AffineTerms& p, const std::vector<Multiplier>& mult, std::size_t n_states);

struct Program {
  std::size_t vars = 0;
  std::map<std::size_t, double> objective;  // maximise sum_k objective_k v_k (+ t with margin)
  std::vector<SosCon> cons;
  bool margin = false;  // every Q, S_j = Q' + t I, 0 <= t <= 1, t added to the objective
  // sum_k |v_k| <= bound (v = v+ - v-, sum v+ + v- + slack = bound): keeps the
  // split of free variables bounded, so that the dual has an interior point
  double bound = 1e3;
};

struct Solution {
  convex::Sdp sdp;
  convex::SdpSolution sol;
  std::vector<double> v;
  double t = 0;
  std::vector<Matrix> gram;                    // per constraint (with t I)
  std::vector<std::vector<Matrix>> mult_gram;  // per constraint, per multiplier
  bool ok() const { return convex::solved(sol.status); }
};

Solution solve(const Program& prog);

// "the SDP solver stopped on WHAT: STATUS (SIZES)", never "does not exist".
std::string unsolved_text(const Solution& s, const std::string& what);

// The exact certificate of one constraint for exact values of v: the Gram
// matrices of `s` rounded, projected exactly and factored (convex/exact).
convex::ExactCert exact_con(const SosCon& c, const std::vector<Rational>& v, const Solution& s, std::size_t k);

}  // namespace tfgen::roa

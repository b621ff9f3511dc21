// The closed loop x' = F(x, p) of a problem file (spec region-of-attraction.md
// section 1) and the Lyapunov function V (section 2): the system itself
// without inputs, u from --u or from a tfgen lmi|sos header's manifest;
// the default V = x'Px with A'P + PA = -I, exactly.
#pragma once

#include "convex/problem.hpp"
#include "roa/program.hpp"

#include <string>
#include <vector>

namespace tfgen::roa {

using Symbols = std::vector<GiNaC::symbol>;

struct ClosedLoop {
  convex::Problem pr;
  std::vector<GiNaC::ex> u;          // per input, exact
  std::vector<GiNaC::ex> F;          // the numerator f + g u (h > 0 only rescales time), expanded
  std::string source;                // "the system (no inputs)", "--u", "the controller HDR (lmi)"
  Symbols x() const { return pr.x; }
  Symbols xp() const { return pr.xp(); }
  std::vector<std::string> names() const { return pr.xp_names(); }
};

// u_text: "u=EXPR[;u2=EXPR]" (--u) or ""; controller: a header path or "".
// InputError naming the option or key: both given, neither for a problem
// with inputs, a non-polynomial F (SOS cannot certify it), h not positive.
ClosedLoop closed_loop(const convex::Problem& pr, const std::string& u_text, const std::string& controller);

// The closed loop F for given u (exact), expanded: f + g u.
std::vector<GiNaC::ex> closed_loop_F(const convex::Problem& pr, const std::vector<GiNaC::ex>& u);

// A = dF/dx at x = 0 (p at the centre of its box), exactly.
RatMatrix linearisation(const ClosedLoop& cl);

// x'Px with A'P + PA = -I, exact; InputError naming the eigenvalue of A
// with Re >= 0 when A is not Hurwitz.
GiNaC::ex default_V(const ClosedLoop& cl);

// V from text (--V or roa.V): a polynomial in the states, V(0) = 0;
// InputError naming `key`.
GiNaC::ex parse_V(const ClosedLoop& cl, const std::string& text, const std::string& key);

// V' = grad V . F, expanded.
GiNaC::ex vdot(const GiNaC::ex& V, const std::vector<GiNaC::ex>& F, const Symbols& x);

// The matrix of a quadratic form in x (free of p), or empty if V is not one.
RatMatrix quadratic_matrix(const GiNaC::ex& V, const Symbols& x, const Symbols& p);

// The x-degree of the lowest and highest terms of e (in x only).
int low_degree(const GiNaC::ex& e, const Symbols& x);
int high_degree(const GiNaC::ex& e, const Symbols& x);

// The terms of e of x-degree k exactly.
GiNaC::ex homogeneous_part(const GiNaC::ex& e, const Symbols& x, int k);

}  // namespace tfgen::roa

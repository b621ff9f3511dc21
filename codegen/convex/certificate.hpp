// The exact certificate of spec 3.4 and its independent checker (spec 6).
#pragma once

#include "convex/sos.hpp"

#include <nlohmann/json.hpp>

namespace tfgen::convex {

struct ExactGram {
  RatMatrix Q;
  bool ok = false;  // the identity holds and Q is PSD (exact LDL^T)
  std::string why;
};

// Rounds a numerical Gram matrix to rationals (denominator 10^12), projects
// it exactly onto {Q : sum_{z_a z_b = alpha} Q_ab = G_alpha for every alpha}
// (each entry is in exactly one equation: the least-squares correction
// spreads the residual evenly) and factors it.
ExactGram exact_gram(const Terms& G, const Basis& basis, const std::vector<std::vector<double>>& gram);

struct ExactCert {  // Q and the S_j of (7.7), exact
  RatMatrix Q;
  std::vector<RatMatrix> S;
  bool ok = false;
  std::string why;
};

// exact_gram with Putinar multipliers (exact.cpp): the S_j rounded and
// projected exactly onto the equations only they enter, then Q onto the rest.
ExactCert exact_certificate(const Terms& G, const Basis& basis, const std::vector<Multiplier>& mult,
                            const SosSolve& fx);

// NAME.certificate.json (spec section 6) for a = 1: the block of Q (weight 1)
// and one block per multiplier (weight c_j, basis w, gram S_j).
nlohmann::ordered_json certificate_json(const Problem& pr, const std::vector<GiNaC::ex>& c, const Basis& basis,
                                        const RatMatrix& Q, const std::vector<Multiplier>& mult = {},
                                        const std::vector<RatMatrix>& S = {});

// The problem a certificate proves, as data: what it hashes (identity.cpp).
struct ProblemFields {
  std::vector<std::string> states, inputs;
  std::vector<Parameter> parameters;  // with their boxes
  std::vector<GiNaC::symbol> xp;      // (x, p)
  std::vector<GiNaC::ex> f;
  std::vector<std::vector<GiNaC::ex>> g;
  GiNaC::ex h, b;
  Rational alpha;
  GiNaC::ex a;  // part of the problem only for a closed system (tfgen analyze)
};

// Canonical form (deterministic: expressions in poly_string's term order,
// rationals reduced): states, inputs, parameters [name, lo, hi], f, g, h, b,
// alpha (and a for a closed system).
nlohmann::ordered_json canonical_form(const ProblemFields& d);
nlohmann::ordered_json canonical_problem(const Problem& pr);
// "fnv1a64:<16 hex digits>" of the canonical form's compact dump.
std::string problem_hash(const nlohmann::ordered_json& canonical);
// The first field ("f[1]", "parameters") in which two canonical forms differ; "" if none.
std::string first_difference(const nlohmann::ordered_json& a, const nlohmann::ordered_json& b);

struct Bound {  // a bound on a parameter that the weights imply
  bool set = false;
  Rational v;
};

struct CheckResult {
  bool ok = false;
  std::string why;
  std::vector<std::string> parameters;
  std::vector<Bound> lo, hi;  // the box on which G >= 0 is proved (per parameter)
  std::string claim;          // "G >= 0 for all x and p in [7/10, 13/10]"
  nlohmann::ordered_json problem;  // the canonical form of the problem it proves
};

// Re-checks a certificate from its text alone, every hypothesis of Theorem 6
// (spec 3.1-3.4) exactly: b positive definite, alpha > 0, a > 0, h > 0 (the
// rules of hypotheses.hpp), f(0, p) = 0 and F(0, p) = 0, the integrability
// condition for the certificate's own F = f a + g c; then G from (6.31) is
// not the zero polynomial (so G >= 0 gives G > 0 almost everywhere) and
// equals sum_k weight_k basis_k^T gram_k basis_k exactly, every gram_k is
// symmetric PSD by exact LDL^T, every weight is a positive constant or a box
// constraint p_i - r, r - p_i, the box they describe (lo, hi, claim)
// contains parameter_boxes, and problem_hash is the hash of its problem.
// Throws InputError for a malformed certificate (a missing key, text that
// does not parse); ok = false with why for one that parses but proves nothing.
CheckResult check_certificate(const nlohmann::ordered_json& cert);

// Spec 3.5, where no certificate was found (`why`): a rational point with
// NAME < 0 exactly, searched next to the origin (the lowest-degree part of G
// in x) and then on spheres of radius 1e-3 .. 10 (check.cpp), printed
// "counterexample: ..." (unless !print_point: stdout is JSON) and thrown as
// Refuted; else NotEstablished saying what was tried.
[[noreturn]] void refute_or_not_established(const Problem& pr, const Terms& G, const std::string& name, const std::string& why,
                                            bool print_point = true);


}  // namespace tfgen::convex

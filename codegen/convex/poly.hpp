// Polynomials in the states and parameters as GiNaC expressions, and their
// terms as exponent vectors with exact rational coefficients.
#pragma once

#include <cln/rational.h>
#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

namespace tfgen::convex {

using Rational = cln::cl_RA;
using Mono = std::vector<int>;  // exponents over (x1..xn, p1..pq)
using Terms = std::map<Mono, Rational>;

// The coefficient rule (docs/convex.md "Solver"): every number in the data
// is 0 or 1e-100 <= |v| <= 1e100, and in one expression the largest nonzero
// coefficient of its expansion is at most 1e100 times the smallest. The
// solver works in doubles: beyond this it returns NaN or hangs.
void check_magnitudes(const GiNaC::ex& e, const std::string& key);

// Parses `text` with GiNaC's parser against `table` only (an undeclared
// symbol is an error) and applies the coefficient rule. Throws InputError "KEY: ...".
GiNaC::ex parse_expr(const std::string& text, const GiNaC::symtab& table, const std::string& key);

// True if e is a polynomial in `vars` with rational coefficients.
bool is_rational_polynomial(const GiNaC::ex& e, const std::vector<GiNaC::symbol>& vars);

// The terms of the expanded polynomial e (precondition: is_rational_polynomial).
Terms terms_of(const GiNaC::ex& e, const std::vector<GiNaC::symbol>& vars);

GiNaC::ex mono_ex(const Mono& m, const std::vector<GiNaC::symbol>& vars);
// "x1^2*x2", "1" for the constant monomial.
std::string mono_str(const Mono& m, const std::vector<std::string>& names);
int degree(const Mono& m);
Mono add(const Mono& a, const Mono& b);

// Every monomial of total degree lo..hi in the first `n` of `dims` variables
// (the others, parameters, with exponent 0 unless with_rest).
std::vector<Mono> monomials(int dims, int lo, int hi);

// Exact rational of a decimal text ("0.7", "1e-3", "3/4"), within the
// coefficient rule; InputError naming key.
Rational rational_of(const std::string& text, const std::string& key);
// A rational as GiNaC prints it ("-12298/10000" kept unreduced is not needed).
std::string rat_str(const Rational& r);
// A polynomial in GiNaC syntax, terms in a fixed order (descending degree, then
// exponents): deterministic, unlike GiNaC's own printing order.
std::string poly_string(const Terms& t, const std::vector<std::string>& names);
// The exact value of a double.
Rational exact(double d);

}  // namespace tfgen::convex

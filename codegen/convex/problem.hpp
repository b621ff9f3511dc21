// Problem files (spec section 7): reading and validating a control-affine
// system x' = f(x, p) + g(x, p) u (7.4) with its optional density and LMI data.
#pragma once

#include "convex/poly.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace tfgen::convex {

struct Parameter {
  std::string name;
  Rational lo, hi;  // p_lo <= p <= p_hi (7.5)
};

struct Density {  // rho = a / b^alpha, rho u = c / b^alpha (6.3.5)
  GiNaC::ex b;
  Rational alpha;
  std::string alpha_text;
  std::optional<GiNaC::ex> a;                  // a given a (tfgen analyze); none: a = 1 synthesised
  std::vector<std::vector<Mono>> c_monomials;  // per input, in the states
  std::string objective = "l1";
  int multiplier_degree = 2;  // s_j(x) of (7.7): monomials of degree 1..d/2 in the states, squared
};

struct LmiData {
  Rational decay = 0;  // lambda of spec section 2
  std::string objective;  // "min-gain", "feasibility", "h2", "hinf"; empty: min-gain (tfgen lmi --objective)
  std::optional<std::vector<std::vector<Rational>>> A, B;
};

// The performance channel x' = A x + Bw w + B u, z = C x + D u (spec 2.1,
// H2 and H-infinity): Bw n x nw, C nz x n, D nz x m.
struct Performance {
  std::vector<std::vector<Rational>> Bw, C, D;
};

struct Problem {
  std::string name;
  std::vector<std::string> states, inputs;
  std::vector<Parameter> parameters;
  std::vector<GiNaC::symbol> x, p;  // state and parameter symbols
  std::vector<GiNaC::ex> f;                 // n
  std::vector<std::vector<GiNaC::ex>> g;    // n x m
  GiNaC::ex h = 1;
  std::optional<Density> density;
  LmiData lmi;
  std::optional<Performance> performance;
  nlohmann::ordered_json raw;  // the file as read
  std::vector<std::string> f_text, h_text;
  std::vector<std::vector<std::string>> g_text;

  std::size_t n() const { return states.size(); }
  std::size_t m() const { return inputs.size(); }
  std::size_t q() const { return parameters.size(); }
  std::vector<GiNaC::symbol> xp() const;              // (x, p)
  std::vector<std::string> xp_names() const;
};

// Reads and validates the file (every check of spec 7; f(0, p) = 0).
// Throws InputError with a one-line message that names the key.
Problem read_problem(const std::string& path);
Problem parse_problem(const nlohmann::ordered_json& j);

// The checks of spec 3.3 that density synthesis needs (polynomial data, b
// positive definite, integrability); InputError naming the key.
void check_density(const Problem& pr);
// b a positive-definite quadratic form in the states (exact LDL^T), free of p.
void check_b(const Problem& pr);

}  // namespace tfgen::convex

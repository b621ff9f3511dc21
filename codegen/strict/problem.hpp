// Problem files of the strict-feedback design (spec strict-feedback.md,
// sections 1 and 4): reading, and the checks of the form
//   x_i' = x_{i+1} + f_i(x_1..x_i) + phi_i(x_1..x_i)' theta,  i < n
//   x_n' = beta(x) u + f_n(x) + phi_n(x)' theta
// Every bad input is an InputError with one line naming the key (1-based
// indices as in the spec: f[2] is f_2, phi[2][1] the first entry of phi_2).
#pragma once

#include <ginac/ginac.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tfgen::strict {

struct Problem {
  std::string name;
  std::vector<std::string> states, theta;     // x_1..x_n, theta_1..theta_p (the file's names)
  std::vector<GiNaC::symbol> x, th;           // their symbols
  std::vector<GiNaC::ex> f;                   // f_1..f_n (known drift)
  std::vector<std::vector<GiNaC::ex>> phi;    // phi_1..phi_n, each p entries
  GiNaC::ex beta = 1;                         // beta(x), nonzero at 0
  bool damping = false;                       // c_i + kappa_i |w_i|^2 (spec section 2)
  nlohmann::ordered_json raw;                 // the problem as read, defaults filled

  std::size_t n() const { return states.size(); }
  std::size_t p() const { return theta.size(); }
};

// Largest sizes: the inputs x, yr, theta_hat are differentiable DAG variables.
constexpr std::size_t kMaxInputs = 64;

Problem parse_problem(const nlohmann::ordered_json& j);
// Reads and parses the file; InputError for an unreadable file or bad JSON.
Problem read_problem(const std::string& path);

// True when every expression is a rational function of the states (the
// identity of spec section 3 is then checked exactly in rationals).
bool is_rational(const Problem& pr);

}  // namespace tfgen::strict

// NAME.roa.json (spec region-of-attraction.md section 4) and its checker:
// every claim re-checked exactly without the solver, V' recomputed from F.
#pragma once

#include "roa/level.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace tfgen::roa {

nlohmann::ordered_json certificate_json(const ClosedLoop& cl, const RoaCertificate& c, const nlohmann::ordered_json& summary);

struct RoaCheck {
  bool ok = false;
  std::string why;    // the first claim that fails
  std::string claim;  // what is proved, in one line
  std::vector<std::string> states, parameters;
};

// Every claim of section 4, exactly: F polynomial with F(0, p) = 0, V a
// polynomial with V(0) = 0 and V = z'Gz, G > 0 (z holding every x_i^(k/2));
// gamma > 0; -(lowest part of V') - sum s_j c_j = z'Gz, G > 0; (R1) equal to
// sum weight_k z_k' G_k z_k with every G_k PSD and every weight >= 0 on the
// box. InputError for a malformed file (naming the key).
RoaCheck check_certificate(const nlohmann::ordered_json& cert);

// With the problem file: states, parameters and boxes agree and F is the
// closed loop f + g u of the problem for the certificate's u; InputError
// naming the first difference otherwise.
void check_against_problem(const nlohmann::ordered_json& cert, const convex::Problem& pr, const std::string& file);

}  // namespace tfgen::roa

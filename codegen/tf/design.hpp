// The symbolic tuning-functions design (spec sections 2-3) on the DAG.
#pragma once

#include "emit/dag.hpp"
#include "tf/layout.hpp"
#include "tf/spec.hpp"

#include <memory>
#include <string>
#include <vector>

namespace tfgen {

// Deliberately broken variants, used only by the tests to show that the
// Lyapunov certificate rejects a wrong design.
enum class Fault {
  None,
  FlipBetaFilterTerm,  // β_2: −k_2 v_{m,1} instead of +k_2 v_{m,1}
  DropTauTerm,         // τ_2 = τ_1 (the −(∂α_1/∂y) ω z_2 term left out)
  DropUpsilonRho,      // robust: Υ_2 without its −(y_r^{(1)} + ∂α_1/∂ρ̂) γ σ_ρ ρ̂ term
};

using Vec = std::vector<Ex>;

struct Design {
  Spec spec;
  Layout layout;
  std::unique_ptr<Dag> dag;

  // Outputs in slot order (Layout::out).
  std::vector<NodeId> out;

  // Intermediate quantities, 1-based where the spec is (index 0 unused).
  Ex xi2;                       // ξ_2 with known terms folded in
  Vec omega, omega_bar;         // restricted to unknown entries
  Ex alpha_bar1;                // ᾱ_1 (2.48)
  Vec z, alpha, beta, w;        // z_i, α_i, β_i, w_i = ∂α_{i-1}/∂y (w_1 = −1)
  std::vector<Vec> tau;         // τ_i
  Ex u, rho_hat_dot;
  Vec theta_hat_dot;
  std::vector<int> unknown;     // θ index of θ̂ entry k (0-based)
  // Robust design: the connecting function's smoothness r (C^r smoothstep
  // of degree 2r+1) and the C++ (C99: aux_code_c) that computes the
  // function variables.
  int sigma_smoothness = 0;
  std::string aux_code, aux_code_c;

  Ex var(std::uint32_t v) const { return {dag.get(), dag->var(v)}; }

  Design(const Spec& s) : spec(s), layout(s), dag(std::make_unique<Dag>()) {}
};

// Derives the controller. Throws std::logic_error on an internal
// inconsistency (e.g. α_i depending on λ_n).
std::unique_ptr<Design> derive(const Spec& spec, Fault fault = Fault::None);

}  // namespace tfgen

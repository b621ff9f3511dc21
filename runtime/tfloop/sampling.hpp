// Sampling limits of the firmware step (issue 14): the largest control
// period T at which NAME_step's step_euler or step_rk4, as it runs (the
// controller states η, λ, θ̂, ρ̂ stepped once per period with y, y_r and u
// held, the plant in continuous time under the held u), keeps the loop
// stable, from the loop's Jacobian at states along a run.
//
// Linearised at a state, one period is the map s_k → s_{k+1} with
//   x⁺ = e^{A T} x + Γ(T) b u_k,                 Γ(T) = ∫₀ᵀ e^{A s} ds
//   c⁺ = R(T F) c + T P(T F) (e_λn u_k + B_y y_k)   (the step's stage algebra)
//   u_k = U_c c + U_y y_k,   y_k = x₁
// with F = ∂c'/∂c at held y and u, R(z) = 1 + z (Euler) or
// 1 + z + z²/2 + z³/6 + z⁴/24 (RK4), P(z) = 1 or 1 + z/2 + z²/6 + z³/24.
// Along a run (not at an equilibrium) the linearised loop itself can have
// eigenvalues with Re λ > 0 (slow, adaptive directions): the period is
// stable at the state when the map's spectral radius stays within 0.1 % of
// the continuous loop's over the same time, e^{T max Re λ(J)}, that is, when
// sampling adds no growth of its own. The limit is the largest T stable at
// every state given.
#pragma once

#include "tfloop/closed_loop.hpp"

#include <vector>

namespace tfgen::rt {

enum class FirmwareStep { Euler, Rk4 };

// The spectral radius of the one-period map at (t, s), and e^{T max Re λ} of
// the continuous loop (plant and controller states) there.
struct PeriodRadius {
  double sampled = 0, continuous = 0;
};
PeriodRadius period_spectral_radius(ClosedLoop& loop, const double* s, double t, double T, FirmwareStep step);

// The largest T in [t_lo, t_hi] with spectral radius <= 1 at every state
// (bisection in log T to 0.1 %, assuming one crossing); t_lo when none.
double sampling_limit(ClosedLoop& loop, const std::vector<std::pair<double, std::vector<double>>>& states,
                      FirmwareStep step, double t_lo = 1e-9, double t_hi = 1.0);

}  // namespace tfgen::rt

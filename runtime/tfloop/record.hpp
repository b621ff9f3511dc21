// What a run leaves behind: trajectory.csv (one row per sample) and the
// running statistics that go into summary.json, including the bounds of
// Theorems 2 and 3 computed from V(0).
#pragma once

#include "sim/csv_writer.hpp"
#include "tfloop/closed_loop.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tfgen::rt {

// Writes trajectory.csv (docs/runtime.md has the columns) through a
// CsvWriter, so rows are formatted on a second thread.
class TrajectoryWriter {
 public:
  TrajectoryWriter(const std::string& path, const ClosedLoop& loop);
  void write(const double* s, const Signals& g);
  void flush() { csv_.flush(); }
  // Column names, in order.
  const std::vector<std::string>& columns() const { return csv_.columns(); }

 private:
  const ClosedLoop& loop_;
  CsvWriter csv_;
};

// One a-priori (or a-posteriori) bound of Theorems 2 and 3 beside the value
// the run reached. The theorems are about the exact solution: a simulated
// value above the bound means the integration (or an assumption) is wrong.
struct Bound {
  std::string key;       // z_l2, z_inf, z_inf_2126, theta_tilde_inf
  std::string equation;  // "(2.106)/(2.116)", ...
  double value = 0, simulated = 0;
  // Room for rounding in the bound and the sampled value, nothing more.
  bool holds() const { return simulated <= value * (1 + 1e-9) + 1e-12; }
};

struct RunStats {
  double tail_from = 15.0;  // ‖y − y_r‖∞ is also reported over t ≥ tail_from
  double V_tol = 0;         // an increase of V above this counts
  long long samples = 0, steps = 0;
  // The norms over every point seen, the samples and every integration step:
  double e_inf = 0, e_inf_tail = -1, u_inf = 0, z_inf = 0, omega_inf = 0;
  double theta_tilde_inf = 0;       // ‖θ̃‖∞, for (2.122)
  double phi_inf = 0, psi_inf = 0;  // ‖φ‖∞, ‖ψ‖∞ (closed_loop.hpp), for the (2.126) bound
  // ∫e² dt and ∫u² dt by the trapezoidal rule over the integration steps
  // (the samples do not change them), up to t_int.
  double e_sq = 0, u_sq = 0, t_int = 0, e2_int = 0, u2_int = 0;
  double t_final = 0;  // the last sample's time (t_end): it closes the integrals
  double V0 = 0, V_prev = 0, V_max = 0, V_last = 0, V_max_increase = 0, t_V_max_increase = 0;
  double z0 = 0, eps0 = 0, eps0_P = 0;  // |z(0)|, |ε(0)|, |ε(0)|_P
  double int_z2 = 0;                    // ∫|z|² dt (a state of the loop)
  bool V_increased = false;

  // At every sample (the first: t = 0).
  void add(const ClosedLoop& loop, const double* s, const Signals& g);
  // At every accepted integration step.
  void add_step(const ClosedLoop& loop, const double* s, const Signals& g);
  // (2.106), (2.121), (2.126) and (2.122) with their simulated values.
  std::vector<Bound> bounds(const ClosedLoop& loop) const;
  // {"metrics": ..., "lyapunov": ..., "bounds": ...}; each bound has "holds".
  nlohmann::json to_json(const ClosedLoop& loop) const;
};

}  // namespace tfgen::rt

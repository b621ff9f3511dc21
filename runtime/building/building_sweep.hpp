// The sweep of thesis Section 4.5: the uncontrolled structure and the robust
// controller with c_0 = d_0 = g_0 = G for each G, in relative and/or
// absolute coordinates; the indices μ∞ and μRMS of (4.18)–(4.19); the
// Monte Carlo spread over the uncertain intervals of Section 4.4.2; and
// the outputs (report.md, report.json, per-case CSV, gnuplot figures).
// docs/building.md.
#pragma once

#include "building/building_loop.hpp"

#include <cstdint>
#include <string>
#include <functional>
#include <vector>

namespace tfgen::rt {

struct SweepOptions {
  std::vector<Coords> coords{Coords::relative, Coords::absolute};
  std::vector<double> gains{5, 10, 15, 20, 25, 30};  // G = c_0 = d_0 = g_0
  BuildingLoopOptions base;  // everything but coords, controlled, c0/d0/g0
  int threads = 0;           // 0: std::thread::hardware_concurrency()
  // A run that fails with automatic substeps is rerun with 4× the
  // substeps, at most this many times (the closed loop's stiffness grows
  // with the signals; see building_stiffness).
  int retries = 2;
  // Called after every case with the cases done and their number (the
  // progress line on a terminal); optional.
  std::function<void(int done, int total)> progress;
};

struct SweepCase {
  Coords coords = Coords::relative;
  double gain = 0;  // 0: uncontrolled
  bool controlled() const { return gain > 0; }
  int retries = 0;  // reruns needed (each with 4× the substeps)
  BuildingRun run;
};

// For each coordinate choice: the uncontrolled case, then one per gain.
// Cases run in parallel; the result does not depend on the thread count.
std::vector<SweepCase> run_sweep(const BuildingController& ctl, const GroundMotion& gm,
                                 const SweepOptions& opt);

// μ = 100 · ‖controlled‖ / ‖uncontrolled‖ (4.18)–(4.19), per signal.
struct MuIndex {
  double base = 0, structure = 0, drift = 0, base_vel = 0, structure_vel = 0;
};
// The uncontrolled case with the same coords in cases; throws if none.
const SweepCase& uncontrolled_of(const std::vector<SweepCase>& cases, Coords c);
MuIndex mu(const BuildingNorms& controlled, const BuildingNorms& uncontrolled);

// Section 4.4.2: N structures drawn (seeded) from the intervals, the whole
// sweep for each; per case, the spread of every table entry.
struct Spread {
  double mean = 0, sd = 0, min = 0, max = 0;
};
struct SpreadNorms {
  Spread base, structure, drift, u_over_m1;
};
struct MonteCarloCase {
  Coords coords = Coords::relative;
  double gain = 0;
  int failures = 0;  // draws whose run did not finish (left out of the spread)
  SpreadNorms peak, rms;
  SpreadNorms mu_inf, mu_rms;  // μ per draw against that draw's uncontrolled run
};
struct MonteCarlo {
  int draws = 0;
  std::uint64_t seed = 0;
  BuildingIntervals box;
  std::vector<BuildingParams> plants;  // the draws, in order
  std::vector<MonteCarloCase> cases;   // in run_sweep's case order
};
// The designer's M_θ and M_ρ for a box: max ‖θ‖ and max 1/b_2 over its
// corners, in the controller's force unit (u_unit).
double box_m_theta(const BuildingIntervals& box, const BuildingParams& base, double u_unit);
double box_m_rho(const BuildingIntervals& box, double u_unit);
// The draws use one mt19937_64(seed) stream (BuildingIntervals::draw), so
// the plants depend on the seed only.
MonteCarlo run_monte_carlo(const BuildingController& ctl, const GroundMotion& gm, const SweepOptions& opt,
                           const BuildingIntervals& box, int draws, std::uint64_t seed);

// run_monte_carlo in its parts, for sharded sweeps (docs/scale-out.md): the
// plants of the draws (draw d depends on (seed, d) only); the cases of the
// draws in `which` (run_sweep's case order, no histories), in parallel;
// the Monte Carlo from every draw's cases (per_draw[d]).
std::vector<BuildingParams> monte_carlo_plants(const BuildingIntervals& box, const BuildingParams& base, int draws,
                                               std::uint64_t seed);
std::vector<std::vector<SweepCase>> run_draws(const BuildingController& ctl, const GroundMotion& gm,
                                              const SweepOptions& opt, const std::vector<BuildingParams>& plants,
                                              const std::vector<int>& which);
MonteCarlo monte_carlo_of(const SweepOptions& opt, const BuildingIntervals& box, std::uint64_t seed,
                          std::vector<BuildingParams> plants, const std::vector<std::vector<SweepCase>>& per_draw);

// What the outputs say about the run (report.md's setup section, JSON).
struct SweepReportInfo {
  std::string command;      // the command line
  std::string record_path;  // empty: synthetic
  std::string controller;   // where the law came from
  double seconds_sweep = 0, seconds_monte_carlo = 0;  // timing.json only
  int threads = 1;                                    // timing.json only
};

// Writes DIR/report.md, DIR/report.json, DIR/cases/<coords>_<gain>.csv
// (when the runs kept their histories) and DIR/figures.gp; then, unless
// no_plots, runs gnuplot for the PNGs. Returns "" or why the plots failed.
// The wall times and the thread count go to DIR/timing.json alone: the
// report is the same bytes for the same command (and for a merge of its
// shards, docs/scale-out.md).
std::string write_sweep_report(const std::string& dir, const GroundMotion& gm, const SweepOptions& opt,
                               const std::vector<SweepCase>& cases, const MonteCarlo* mc,
                               const SweepReportInfo& info, bool no_plots);

const char* coords_name(Coords c);

}  // namespace tfgen::rt

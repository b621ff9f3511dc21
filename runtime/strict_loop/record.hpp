// What a run of `tfsim strict` leaves behind: trajectory.csv (its columns
// here), summary.json (only what was computed) and the PNGs of figures.gp
// (y and y_r, u, z, V, θ̂) through sim/plots.
#pragma once

#include "strict_loop/run.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tfgen::rt::strict {

// t, y, yr, e, u, x[1..n], theta_hat[1..p], z[1..n], V, Q, yr[1..n].
std::vector<std::string> trajectory_columns(const Loop& loop);
// One row of those columns.
std::vector<double> trajectory_row(const Loop& loop, double t, const double* X, const Sample& s);

struct RunInfo {
  std::string command, problem_file, controller, plant, law;  // law: the manifest's "law" (or tuning-functions)
  std::vector<double> x0, theta_hat0;
  double wall_seconds = 0;
};

nlohmann::ordered_json summary(const Loop& loop, const RunSettings& rs, const RunStats& st, const RunInfo& info);

// Writes OUT/figures.gp and runs gnuplot: the PNGs written, or why not in `why_not`.
std::vector<std::string> figures(const Loop& loop, const RunStats& st, const std::string& out, std::string& why_not);

}  // namespace tfgen::rt::strict

// What one `tfsim state` command computed, and the files that show it:
// summary.json, report.md and the PNG figures (issue 13). Every number in
// them is one this study computed; nothing depends on the wall clock, so the
// same command gives the same bytes.
#pragma once

#include "state/basin.hpp"
#include "state/portrait.hpp"
#include "state/roa.hpp"
#include "state/run.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace tfgen::rt::state {

struct TrajectoryRun {
  std::string id;  // run_01, ...: the directory of its trajectory.csv
  std::vector<double> x0, p;
  RunStats stats;
};

struct PortraitRun {  // one parameter value
  std::vector<double> p;
  std::string data;  // portrait_NN.dat: the trajectories in the plane, blank-line separated
  std::vector<std::vector<double>> starts;
  std::vector<RunStats> stats;
  std::vector<Equilibrium> equilibria;
};

struct BasinRun {  // one parameter value
  std::vector<double> p;
  std::string data;  // basin_NN.csv
  BasinResult result;
  RoaCount roa;  // with Study::roa: the samples inside the certified set
};

// The LMI design of the controller (the "design" object of its manifest,
// tfgen lmi): the input bound --umax and the vertices of a --robust box.
struct LmiDesign {
  double umax = 0;      // 0: no input bound
  bool robust = false;  // the runs are the box's vertices (unless --param)
  bool at_vertices = false;  // they are
  std::vector<double> x0;   // the x0 of an input bound (tfgen lmi --umax U --x0 X), else empty
};

struct Study {
  System* system = nullptr;
  std::string command, controller, problem_file;
  nlohmann::ordered_json settings;
  Plane plane;              // the phase plane of the figures
  bool has_plane_box = false;  // --portrait gave its box
  Box box;                  // --basin
  long long samples = 0;
  std::uint64_t seed = 0;
  std::vector<TrajectoryRun> runs;
  std::vector<PortraitRun> portraits;
  std::vector<BasinRun> basins;
  std::optional<RoaSet> roa;  // --roa: the certified set {V < gamma}
  LmiDesign design;
  std::vector<std::string> warnings;
};

// With a certified set: the runs and basin samples that start inside it and
// did not converge (each a failure of the certificate or of the simulation).
long long roa_failures(const Study& s);
// The curve {V = gamma} of portrait k / basin k (roa.hpp), "" when the figure has no plane.
std::string roa_portrait_curve(const Study& s, std::size_t k);
std::string roa_basin_curve(const Study& s, std::size_t k);
// The "roa" object of summary.json and the section of report.md (roa_study.cpp).
nlohmann::ordered_json roa_summary(const Study& s);
std::string roa_report(const Study& s);

// With --umax or --robust (design.cpp): the "design" object of summary.json,
// its section of report.md (max |u| against umax; the family over the
// vertices) and the family's figure (every run's states and u against t).
bool has_design(const Study& s);
double max_u_over_runs(const Study& s);
nlohmann::ordered_json design_summary(const Study& s);
std::string design_report(const Study& s, const std::vector<std::string>& figures);
std::string design_figure(const Study& s, std::vector<std::string>& figures);

// summary.json
nlohmann::ordered_json summary(const Study& s);
// report.md, with the figures that `figures` wrote.
std::string report_markdown(const Study& s, const std::vector<std::string>& figures);
// The gnuplot scripts and PNGs in `dir`: the figures' file names, or why not.
std::vector<std::string> figures(const Study& s, const std::string& dir, std::string& why_not);

}  // namespace tfgen::rt::state

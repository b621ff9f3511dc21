#include "state/study.hpp"

#include "state/labels.hpp"

#include "sim/plots.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace tfgen::rt::state {

using nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

// A JSON number, or null for NaN (JSON has no NaN).
ordered_json num(double v) { return std::isnan(v) ? ordered_json(nullptr) : ordered_json(v); }

ordered_json stats_json(const System& sys, const RunStats& s) {
  ordered_json j;
  j["outcome"] = outcome_name(s.outcome);
  j["converged"] = s.outcome == Outcome::Converged;
  j["t_stop"] = s.t_stop;
  j["final_norm"] = num(s.final_norm);
  j["t_converge"] = num(s.t_converge);
  j["t_1e-3"] = num(s.t_settle);
  if (sys.m() > 0) j["max_abs_u"] = s.max_u;
  if (sys.certificate().size() == 1) j["min_G"] = num(s.min_G);
  if (sys.certificate().size() == 2) j["max_Vdot"] = num(s.max_Vdot);
  j["steps"] = s.steps;
  if (s.stopped) j["stopped_by"] = "max_wall";
  return j;
}

ordered_json equilibria_json(const System& sys, const std::vector<Equilibrium>& eq) {
  ordered_json a = ordered_json::array();
  for (const auto& e : eq) {
    ordered_json j;
    j["x"] = named(sys.problem().states, e.x);
    j["type"] = e.type;
    ordered_json ev = ordered_json::array();
    for (const auto& l : e.eigenvalues) ev.push_back({l.real(), l.imag()});
    j["eigenvalues"] = ev;
    a.push_back(j);
  }
  return a;
}

ordered_json basin_json(const System& sys, const Study& st, const BasinRun& b) {
  const BasinResult& r = b.result;
  const double n = static_cast<double>(r.samples.size());
  ordered_json j;
  j["p"] = named(param_names(sys), b.p);
  j["samples"] = r.samples.size();
  j["converged"] = r.converged, j["diverged"] = r.diverged, j["slow"] = r.slow;
  j["fraction_converged"] = r.converged / n, j["fraction_diverged"] = r.diverged / n;
  j["t_converge_median"] = num(r.t_median), j["t_converge_p95"] = num(r.t_p95);
  double min_G = kNaN;
  for (const auto& s : r.samples)
    if (!std::isnan(s.stats.min_G)) min_G = std::isnan(min_G) ? s.stats.min_G : std::min(min_G, s.stats.min_G);
  if (sys.certificate().size() == 1) j["min_G"] = num(min_G);
  ordered_json w = ordered_json::array();
  for (long long k : r.worst) {
    const BasinSample& s = r.samples[static_cast<std::size_t>(k)];
    ordered_json e{{"sample", k}, {"x0", named(sys.problem().states, s.x0)}};
    e.update(stats_json(sys, s.stats));
    w.push_back(e);
  }
  j["worst"] = w;
  (void)st;
  return j;
}

}  // namespace

ordered_json summary(const Study& st) {
  const System& sys = *st.system;
  ordered_json j;
  j["problem"] = sys.problem().name;
  j["problem_file"] = st.problem_file;
  j["controller"] = st.controller;
  j["command"] = st.command;
  j["settings"] = st.settings;
  j["certificate"] = sys.certificate();
  ordered_json runs = ordered_json::array();
  for (const auto& r : st.runs) {
    ordered_json e{{"id", r.id}, {"x0", named(sys.problem().states, r.x0)}, {"p", named(param_names(sys), r.p)}};
    e.update(stats_json(sys, r.stats));
    runs.push_back(e);
  }
  j["runs"] = runs;
  if (!st.portraits.empty()) {
    ordered_json ps = ordered_json::array();
    for (const auto& p : st.portraits) {
      long long conv = 0;
      for (const auto& s : p.stats) conv += s.outcome == Outcome::Converged;
      ps.push_back({{"p", named(param_names(sys), p.p)}, {"trajectories", p.stats.size()}, {"converged", conv},
                    {"equilibria", equilibria_json(sys, p.equilibria)}});
    }
    j["portraits"] = ps;
  }
  if (!st.basins.empty()) {
    ordered_json bs = ordered_json::array();
    for (const auto& b : st.basins) bs.push_back(basin_json(sys, st, b));
    j["basins"] = bs;
  }
  if (st.roa) j["roa"] = roa_summary(st);
  if (has_design(st)) j["design"] = design_summary(st);
  j["warnings"] = st.warnings;
  return j;
}

}  // namespace tfgen::rt::state

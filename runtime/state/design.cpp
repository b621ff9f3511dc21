// The LMI design of a `tfsim state` study (study.hpp): the simulated |u|
// against the input bound --umax of `tfgen lmi` (spec convex-synthesis.md
// 2.1: |u_i| <= umax on the invariant ellipsoid through x0, so on every run
// from x0 of the linearised loop) and the family of a --robust design over
// the vertices of its box.
#include "state/labels.hpp"
#include "state/study.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tfgen::rt::state {

using nlohmann::ordered_json;

namespace {

long long converged(const Study& st) {
  long long n = 0;
  for (const auto& r : st.runs) n += r.stats.outcome == Outcome::Converged;
  return n;
}

std::string runs_exceeding(const Study& st) {
  std::string s;
  for (const auto& r : st.runs)
    if (r.stats.max_u > st.design.umax) s += (s.empty() ? "" : ", ") + r.id;
  return s;
}

// gnuplot: one curve per run of column k of its trajectory.csv (named in the first panel only).
std::string family_plot(const Study& st, int column, bool titled) {
  std::string s;
  for (const auto& r : st.runs)
    s += fmt::format("{}'{}/trajectory.csv' using 1:{} with lines {}", s.empty() ? "" : ", ", r.id, column,
                     titled ? fmt::format("title '{}'", r.p.empty() ? r.id : point(param_names(*st.system), r.p))
                            : std::string("notitle"));
  return s;
}

}  // namespace

// Only with trajectories (a basin or portrait alone: nothing of the design to report).
bool has_design(const Study& st) { return !st.runs.empty() && (st.design.umax > 0 || st.design.robust); }

double max_u_over_runs(const Study& st) {
  double m = 0;
  for (const auto& r : st.runs) m = std::max(m, r.stats.max_u);
  return m;
}

ordered_json design_summary(const Study& st) {
  ordered_json j;
  if (st.design.umax > 0) {
    j["umax"] = st.design.umax;
    j["max_abs_u"] = max_u_over_runs(st);
    j["within_umax"] = runs_exceeding(st).empty();
  }
  j["robust"] = st.design.robust;
  if (st.design.robust) {
    j["at_vertices"] = st.design.at_vertices;
    j["runs"] = st.runs.size();
    j["converged"] = converged(st);
  }
  return j;
}

std::string design_report(const Study& st, const std::vector<std::string>& figs) {
  std::string md = "## The LMI design\n\n";
  if (st.design.umax > 0) {
    const std::string over = runs_exceeding(st);
    md += fmt::format("- input bound: max |u| over the runs = {} against umax = {} of the design: {}\n",
                      g4(max_u_over_runs(st)), g4(st.design.umax),
                      over.empty() ? "within" : "exceeded by " + over);
    md += "  (the design bounds |u| on an invariant ellipsoid of the linearised loop through its x0; the u plots "
          "draw ±umax)\n";
  }
  if (st.design.robust)
    md += fmt::format("- robust design: {} runs {}, {} converged (table above; figure below)\n", st.runs.size(),
                      st.design.at_vertices ? "at the vertices of the parameter box" : "at the given parameter values",
                      converged(st));
  md += "\n";
  for (const auto& f : figs)
    if (f == "family.png") md += "![family.png](family.png)\n\n";
  return md;
}

// Every run's states and inputs against t, one panel each: the family over
// the box's vertices of a --robust design (with ±umax on the inputs).
std::string design_figure(const Study& st, std::vector<std::string>& figs) {
  if (!st.design.robust || st.runs.empty()) return "";
  const System& sys = *st.system;
  figs.push_back("family.png");
  std::string s = fmt::format("set output 'family.png'\nset terminal pngcairo size 900,{} noenhanced\n"
                              "set multiplot layout {},1 title '{}: the runs {}'\nunset title\nset xlabel 't [s]'\n"
                              "set key top right\n",
                              220 * (sys.n() + sys.m()), sys.n() + sys.m(), sys.problem().name,
                              st.design.at_vertices ? "at the vertices of the box" : "at the given parameter values");
  for (int k = 0; k < sys.n() + sys.m(); ++k) {
    const bool input = k >= sys.n();
    s += fmt::format("set ylabel '{}'\nplot {}", input ? sys.problem().inputs[static_cast<std::size_t>(k - sys.n())]
                                                       : sys.problem().states[static_cast<std::size_t>(k)],
                     family_plot(st, k + 2, k == 0));
    if (input && st.design.umax > 0)
      s += fmt::format(", {0} with lines dt 2 lw 2 lc rgb '#d00000' title 'umax', -{0} with lines dt 2 lw 2 "
                       "lc rgb '#d00000' notitle", st.design.umax);
    s += "\n";
  }
  return s + "unset multiplot\nset xlabel\nset ylabel\nset key default\nset terminal pngcairo size 900,700 noenhanced\n";
}

}  // namespace tfgen::rt::state

// The PNG figures of a `tfsim state` study (study.hpp): one gnuplot script,
// figures.gp in the output directory, that can be rerun or edited by hand.
#include "state/study.hpp"

#include "sim/plots.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

namespace tfgen::rt::state {

namespace fs = std::filesystem;

namespace {

std::string param_label(const System& sys, const std::vector<double>& p) {
  std::string s;
  for (std::size_t k = 0; k < p.size(); ++k) s += fmt::format("{}{} = {:.3g}", k ? ", " : "", sys.problem().parameters[k].name, p[k]);
  return s;
}

std::string label(const System& sys, const std::vector<double>& p, const std::vector<double>& x0) {
  std::string s = "x0 = (";
  for (std::size_t k = 0; k < x0.size(); ++k) s += fmt::format("{}{:.3g}", k ? ", " : "", x0[k]);
  return s + ")" + (p.empty() ? "" : ", " + param_label(sys, p));
}

// Time responses of one run (Figures 6.2, 6.6): the states, the inputs (with
// the design's input bound ±umax), the certificate.
std::string response(const Study& st, const TrajectoryRun& r, std::vector<std::string>& figs) {
  const System& sys = *st.system;
  const int n = sys.n(), m = sys.m(), c = static_cast<int>(sys.certificate().size());
  const int rows = 1 + (m > 0) + (c > 0);
  const std::string csv = r.id + "/trajectory.csv", png = r.id + "/response.png";
  figs.push_back(png);
  std::string s = fmt::format("set output '{}'\nset multiplot layout {},1 title '{}: {}'\n", png, rows,
                              sys.problem().name, label(sys, r.p, r.x0));
  s += fmt::format("set ylabel 'states'\nplot for [k=2:{}] '{}' using 1:k with lines\n", n + 1, csv);
  if (m > 0) s += fmt::format("set ylabel 'inputs'\nplot for [k={}:{}] '{}' using 1:k with lines{}\n", n + 2, n + m + 1, csv,
                              st.design.umax > 0 ? fmt::format(", {0} with lines dt 2 lw 2 lc rgb '#d00000' title 'umax = "
                                                               "{0}', -{0} with lines dt 2 lw 2 lc rgb '#d00000' notitle",
                                                               st.design.umax) : "");
  if (c > 0) s += fmt::format("set ylabel 'certificate'\nplot for [k={}:{}] '{}' using 1:k with lines\n", n + m + 2, n + m + c + 1, csv);
  return s + "unset multiplot\nset ylabel\n";
}

std::string axes(const Study& st) {
  const auto& names = st.system->problem().states;
  std::string s = fmt::format("set xlabel '{}'\nset ylabel '{}'\n", names[static_cast<std::size_t>(st.plane.i)],
                              names[static_cast<std::size_t>(st.plane.j)]);
  if (st.has_plane_box)
    s += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", st.plane.lo_i, st.plane.hi_i, st.plane.lo_j, st.plane.hi_j);
  return s;
}

// The runs' trajectories in the phase plane: the p-family of Figure 7.1.
std::string runs_plot(const Study& st, const std::vector<double>* only_p, std::string& sep) {
  std::string s;
  const int ci = 2 + st.plane.i, cj = 2 + st.plane.j;
  for (const auto& r : st.runs)
    if (!only_p || r.p == *only_p) {
      s += fmt::format("{}'{}/trajectory.csv' using {}:{} with lines lw 2 title '{}'", sep, r.id, ci, cj,
                       label(*st.system, r.p, r.x0));
      sep = ", ";
    }
  return s;
}

std::string phase(const Study& st, std::vector<std::string>& figs) {
  figs.push_back("phase.png");
  std::string sep;
  return "set output 'phase.png'\nset title 'trajectories in the phase plane'\n" + axes(st) + "plot " +
         runs_plot(st, nullptr, sep) + "\nset autoscale\n";
}

// With --roa: the certified set's boundary {V = gamma} (its data file written by write_study).
std::string roa_plot(const Study& st, const std::string& csv) {
  if (!st.roa) return "";
  return fmt::format(", '{}' using 1:2 with lines lw 3 lc rgb '#0072b2' title 'certified: the component of V < {} around 0'", csv,
                     st.roa->gamma_text);
}

// Figures 6.3-6.5: the trajectories from the boundary, the equilibria, the runs of this p.
std::string portrait(const Study& st, std::size_t k, std::vector<std::string>& figs) {
  const std::string png = fmt::format("portrait_{:02}.png", k + 1);
  figs.push_back(png);
  std::string sep = ", ";
  std::string s = fmt::format("set output '{}'\nset title 'phase portrait {}'\n", png,
                              param_label(*st.system, st.portraits[k].p)) + axes(st);
  s += fmt::format("plot 'portrait_{0:02}.csv' using 1:2 with lines lc rgb '#777777' notitle, "
                   "'equilibria_{0:02}.csv' using 1:2 with points pt 7 ps 1.5 lc rgb '#d00000' title 'equilibria'",
                   k + 1);
  s += roa_plot(st, fmt::format("roa_portrait_{:02}.csv", k + 1));
  return s + runs_plot(st, &st.portraits[k].p, sep) + "\nset autoscale\n";
}

// The basin map: converged, diverged and slow initial states in the plane of the box's first two states.
// A box of one state: that state against the time to converge (diverged and slow at t_end).
std::string basin_line(const Study& st, std::size_t k, std::vector<std::string>& figs) {
  const std::string png = fmt::format("basin_{:02}.png", k + 1), csv = fmt::format("basin_{:02}.csv", k + 1);
  figs.push_back(png);
  const int ci = 3 + st.box.index[0], ct = 3 + st.system->n();
  const double t_end = st.settings.value("t_end", 0.0);
  return fmt::format(
      "set output '{0}'\nset title 'basin{1}'\nset xlabel '{2}'\nset ylabel 'time to converge [s]'\n"
      "plot '{3}' using {4}:($2==0?${5}:1/0) with points pt 7 ps 0.4 lc rgb '#009e73' title 'converged', "
      "'' using {4}:($2==1?{6}:1/0) with points pt 7 ps 0.6 lc rgb '#d00000' title 'diverged (at t_end)', "
      "'' using {4}:($2==2?{6}:1/0) with points pt 7 ps 0.6 lc rgb '#e69f00' title 'slow (at t_end)'\n",
      png, st.basins[k].p.empty() ? "" : " " + param_label(*st.system, st.basins[k].p),
      st.system->problem().states[static_cast<std::size_t>(st.box.index[0])],
      csv, ci, ct, t_end);
}

std::string basin(const Study& st, std::size_t k, std::vector<std::string>& figs) {
  if (st.box.index.size() == 1) return basin_line(st, k, figs);
  const std::string png = fmt::format("basin_{:02}.png", k + 1), csv = fmt::format("basin_{:02}.csv", k + 1);
  figs.push_back(png);
  const auto& names = st.system->problem().states;
  const int ci = 3 + st.box.index[0], cj = 3 + st.box.index[1];
  const int ct = 3 + st.system->n();  // converged: coloured by the time to converge
  return fmt::format(
      "set output '{0}'\nset title 'basin{1}: converged (colour: time to converge), diverged, slow'\n"
      "set xlabel '{2}'\nset ylabel '{3}'\nset cblabel 'time to converge [s]'\nset palette rgb 33,13,10\n"
      "set key below\n"
      "plot '{4}' using {5}:($2==0?${6}:1/0):{7} with points pt 7 ps 0.4 lc palette title 'converged', "
      "'' using {5}:($2==1?${6}:1/0) with points pt 2 ps 0.8 lc rgb '#d00000' title 'diverged', "
      "'' using {5}:($2==2?${6}:1/0) with points pt 6 ps 0.8 lc rgb '#000000' title 'slow'{8}\n"
      "set key default\nunset cblabel\n",
      png, st.basins[k].p.empty() ? "" : " " + param_label(*st.system, st.basins[k].p),
      names[static_cast<std::size_t>(st.box.index[0])], names[static_cast<std::size_t>(st.box.index[1])], csv, ci, cj, ct,
      roa_plot(st, fmt::format("roa_basin_{:02}.csv", k + 1)));
}

}  // namespace

std::vector<std::string> figures(const Study& st, const std::string& dir, std::string& why_not) {
  std::vector<std::string> figs;
  std::string s = "# The figures of a tfsim state study; rerun with: gnuplot figures.gp\n"
                  "set datafile separator ','\nset terminal pngcairo size 900,700 noenhanced\n"
                  "set key autotitle columnhead\nset grid\n" +
                  gnuplot_linetypes() + "\n";
  for (const auto& r : st.runs) s += response(st, r, figs);
  s += "set xlabel\n";
  if (st.system->n() >= 2) {
    if (!st.runs.empty()) s += phase(st, figs);
    s += design_figure(st, figs);
    for (std::size_t k = 0; k < st.portraits.size(); ++k) s += portrait(st, k, figs);
  }
  for (std::size_t k = 0; k < st.basins.size(); ++k) s += basin(st, k, figs);
  const fs::path gp = fs::path(dir) / "figures.gp";
  std::ofstream(gp) << s;
  why_not = run_gnuplot(gp.string());
  if (!why_not.empty()) figs.clear();
  return figs;
}

}  // namespace tfgen::rt::state

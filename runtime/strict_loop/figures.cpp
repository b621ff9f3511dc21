// The PNGs of one `tfsim strict` run: figures.gp beside trajectory.csv
// (rerun or edit it by hand), drawn by gnuplot through sim/plots.
#include "sim/plots.hpp"
#include "strict_loop/record.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

namespace tfgen::rt::strict {

namespace fs = std::filesystem;

namespace {

// 'trajectory.csv' using 1:(column('BASE[k]')) for k = 1..count, one plot command.
std::string curves(const char* base, int count, const std::vector<std::string>& titles) {
  std::string s;
  for (int k = 1; k <= count; ++k)
    s += fmt::format("{}'trajectory.csv' using 1:(column('{}[{}]')) with lines title '{}'", k > 1 ? ", " : "", base, k,
                     titles[static_cast<std::size_t>(k - 1)]);
  return s;
}

}  // namespace

std::vector<std::string> figures(const Loop& loop, const RunStats& st, const std::string& out, std::string& why_not) {
  const Problem& pb = loop.problem();
  std::vector<std::string> z_titles, th_titles;
  for (int i = 1; i <= pb.n(); ++i) z_titles.push_back(fmt::format("z_{}", i));
  for (const auto& t : pb.theta) th_titles.push_back(t + "_hat");
  std::string title = fmt::format("{}, {}", pb.name, loop.reference().text());
  if (st.status == Status::Diverged) title += fmt::format(" (diverged at t = {:.4g} s)", st.t_reached);
  std::string theta_true;
  for (int j = 0; j < pb.p(); ++j)
    theta_true += fmt::format(", {} title '{} = {}' dashtype 2", loop.theta()[static_cast<std::size_t>(j)],
                              pb.theta[static_cast<std::size_t>(j)], loop.theta()[static_cast<std::size_t>(j)]);
  const std::string script = fmt::format(
      R"(# Figures of one tfsim strict run; rerun with: gnuplot figures.gp
set datafile separator ','
set terminal pngcairo size 900,500 noenhanced
set key autotitle columnhead
set grid
set xlabel 't [s]'
set output 'y_yr.png'
set title '{0}: output y = {1} and reference y_r'
plot 'trajectory.csv' using 1:(column('y')) with lines title 'y', '' using 1:(column('yr')) with lines dashtype 2 title 'y_r'
set output 'u.png'
set title '{0}: control u'
plot 'trajectory.csv' using 1:(column('u')) with lines title 'u'
set output 'z.png'
set title '{0}: error variables z'
plot {2}
set output 'V.png'
set title '{0}: V = |z|^2/2 + theta_tilde^T Gamma^-1 theta_tilde/2 and V(0) - Q'
plot 'trajectory.csv' using 1:(column('V')) with lines title 'V', '' using 1:({3} - column('Q')) with lines dashtype 2 title 'V(0) - int c|z|^2'
set output 'theta_hat.png'
set title '{0}: parameter estimates'
plot {4}{5}
)",
      title, pb.states.front(), curves("z", pb.n(), z_titles), std::isfinite(st.V0) ? st.V0 : 0.0,
      curves("theta_hat", pb.p(), th_titles), theta_true);
  const fs::path gp = fs::path(out) / "figures.gp";
  {
    std::ofstream f(gp);
    f << script;
    if (!f) return why_not = "cannot write " + gp.string(), std::vector<std::string>{};
  }
  why_not = run_gnuplot(gp.string());
  if (!why_not.empty()) return {};
  std::vector<std::string> files;
  for (const char* name : {"y_yr.png", "u.png", "z.png", "V.png", "theta_hat.png"}) files.push_back((fs::path(out) / name).string());
  return files;
}

}  // namespace tfgen::rt::strict

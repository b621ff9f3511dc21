#include "plots.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

extern char** environ;

namespace tfgen::rt {

namespace fs = std::filesystem;

std::string run_gnuplot(const std::string& script_path) {
  const std::string dir = fs::path(script_path).parent_path().string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = (fs::path(dir) / "plots.log").string();
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  if (!dir.empty()) posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
  const std::string script = fs::path(script_path).filename().string();
  char* argv[] = {const_cast<char*>("gnuplot"), const_cast<char*>(script.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return "gnuplot not found (install gnuplot-nox); no plots";
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "gnuplot failed, see " + log;
  return {};
}

std::string gnuplot_linetypes() {
  static const char* colours[] = {"#9400d3", "#009e73", "#56b4e9", "#e69f00", "#f0e442", "#0072b2",
                                  "#e51e10", "#000000", "#8b4513", "#ff69b4", "#808080", "#00ced1"};
  std::string s;
  for (int i = 0; i < 12; ++i) s += fmt::format("set linetype {} lc rgb '{}' lw 1.5 dt {}\n", i + 1, colours[i], i < 8 ? 1 : 2);
  s += "set linetype cycle 12\n";
  return s;
}

PlotResult plot_run(const std::string& dir, int rho, const std::string& title) {
  PlotResult res;
  const fs::path gp = fs::path(dir) / "plots.gp";
  std::string z_plot;
  for (int i = 1; i <= rho; ++i)
    z_plot += fmt::format("{}'trajectory.csv' using 1:(column('z[{}]')) with lines title 'z_{}'", i > 1 ? ", " : "", i, i);
  const std::string script = fmt::format(
      R"(# Figures of one tfsim run; rerun with: gnuplot plots.gp
set datafile separator ','
set terminal pngcairo size 900,500 noenhanced
set key autotitle columnhead
set grid
set xlabel 't [s]'
set output 'y_yr.png'
set title '{0}: output y and reference y_r'
plot 'trajectory.csv' using 1:2 with lines title 'y', '' using 1:3 with lines dashtype 2 title 'y_r'
set output 'u.png'
set title '{0}: control u'
plot 'trajectory.csv' using 1:4 with lines title 'u'
set output 'z.png'
set title '{0}: error variables z'
plot {1}
set output 'V.png'
set title '{0}: Lyapunov function V'
plot 'trajectory.csv' using 1:(column('V')) with lines title 'V'
)",
      title, z_plot);
  {
    std::ofstream f(gp);
    f << script;
    if (!f) {
      res.message = "cannot write " + gp.string();
      return res;
    }
  }
  res.message = run_gnuplot(gp.string());
  res.ok = res.message.empty();
  if (res.ok)
    for (const char* name : {"y_yr.png", "u.png", "z.png", "V.png"}) res.files.push_back((fs::path(dir) / name).string());
  return res;
}

}  // namespace tfgen::rt

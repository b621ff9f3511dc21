// report.md of a `tfsim state` study (study.hpp).
#include "state/labels.hpp"
#include "state/study.hpp"

#include <fmt/format.h>

#include <cmath>

namespace tfgen::rt::state {

namespace {

// "p = 0.7" (bold), the heading of one parameter value's results.
std::string at_p(const System& sys, const std::vector<double>& p) {
  return p.empty() ? std::string() : "**" + point(param_names(sys), p) + "**: ";
}

std::string cert_header(const System& sys) {
  const auto& c = sys.certificate();
  return c.size() == 1 ? " min G |" : c.size() == 2 ? " max dV/dt |" : "";
}

std::string cert_cell(const System& sys, const RunStats& s) {
  const auto& c = sys.certificate();
  return c.size() == 1 ? " " + g4(s.min_G) + " |" : c.size() == 2 ? " " + g4(s.max_Vdot) + " |" : "";
}

std::string runs_section(const Study& st, const std::vector<std::string>& figs) {
  const System& sys = *st.system;
  std::string md = "## Trajectories\n\n";
  md += "| run | x(0) | p | outcome | final \\|x\\| | t to 1e-3 \\|x(0)\\| | max \\|u\\| |" + cert_header(sys) + "\n";
  md += "|---|---|---|---|---|---|---|" + std::string(sys.certificate().empty() ? "" : "---|") + "\n";
  for (const auto& r : st.runs)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |{}\n", r.id, point(sys.problem().states, r.x0),
                      point(param_names(sys), r.p), outcome_name(r.stats.outcome), g4(r.stats.final_norm),
                      g4(r.stats.t_settle), sys.m() ? g4(r.stats.max_u) : "-", cert_cell(sys, r.stats));
  md += "\n";
  for (const auto& f : figs)
    if (f == "phase.png" || f.find("/response.png") != std::string::npos) md += fmt::format("![{}]({})\n\n", f, f);
  return md;
}

std::string portraits_section(const Study& st, const std::vector<std::string>& figs) {
  const System& sys = *st.system;
  std::string md = "## Phase portraits\n\n";
  for (std::size_t k = 0; k < st.portraits.size(); ++k) {
    const PortraitRun& p = st.portraits[k];
    long long conv = 0;
    for (const auto& s : p.stats) conv += s.outcome == Outcome::Converged;
    md += fmt::format("{}{} trajectories from the boundary of the box, {} converged.\n\n", at_p(sys, p.p),
                      p.stats.size(), conv);
    md += "| equilibrium | type | eigenvalues of the Jacobian |\n|---|---|---|\n";
    for (const auto& e : p.equilibria) {
      std::string ev;
      for (const auto& l : e.eigenvalues)
        ev += (ev.empty() ? "" : ", ") + (l.imag() == 0 ? g4(l.real()) : fmt::format("{} {} {}i", g4(l.real()), l.imag() < 0 ? "-" : "+", g4(std::fabs(l.imag()))));
      md += fmt::format("| {} | {} | {} |\n", point(sys.problem().states, e.x), e.type, ev);
    }
    const std::string fig = fmt::format("portrait_{:02}.png", k + 1);
    for (const auto& f : figs)
      if (f == fig) md += fmt::format("\n![{}]({})\n", f, f);
    md += "\n";
  }
  return md;
}

std::string basins_section(const Study& st, const std::vector<std::string>& figs) {
  const System& sys = *st.system;
  std::string md = fmt::format("## Basin of attraction\n\n{} initial states per parameter value, uniform in the box "
                               "(seed {}); a run converges when |x| < tol before t_end.\n\n", st.samples, st.seed);
  for (std::size_t k = 0; k < st.basins.size(); ++k) {
    const BasinRun& b = st.basins[k];
    const BasinResult& r = b.result;
    const double n = static_cast<double>(r.samples.size());
    md += fmt::format("{}converged {} ({:.2f} %), diverged {} ({:.2f} %), slow {} ({:.2f} %); time to converge: "
                      "median {} s, 95th percentile {} s.\n\n", at_p(sys, b.p), r.converged,
                      100 * r.converged / n, r.diverged, 100 * r.diverged / n, r.slow, 100 * r.slow / n,
                      g4(r.t_median), g4(r.t_p95));
    md += "| worst sample | x(0) | outcome | t to converge | final \\|x\\| |\n|---|---|---|---|---|\n";
    for (long long w : r.worst) {
      const BasinSample& s = r.samples[static_cast<std::size_t>(w)];
      md += fmt::format("| {} | {} | {} | {} | {} |\n", w, point(sys.problem().states, s.x0),
                        outcome_name(s.stats.outcome), g4(s.stats.t_converge), g4(s.stats.final_norm));
    }
    const std::string fig = fmt::format("basin_{:02}.png", k + 1);
    for (const auto& f : figs)
      if (f == fig) md += fmt::format("\n![{}]({})\n", f, f);
    md += "\n";
  }
  return md;
}

}  // namespace

std::string report_markdown(const Study& st, const std::vector<std::string>& figs) {
  const System& sys = *st.system;
  std::string md = fmt::format("# tfsim state: {}\n\n", sys.problem().name);
  md += fmt::format("- command: `{}`\n- problem file: `{}`\n- controller: {}\n", st.command, st.problem_file,
                    st.controller);
  const auto& c = sys.certificate();
  md += fmt::format("- along every run: {}\n\n",
                    c.size() == 1   ? "G(x(t), p) of (6.18)/(6.31), which must stay positive away from 0 (min over |x| >= tol)"
                    : c.size() == 2 ? "V = x'Px of the LMI and dV/dt on this plant (max over |x| >= tol)"
                                    : "no certificate");
  if (!st.runs.empty()) md += runs_section(st, figs);
  if (has_design(st)) md += design_report(st, figs);
  if (!st.portraits.empty()) md += portraits_section(st, figs);
  if (!st.basins.empty()) md += basins_section(st, figs);
  if (st.roa) md += roa_report(st);
  if (!st.warnings.empty()) {
    md += "## Warnings\n\n";
    for (const auto& w : st.warnings) md += "- " + w + "\n";
  }
  return md;
}

}  // namespace tfgen::rt::state

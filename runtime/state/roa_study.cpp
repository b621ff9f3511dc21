// The certified set of `tfsim state --roa` in the study (study.hpp): the
// "roa" object of summary.json, its section of report.md and the curves
// {V = gamma} of the figures (spec region-of-attraction.md section 5).
#include "state/study.hpp"

#include "state/labels.hpp"

#include <fmt/format.h>

#include <cmath>

namespace tfgen::rt::state {

using nlohmann::ordered_json;

namespace {

constexpr std::size_t kListed = 10;  // failures listed per basin

bool run_inside(const Study& st, const TrajectoryRun& r) { return st.roa->inside(r.x0.data(), r.p.data()); }

// The portrait's trajectories that start inside the set: (inside, of those not converged).
std::pair<long long, long long> portrait_inside(const Study& st, const PortraitRun& pr) {
  long long in = 0, failed = 0;
  for (std::size_t k = 0; k < pr.starts.size(); ++k)
    if (st.roa->inside(pr.starts[k].data(), pr.p.data())) ++in, failed += pr.stats[k].outcome != Outcome::Converged;
  return {in, failed};
}

ordered_json basin_roa_json(const Study& st, const BasinRun& b) {
  const System& sys = *st.system;
  const RoaCount& c = b.roa;
  ordered_json j;
  j["p"] = named(param_names(sys), b.p);
  j["samples"] = b.result.samples.size();
  j["inside"] = c.inside, j["inside_converged"] = c.inside_converged;
  j["inside_not_converged"] = c.failed.size();
  j["converged"] = c.converged;
  j["coverage"] = std::isnan(c.coverage()) ? ordered_json(nullptr) : ordered_json(c.coverage());
  ordered_json f = ordered_json::array();
  for (std::size_t k = 0; k < c.failed.size() && k < kListed; ++k) {
    const BasinSample& s = b.result.samples[static_cast<std::size_t>(c.failed[k])];
    f.push_back({{"sample", c.failed[k]}, {"x0", named(sys.problem().states, s.x0)},
                 {"outcome", outcome_name(s.stats.outcome)}});
  }
  j["failures"] = f;
  return j;
}


}  // namespace

long long roa_failures(const Study& st) {
  if (!st.roa) return 0;
  long long n = 0;
  for (const auto& r : st.runs) n += run_inside(st, r) && r.stats.outcome != Outcome::Converged;
  for (const auto& p : st.portraits) n += portrait_inside(st, p).second;
  for (const auto& b : st.basins) n += static_cast<long long>(b.roa.failed.size());
  return n;
}

std::string roa_portrait_curve(const Study& st, std::size_t k) {
  if (!st.roa || !st.has_plane_box) return "";
  const Plane& pl = st.plane;
  return roa_curve(*st.roa, st.system->problem().states, pl.base, st.portraits[k].p, pl.i, pl.j, pl.lo_i, pl.hi_i,
                   pl.lo_j, pl.hi_j);
}

std::string roa_basin_curve(const Study& st, std::size_t k) {
  if (!st.roa || st.box.index.size() < 2) return "";
  const Box& b = st.box;
  return roa_curve(*st.roa, st.system->problem().states, b.base, st.basins[k].p, b.index[0], b.index[1], b.lo[0],
                   b.hi[0], b.lo[1], b.hi[1]);
}

ordered_json roa_summary(const Study& st) {
  const RoaSet& set = *st.roa;
  ordered_json j;
  j["file"] = set.file, j["V"] = set.V_text, j["gamma"] = set.gamma_text;
  j["gamma_rounded_down"] = set.gamma;
  ordered_json runs = ordered_json::array();
  for (const auto& r : st.runs)
    runs.push_back({{"id", r.id}, {"inside", run_inside(st, r)}, {"converged", r.stats.outcome == Outcome::Converged}});
  j["runs"] = runs;
  ordered_json ps = ordered_json::array();
  for (const auto& p : st.portraits) {
    const auto [in, failed] = portrait_inside(st, p);
    ps.push_back({{"p", named(param_names(*st.system), p.p)}, {"inside", in}, {"inside_not_converged", failed}});
  }
  j["portraits"] = ps;
  ordered_json bs = ordered_json::array();
  for (const auto& b : st.basins) bs.push_back(basin_roa_json(st, b));
  j["basins"] = bs;
  j["inside_not_converged"] = roa_failures(st);
  j["held"] = roa_failures(st) == 0;
  return j;
}

std::string roa_report(const Study& st) {
  const System& sys = *st.system;
  const RoaSet& set = *st.roa;
  std::string md = fmt::format("## Certified region of attraction\n\nFrom `{}`: Omega = the component around 0 of "
                               "{{V < gamma}} with V = `{}`, gamma = {}. Every trajectory that starts in Omega converges "
                               "(the certificate); a sample counts as inside when the segment from 0 to it lies in "
                               "{{V < gamma}}, and one inside that does not converge is a failure of the certificate "
                               "or of the simulation.\n\n",
                               set.file, set.V_text, set.gamma_text);
  for (const auto& r : st.runs)
    if (run_inside(st, r))
      md += fmt::format("- {} starts inside Omega: {}\n", r.id, outcome_name(r.stats.outcome));
  if (!st.runs.empty()) md += "\n";
  for (const auto& p : st.portraits) {
    const auto [in, failed] = portrait_inside(st, p);
    md += fmt::format("{}portrait: {} of its {} trajectories start inside Omega, {} of them did not converge.\n\n",
                      p.p.empty() ? "" : "**" + point(param_names(sys), p.p) + "**: ", in, p.starts.size(), failed);
  }
  for (const auto& b : st.basins) {
    const RoaCount& c = b.roa;
    const double cov = c.coverage();
    md += fmt::format("{}{} of {} samples inside Omega, {} of them converged{}; coverage: {} of the {} converged "
                      "samples are inside Omega ({}).\n\n",
                      b.p.empty() ? "" : "**" + point(param_names(sys), b.p) + "**: ", c.inside,
                      b.result.samples.size(), c.inside_converged, c.failed.empty() ? "" : " (**FAILED**)",
                      c.inside_converged, c.converged, std::isnan(cov) ? "-" : fmt::format("{:.2f} %", 100 * cov));
    if (c.failed.size() > kListed) md += fmt::format("The first {} of the {} that did not converge:\n\n", kListed, c.failed.size());
    for (std::size_t k = 0; k < c.failed.size() && k < kListed; ++k) {
      const BasinSample& s = b.result.samples[static_cast<std::size_t>(c.failed[k])];
      md += fmt::format("- sample {} inside Omega: {} ({})\n", c.failed[k], outcome_name(s.stats.outcome),
                        point(sys.problem().states, s.x0));
    }
    if (!c.failed.empty()) md += "\n";
  }
  return md;
}

}  // namespace tfgen::rt::state

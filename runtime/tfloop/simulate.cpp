#include "tfloop/simulate.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

namespace tfgen::rt {

namespace {

// The first signal that is not finite or out of bound, or empty.
std::string check(const ClosedLoop& loop, const double* s, const Signals& g, double bound) {
  const auto& names = loop.state_names();
  auto bad = [bound](double v) { return !std::isfinite(v) || std::fabs(v) > bound; };
  auto what = [bound](double v) { return std::isfinite(v) ? fmt::format("|{}| exceeds the bound {}", v, bound) : std::string("is not finite"); };
  for (int i = 0; i < loop.size(); ++i)
    if (bad(s[i]) && i != loop.int_z2()) return names[i] + " " + what(s[i]);
  if (bad(g.u)) return "u " + what(g.u);
  if (!std::isfinite(g.V)) return "V is not finite";
  for (int i = 0; i < g.z.size(); ++i)
    if (!std::isfinite(g.z[i])) return fmt::format("z[{}] is not finite", i + 1);
  return {};
}

}  // namespace

SimResult simulate(ClosedLoop& loop, std::vector<double> s, const SimOptions& opt, const Observer& observe,
                   const Observer& observe_step) {
  const auto t0 = std::chrono::steady_clock::now();
  SimResult res;
  Signals g;  // reused: no allocation per sample
  // The check of one state: false (and the failure recorded) when it fails.
  auto judge = [&](const std::vector<double>& x, double t) {
    const std::string bad = check(loop, x.data(), g, opt.bound);
    res.t_stop = t;
    if (bad.empty()) return true;
    res.finished = false;
    res.failed_signal = bad.substr(0, bad.find(' '));
    res.failed_time = t;
    res.failure = fmt::format("{} at t = {} s", bad, t);
    res.x_fail = x;
    return false;
  };
  auto visit = [&](const std::vector<double>& x, double t) {
    loop.observe_into(x.data(), t, g);
    if (!judge(x, t)) return false;
    observe(x.data(), g);
    return true;
  };
  SimOptions so = opt;
  so.on_step = [&](const std::vector<double>& x, double t) {  // every accepted step: the bound and the norms
    loop.observe_step(x.data(), t, g);
    if (!judge(x, t)) return false;
    if (observe_step) observe_step(x.data(), g);
    return true;
  };
  const IntegrationResult ir =
      integrate([&loop](const double* x, double t, double* dx) { loop.rhs(x, t, dx); }, std::move(s), so, visit);
  res.steps = ir.steps;
  res.last_step = ir.last_step;
  res.integration = ir;
  if (ir.step_collapsed) {
    res.finished = false;
    res.failed_signal = "step";
    res.failed_time = ir.t_collapse;
    res.failure = ir.collapse_message;
  }
  res.evaluations = loop.evaluations();
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace tfgen::rt

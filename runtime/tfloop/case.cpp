#include "tfloop/case.hpp"
#include "tfloop/sampling.hpp"

#include "sim/poly.hpp"
#include "sim/progress.hpp"
#include "tfloop/figures.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace tfgen::rt {

namespace fs = std::filesystem;
using nlohmann::json;

json vec_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

void write_json_atomically(const fs::path& path, const json& j) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

namespace {

json plant_json(const Plant& p) {
  json j = json::object();
  const auto names = theta_names(p.n, p.m);
  const Eigen::VectorXd th = p.theta();
  for (std::size_t i = 0; i < names.size(); ++i) j[names[i]] = th[static_cast<int>(i)];
  return j;
}

// Why the bounds of Theorems 2 and 3 do not apply to this run, or "".
std::string bounds_caveat(const SimRequest& req, const Plant& plant) {
  if (!req.perturb.empty()) return "the law is perturbed (--perturb)";
  if (!req.disturbance.empty()) return "the output is disturbed (--disturbance)";
  Poly B(plant.b.data(), plant.b.data() + plant.b.size());
  if (!is_hurwitz(B)) return "the plant is not minimum phase";
  return "";
}

json integrator_json(const SimOptions& so, const SimResult& res) {
  json j = {{"method", method_name(so.method)}, {"t_end", so.t_end}, {"sample", so.sample}, {"bound", so.bound}};
  const IntegrationResult& ir = res.integration;
  j["used"] = method_name(ir.used);
  if (so.method == Method::Auto)
    j["switch"] = ir.t_switch < 0 ? json(nullptr)
                                  : json{{"t", ir.t_switch}, {"h", ir.h_switch}, {"lambda_max", ir.lambda_switch},
                                         {"h_lambda", ir.h_switch * ir.lambda_switch}};
  if (ir.stiff_steps > 0) j["rosenbrock_steps"] = ir.stiff_steps;
  j["max_steps"] = so.max_steps, j["max_wall"] = so.max_wall;
  if (ir.limit_reached) j["limit_reached"] = {{"limit", ir.limit}, {"t", ir.t_limit}, {"h", ir.h_limit}};
  if (so.method == Method::RK4) {
    j["dt"] = so.dt;
    j["last_step"] = res.last_step > 0 ? json(res.last_step) : json(nullptr);
  } else {
    j["first_step"] = so.dt;
    j["rtol"] = so.rtol;
    j["atol"] = so.atol;
  }
  return j;
}

// The status of a run: "diverged", "stopped" (it could not go on: the step
// collapsed or a limit was reached), "bound violated" or "ok".
std::string run_status(const SimResult& res, const json& bounds) {
  if (!res.finished) return res.failed_signal == "step" ? "stopped" : "diverged";
  return bounds["apply"].get<bool>() && !bounds["violated"].empty() ? "bound violated" : "ok";
}

json setting_json(const SimRequest& req, const Setup& su, const LoadResult& loaded, const ClosedLoop& loop,
                  std::optional<double> kappa, const CaseResult& c) {
  const ControllerSource& src = su.src;
  const Gains& gains = loop.gains();
  json sum;
  sum["tfsim"] = "tfsim " TFGEN_VERSION;
  sum["controller"] = {{"name", loaded.controller.name}, {"header", fs::absolute(src.header).string()},
                       {"shared_object", loaded.so_path}, {"key", loaded.key}, {"cache_hit", loaded.cache_hit},
                       {"compile_seconds", loaded.compile_seconds}, {"compile_command", loaded.compile_command},
                       {"n", src.n}, {"m", src.m}, {"rho", src.n - src.m}, {"q", static_cast<int>(src.unknown.size())}};
  json known = json::object();
  for (const auto& [i, v] : src.known) known[theta_names(src.n, src.m)[i]] = v;
  sum["plant"] = {{"theta", plant_json(loop.plant())}, {"known", known},
                  {"disturbance", req.disturbance.empty() ? json(nullptr) : json(req.disturbance)}};
  sum["gains"] = {{"kappa", kappa ? json(*kappa) : json(nullptr)}, {"k", vec_json(gains.k)}, {"c", vec_json(gains.c)},
                  {"d", vec_json(gains.d)}, {"gamma", gains.gamma}};
  std::vector<std::vector<double>> G;
  for (int i = 0; i < gains.Gamma.rows(); ++i) G.push_back(vec_json(gains.Gamma.row(i).transpose()));
  sum["gains"]["Gamma"] = G;
  sum["reference"] = {{"signal", req.reference}, {"filter_denominator", loop.reference().D}, {"xi", req.ref_xi},
                      {"omega", req.ref_omega}};
  json init = json::object();
  const auto& names = loop.state_names();
  for (int i = 0; i < loop.int_z2(); ++i) init[names[i]] = c.s0[i];
  sum["initial_state"] = init;
  sum["trajectory_initialization"] = req.trajectory_init;
  sum["perturb"] = req.perturb.empty() ? json(nullptr) : json{{"spec", req.perturb}, {"seed", req.seed}};
  return sum;
}

json summary_json(const SimRequest& req, const Setup& su, const LoadResult& loaded, const ClosedLoop& loop,
                  std::optional<double> kappa, const CaseResult& c) {
  json sum = setting_json(req, su, loaded, loop, kappa, c);
  sum["integrator"] = integrator_json(c.so, c.res);
  sum["poles"] = c.poles.to_json();
  sum["sampling_limits"] = c.sampling;
  sum["run"] = {{"t_stop", c.res.t_stop}, {"steps", c.res.steps}, {"evaluations", c.res.evaluations},
                {"wall_seconds", c.res.wall_seconds},
                {"sim_seconds_per_wall_second", c.res.wall_seconds > 0 ? c.res.t_stop / c.res.wall_seconds : 0.0}};
  sum.update(c.stats.to_json(loop));
  // The bounds are theorems about the exact solution under the design's
  // assumptions: a simulated value above one is a violation.
  json& b = sum["bounds"];
  const std::string caveat = bounds_caveat(req, loop.plant());
  b["apply"] = caveat.empty();
  b["not_applicable"] = caveat.empty() ? json(nullptr) : json(caveat);
  b["violated"] = json::array();
  for (const Bound& x : c.stats.bounds(loop))
    if (!x.holds()) b["violated"].push_back(x.key);
  sum["status"] = run_status(c.res, b);
  if (!c.res.finished) {
    sum["divergence"] = {{"t", c.res.failed_time}, {"signal", c.res.failed_signal}, {"message", c.res.failure}};
    if (!c.diagnosis.empty()) sum["divergence"]["diagnosis"] = c.diagnosis;
  }
  return sum;
}

// "||z||_2 = 0.1 <= 7.3 (2.106)" or "... > 7.3 (2.106) VIOLATED".
std::string bound_text(const char* what, const Bound& b, bool apply) {
  const bool ok = b.holds();
  return fmt::format("{} = {:.4g} {} {:.4g} {}{}", what, b.simulated, ok ? "<=" : ">", b.value, b.equation.substr(0, 7),
                     ok ? "" : apply ? " VIOLATED" : " (exceeded)");
}

void print_case(const fs::path& dir, const ClosedLoop& loop, const CaseResult& c, bool plots) {
  const json& m = c.summary["metrics"];
  const std::string status = c.summary["status"];
  const RunStats& st = c.stats;
  std::printf("%s: %s, t = %g s, |y-yr|inf = %.3g (t >= %g s: %s), |u|inf = %.3g, V0 = %.4g, V increased: %s\n",
              dir.string().c_str(), status == "ok" ? "ok" : status == "diverged" ? "DIVERGED" : status == "stopped" ? "STOPPED" : "BOUND VIOLATED",
              c.res.t_stop, m["e_inf"].get<double>(), st.tail_from,
              st.e_inf_tail < 0 ? "n/a" : fmt::format("{:.3g}", st.e_inf_tail).c_str(), m["u_inf"].get<double>(),
              st.V0, st.V_increased ? "yes" : "no");
  const json& bj = c.summary["bounds"];
  const bool apply = bj["apply"];
  const std::vector<Bound> b = st.bounds(loop);
  std::printf("  bounds%s: %s; %s; %s; %s\n",
              apply ? "" : fmt::format(" (not theorems here: {})", bj["not_applicable"].get<std::string>()).c_str(),
              bound_text("||z||_2", b[0], apply).c_str(), bound_text("||z||_inf", b[1], apply).c_str(),
              bound_text("||z||_inf", b[2], apply).c_str(), bound_text("||theta~||_inf", b[3], apply).c_str());
  if (!c.sampling.is_null())
    std::printf("  firmware: largest stable sampling period %.3g s (step_euler), %.3g s (step_rk4); fastest pole %.3g 1/s\n",
                c.sampling["step_euler"].get<double>(), c.sampling["step_rk4"].get<double>(),
                c.poles.fastest_pole().real());
  std::printf("  files: %s/trajectory.csv, summary.json%s\n", dir.string().c_str(),
              plots ? ", y_yr.png, u.png, z.png, V.png" : "");
}

// The stderr line of a run that did not end well, and its exit status.
int report_outcome(const fs::path& dir, const CaseResult& c) {
  const std::string status = c.summary["status"];
  if (status == "stopped") {
    std::fprintf(stderr, "tfsim: cannot go on: %s (details: %s/summary.json)\n", c.res.failure.c_str(),
                 dir.string().c_str());
    return 1;
  }
  if (status == "diverged") {
    std::fprintf(stderr, "tfsim: diverged: %s (output so far kept in %s)%s\n", c.res.failure.c_str(),
                 dir.string().c_str(),
                 c.so.method == Method::RK4 ? "; RK4 is unstable at this dt: try a smaller --dt or --integrator adaptive" : "");
    return 1;
  }
  if (status == "bound violated") {
    std::fprintf(stderr,
                 "tfsim: bound violated: %s above the theorem's bound: the trajectory is not the exact "
                 "solution's (try a smaller --dt, or tighter --rtol/--atol)\n",
                 c.summary["bounds"]["violated"].dump().c_str());
    return 1;
  }
  return 0;
}

// The largest stable period of the firmware steps (tfloop/sampling.hpp) at
// the states the poles were taken at; null for a run that did not finish.
json sampling_json(ClosedLoop& loop, const PoleRecorder& poles, bool finished) {
  if (!finished || poles.states().empty() || !(std::abs(poles.fastest_pole()) > 0)) return nullptr;
  // The search brackets the explicit limit of the fastest pole, 2.785/|λ|max, by 10^±3.
  const double hi = 1e3 * kRk4Limit / std::abs(poles.fastest_pole()), lo = 1e-6 * hi;
  return {{"step_euler", sampling_limit(loop, poles.states(), FirmwareStep::Euler, lo, hi)},
          {"step_rk4", sampling_limit(loop, poles.states(), FirmwareStep::Rk4, lo, hi)},
          {"states", poles.states().size()},
          {"note", "the largest control period at which NAME_step's step (u, y, y_r held over it) keeps this run's "
                   "loop stable, from its Jacobian at these states (docs/embedded.md)"}};
}

// Integrates one loop, writing trajectory.csv and feeding the hook.
void integrate(const SimRequest& req, ClosedLoop& loop, const fs::path& dir, RunHook* hook, CaseResult& c) {
  c.so.method = req.integrator == "rk4"          ? Method::RK4
                : req.integrator == "adaptive"   ? Method::Adaptive
                : req.integrator == "rosenbrock" ? Method::Rosenbrock
                                                 : Method::Auto;
  c.so.jacobian = [&loop](const double* x, double t, double* J, double* d) { loop.jacobian(x, t, J, d); };
  c.so.max_steps = req.max_steps, c.so.max_wall = req.max_wall;
  c.poles = PoleRecorder(req.t_end, req.sample);
  c.so.t_end = req.t_end, c.so.dt = req.dt, c.so.rtol = req.rtol, c.so.atol = req.atol, c.so.sample = req.sample;
  c.so.bound = req.bound;
  Progress progress(!req.quiet && progress_terminal(), dir.string(), req.t_end);
  c.so.progress = [&progress](double t, long long steps, double h) { progress(t, steps, h); };
  c.stats.tail_from = req.tail_from ? *req.tail_from : 0.75 * req.t_end;
  const SampleGrid grid(req.sample, req.t_end);
  c.stats.t_final = grid.time(grid.last());
  TrajectoryWriter csv((dir / "trajectory.csv").string(), loop);
  bool first = true;
  auto sample = [&](const double* x, const Signals& g) {
    if (first) {
      // V may rise by what the integrator is allowed to get wrong, no more.
      const double scale = std::max(1.0, g.V);
      c.stats.V_tol = c.so.method == Method::RK4 ? 1e-9 * scale : 100.0 * (c.so.atol + c.so.rtol * scale);
      first = false;
    }
    c.stats.add(loop, x, g);
    csv.write(x, g);
    c.s_end.assign(x, x + loop.size());
    c.t_end = g.t;
    c.poles.observe(loop, x, g.t);
    if (hook) hook->observe(x, g.t);
  };
  auto step = [&](const double* x, const Signals& g) { c.stats.add_step(loop, x, g); };
  c.res = simulate(loop, c.s0, c.so, sample, step);
  csv.flush();
  const IntegrationResult& ir = c.res.integration;
  if (ir.limit_reached || ir.step_collapsed) {  // a run that could not go on: why
    const std::string why = ir.limit_reached ? fmt::format("stopped by --{} after {} steps", ir.limit == "max_steps" ? "max-steps" : "max-wall", ir.steps)
                                             : "the step size collapsed";
    const double t = ir.limit_reached ? ir.t_limit : ir.t_collapse;
    c.res.finished = false;
    c.res.failed_signal = "step";
    c.res.failed_time = t;
    c.diagnosis = stiffness_diagnosis(loop, ir.x_limit.data(), t, ir.h_limit, why, ir.used == Method::Rosenbrock);
    c.res.failure = stiffness_line(loop, ir.x_limit.data(), t, ir.h_limit, why, ir.used == Method::Rosenbrock);
    c.poles.finish(loop, ir.x_limit.data(), t);
  } else if (!c.s_end.empty()) {  // the last sample (none: the check failed at t = 0)
    c.poles.finish(loop, c.s_end.data(), c.t_end);
  }
  c.sampling = sampling_json(loop, c.poles, c.res.finished);
}

}  // namespace

CaseResult run_case(const SimRequest& req, const Setup& su, const LoadResult& loaded, const Plant& plant,
                    const Gains& gains, std::optional<double> kappa, const fs::path& dir, const HookFactory& make_hook) {
  fs::create_directories(dir);
  ClosedLoop loop(loaded.controller, plant, su.src.unknown, gains, su.ref, su.perturb);
  CaseResult c;
  c.s0 = initial_state(req, loop);
  std::unique_ptr<RunHook> hook = make_hook ? make_hook(loop, kappa) : nullptr;
  integrate(req, loop, dir, hook.get(), c);
  c.summary = summary_json(req, su, loaded, loop, kappa, c);
  write_json_atomically(dir / "summary.json", c.summary);

  const std::string title = fmt::format("{}{}", loaded.controller.name, kappa ? fmt::format(", kappa = {}", *kappa) : "");
  if (hook) c.hook = hook->finish(dir.string(), title, !req.no_plots, c.summary);
  bool plots = false;
  if (!req.no_plots) {
    const PlotResult p = plot_run(dir.string(), su.src.n - su.src.m, title);
    if (!p.ok) std::fprintf(stderr, "tfsim: warning: %s\n", p.message.c_str());
    plots = !p.files.empty();
  }
  if (!req.quiet) print_case(dir, loop, c, plots);
  c.exit_status = report_outcome(dir, c);
  return c;
}

}  // namespace tfgen::rt

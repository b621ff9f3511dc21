// tfsim strict: options and their rules, the true plant generated from the
// problem file (tfgen::strict::plant_code) or read from --plant, both evals
// compiled through the cache, and the calls into runtime/strict_loop.
#include "cli/strict_cli.hpp"

#include "cli/parse_cli.hpp"

#include "emit/numbers.hpp"
#include "emit/write.hpp"
#include "sim/compile.hpp"
#include "sim/csv_writer.hpp"
#include "sim/manifest.hpp"
#include "sim/output_limit.hpp"
#include "sim/parse.hpp"
#include "sim/progress.hpp"
#include "strict/plant.hpp"
#include "strict/problem.hpp"
#include "strict/smooth.hpp"
#include "strict_loop/record.hpp"

#include <CLI/CLI.hpp>
#include <cln/dfloat.h>
#include <cln/real.h>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <unistd.h>

namespace tfgen::rt {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using strict::Gains;
using strict::Loop;
using strict::RunSettings;

struct Args {
  std::string problem, controller, plant, out, reference = "sin:1,0.5", integrator = "auto", cache, cxx;
  std::vector<std::string> theta, c, kappa, gamma, x0, theta_hat0;
  double t_end = 20, dt = 1e-3, rtol = 1e-9, atol = 1e-12, sample = 0.01, bound = 1e6, transient = -1, v_tol = 1e-6,
         max_wall = 60, max_output = kDefaultMaxOutput;
  long long max_steps = 5000000;  // the bounds of every tfsim run (docs/runtime.md, Limits)
  bool no_plots = false, quiet = false;
  std::map<std::string, bool> given;  // options on the command line
};

// "1,2,3" (and repeated options) as numbers.
std::vector<double> values(const std::vector<std::string>& items, const std::string& what) {
  std::vector<double> v;
  for (const auto& item : items)
    for (const auto& s : split(item, ',')) v.push_back(parse_number(s, what));
  return v;
}

// n values or one for all (default `fallback`), each checked by `ok`.
std::vector<double> per_state(const std::vector<std::string>& items, int n, double fallback, const std::string& what,
                              bool positive) {
  std::vector<double> v = items.empty() ? std::vector<double>{fallback} : values(items, what);
  if (v.size() == 1) v.assign(static_cast<std::size_t>(n), v[0]);
  if (static_cast<int>(v.size()) != n) throw BadInput(fmt::format("{}: {} values for n = {} (give n or one)", what, v.size(), n));
  for (double x : v)
    if (positive ? !(x > 0) : !(x >= 0)) throw BadInput(fmt::format("{}: {} is not {}", what, x, positive ? "> 0" : ">= 0"));
  return v;
}

// NAME=VALUE for every name (each once), or with `positional`, a plain list of all values.
std::vector<double> by_name(const std::vector<std::string>& items, const std::vector<std::string>& names,
                            const std::string& what, bool required, bool positional) {
  std::vector<double> v(names.size(), 0.0);
  std::vector<bool> seen(names.size(), false);
  std::vector<std::string> all;
  for (const auto& item : items)
    for (const auto& s : split(item, ',')) all.push_back(s);
  if (positional && !all.empty() && all.front().find('=') == std::string::npos) {
    if (all.size() != names.size())
      throw BadInput(fmt::format("{}: {} values for ({}); give all or NAME=VALUE", what, all.size(), fmt::join(names, ", ")));
    for (std::size_t k = 0; k < all.size(); ++k) v[k] = parse_number(all[k], what);
    return v;
  }
  for (const auto& s : all) {
    const auto [name, value] = key_value(s, what);
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw BadInput(fmt::format("{}: no parameter '{}' in the problem ({})", what, name, fmt::join(names, ", ")));
    const auto k = static_cast<std::size_t>(it - names.begin());
    if (seen[k]) throw BadInput(fmt::format("{}: '{}' given twice", what, name));
    seen[k] = true, v[k] = parse_number(value, what + " " + name);
  }
  for (std::size_t k = 0; k < names.size(); ++k)
    if (required && !seen[k]) throw BadInput(fmt::format("{}: give the true value of '{}' ({}=VALUE)", what, names[k], names[k]));
  return v;
}

// Γ = γ I (one value), diag (p values) or full (p² values, row-major).
std::vector<double> gamma_matrix(const std::vector<std::string>& items, int p) {
  std::vector<double> v = items.empty() ? std::vector<double>{1.0} : values(items, "--gamma");
  std::vector<double> G(static_cast<std::size_t>(p * p), 0.0);
  if (v.size() == 1 || static_cast<int>(v.size()) == p) {
    for (int j = 0; j < p; ++j) G[static_cast<std::size_t>(j * p + j)] = v[v.size() == 1 ? 0 : static_cast<std::size_t>(j)];
    return G;  // positive definiteness: the loop checks
  }
  if (static_cast<int>(v.size()) != p * p)
    throw BadInput(fmt::format("--gamma: {} values for p = {} (give 1, p or p*p, row-major)", v.size(), p));
  return v;
}

// Spec section 1 at the initial state: f, phi, beta defined and smooth, beta != 0 (strict/smooth.hpp).
void check_initial_state(const tfgen::strict::Problem& pr, const std::vector<double>& x0) {
  tfgen::strict::Point at{{}, fmt::format("x(0) = ({})", fmt::join(x0, ", "))};
  for (double v : x0) at.x.push_back(cln::rational(cln::cl_DF(v)));
  try {
    tfgen::strict::check_smooth(pr, at);
  } catch (const InputError& e) {
    throw BadInput(std::string("--x0: ") + e.what());
  }
}

strict::Problem runtime_problem(const tfgen::strict::Problem& pr) {
  return {pr.name, pr.states, pr.theta, pr.damping};
}

// The controller's manifest must describe this problem.
std::string check_manifest(const json& m, const tfgen::strict::Problem& pr, const std::string& path) {
  const std::string design = m.value("design", std::string("?"));
  if (design != "strict-feedback")
    throw BadInput(fmt::format("--controller {}: design '{}', not strict-feedback (tfgen strict FILE)", path, design));
  if (m.value("states", std::vector<std::string>{}) != pr.states || m.value("theta", std::vector<std::string>{}) != pr.theta)
    throw BadInput(fmt::format("--controller {}: states ({}) and theta ({}) of another problem; {} has ({}) and ({})", path,
                               fmt::join(m.value("states", std::vector<std::string>{}), ", "),
                               fmt::join(m.value("theta", std::vector<std::string>{}), ", "), pr.name,
                               fmt::join(pr.states, ", "), fmt::join(pr.theta, ", ")));
  if (m.value("damping", false) != pr.damping)
    throw BadInput(fmt::format("--controller {}: damping {} but the problem says damping {}", path, m.value("damping", false),
                               pr.damping));
  return m.value("law", std::string("tuning-functions"));
}

void check_options(const Args& a, const tfgen::strict::Problem& pr) {
  auto has = [&](const char* o) { return a.given.at(o); };
  if (has("--kappa") && !pr.damping)
    throw BadInput(fmt::format("--kappa: problem {} has no nonlinear damping (\"damping\": true in the file)", pr.name));
  if (a.integrator == "rk4" && (has("--rtol") || has("--atol")))
    throw BadInput("--rtol/--atol: the rk4 integrator takes fixed steps (--dt); use --integrator adaptive|rosenbrock|auto");
  if (!(a.t_end > 0)) throw BadInput("--t-end must be > 0");
  if (!(a.sample > 0)) throw BadInput("--sample must be > 0");
  if (!(a.dt > 0)) throw BadInput("--dt must be > 0");
  if (!(a.rtol > 0) || !(a.atol > 0)) throw BadInput("--rtol and --atol must be > 0");
  if (!(a.bound > 0)) throw BadInput("--bound must be > 0");
  if (has("--transient") && !(a.transient >= 0 && a.transient < a.t_end))
    throw BadInput("--transient: must be in [0, --t-end)");
  if (a.integrator == "rk4") {
    const double r = a.sample / a.dt;
    if (std::fabs(r - std::round(r)) > 1e-9 * r || std::round(r) < 1)
      throw BadInput(fmt::format("--sample {} is not a whole number of RK4 steps --dt {}", a.sample, a.dt));
  }
}

Method method(const std::string& s) {
  return s == "rk4" ? Method::RK4 : s == "adaptive" ? Method::Adaptive : s == "rosenbrock" ? Method::Rosenbrock : Method::Auto;
}

RunSettings run_settings(const Args& a) {
  RunSettings rs;
  rs.integ.method = method(a.integrator);
  rs.integ.t_end = a.t_end, rs.integ.dt = a.dt, rs.integ.rtol = a.rtol, rs.integ.atol = a.atol, rs.integ.sample = a.sample;
  rs.integ.max_steps = a.max_steps, rs.integ.max_wall = a.max_wall;
  rs.bound = a.bound, rs.transient = a.transient, rs.v_tol = a.v_tol;
  return rs;
}

// Loads a header through the compile cache; a compile error is bad input (exit 2).
// `option` names the header in a message (an unreadable file is bad input too).
Controller load(const std::string& header, const Args& a, const std::string& option) {
  CompileOptions co;
  co.cache_dir = a.cache, co.cxx = a.cxx;
  co.progress = !a.quiet;  // a line while the compiler runs, on a terminal only
  try {
    return load_controller(header, co).controller;
  } catch (const BadInput&) {
    throw;
  } catch (const std::exception& e) {
    throw BadInput(option + ": " + e.what());
  }
}

// OUT/plant and OUT itself; a directory that cannot be made is bad input naming --out.
void make_out(const fs::path& out, const std::optional<tfgen::strict::PlantCode>& pc) {
  try {
    if (pc) write_atomically((out / "plant").string(), {{pc->name + ".hpp", pc->header}});
    fs::create_directories(out);
  } catch (const fs::filesystem_error& e) {
    throw BadInput(fmt::format("--out {}: cannot create the directory ({})", out.string(), e.code().message()));
  } catch (const std::exception& e) {
    throw BadInput(fmt::format("--out: {}", e.what()));
  }
}

// A generated header loaded through the cache from a temporary file (the
// cache keeps its own copy), so that bad input leaves no OUT behind.
Controller load_generated(const tfgen::strict::PlantCode& pc, const Args& a) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("tfsim-strict-{}", ::getpid());
  write_atomically(dir.string(), {{pc.name + ".hpp", pc.header}});
  struct Remove {
    fs::path d;
    ~Remove() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } remove{dir};
  return load((dir / (pc.name + ".hpp")).string(), a, "the plant of " + pc.name);
}

// "identity error 2e-07 <= tolerance 3e-03" or "identity FAILS: error 1.1 > tolerance 3e-03".
std::string identity_text(const strict::RunStats& st) {
  if (st.identity_holds) return fmt::format("identity error {:.2g} <= tolerance {:.2g}", st.max_identity_error, st.identity_tolerance);
  return fmt::format("identity FAILS: error {:.2g} > tolerance {:.2g}", st.max_identity_error, st.identity_tolerance);
}

std::string print_line(const strict::RunStats& st, const std::string& name) {
  if (st.status != strict::Status::Completed) return fmt::format("{}: {}", name, st.message);
  return fmt::format("{}: completed to t = {:.6g} s in {} steps ({} evaluations): max |e| after t = {:.4g} s is {:.3g}, V {} "
                     "({:.3g} -> {:.3g}), {}, max |theta_hat| = {:.4g}",
                     name, st.t_reached, st.steps, st.evaluations, st.transient, st.max_e_after,
                     st.V_non_increasing ? "non-increasing" : fmt::format("ROSE by {:.3g}", st.max_V_rise), st.V0,
                     st.V_end, identity_text(st), st.max_theta_hat);
}

// 0: completed and V(t) - V(0) + Q(t) = 0 held to its tolerance; 1 otherwise (the outputs are kept).
bool passed(const strict::RunStats& st) { return st.status == strict::Status::Completed && st.identity_holds; }

int run(const Args& a, const std::string& command) {
  tfgen::strict::Problem pr;
  try {
    pr = tfgen::strict::read_problem(a.problem);
  } catch (const InputError& e) {
    throw BadInput(e.what());
  }
  check_options(a, pr);
  const int n = static_cast<int>(pr.n()), p = static_cast<int>(pr.p());
  json man;
  try {
    man = read_manifest(a.controller);
  } catch (const BadInput& e) {
    const std::string what = e.what();  // "--header: ..."
    throw BadInput("--controller" + what.substr(what.find(':')));
  }
  strict::RunInfo info;
  info.command = command, info.problem_file = a.problem, info.controller = a.controller;
  info.law = check_manifest(man, pr, a.controller);
  Gains g;
  g.c = per_state(a.c, n, 1.0, "--c", true);
  if (pr.damping) g.kappa = per_state(a.kappa, n, 0.1, "--kappa", false);
  g.Gamma = gamma_matrix(a.gamma, p);
  const std::vector<double> theta = by_name(a.theta, pr.theta, "--theta", true, false);
  info.x0 = a.x0.empty() ? std::vector<double>(static_cast<std::size_t>(n), 0.0) : values(a.x0, "--x0");
  if (static_cast<int>(info.x0.size()) != n)
    throw BadInput(fmt::format("--x0: {} values for the {} states ({})", info.x0.size(), n, fmt::join(pr.states, ", ")));
  check_initial_state(pr, info.x0);
  info.theta_hat0 = by_name(a.theta_hat0, pr.theta, "--theta-hat0", false, true);
  strict::Reference ref(a.reference, n);

  Controller ctl = load(a.controller, a, "--controller");
  const fs::path out = a.out;
  Controller plant;
  std::optional<tfgen::strict::PlantCode> pc;
  if (a.plant.empty()) {  // the true plant of the problem file (spec section 1), kept in OUT/plant
    pc = tfgen::strict::plant_code(pr);
    plant = load_generated(*pc, a);
    info.plant = (out / "plant" / (pc->name + ".hpp")).string();
  } else {
    plant = load(a.plant, a, "--plant"), info.plant = a.plant;
  }
  const Loop loop(runtime_problem(pr), plant, ctl, g, theta, ref);  // the last check of the input
  const double rows = sample_rows(a.t_end, a.sample);
  check_output_size(csv_bytes(rows, static_cast<double>(strict::trajectory_columns(loop).size())), a.max_output,
                    fmt::format("trajectory.csv of {:.3g} rows", rows));
  make_out(out, pc);
  const RunSettings rs = run_settings(a);

  const auto start = std::chrono::steady_clock::now();
  strict::RunStats st;
  {
    Progress progress(!a.quiet && progress_terminal(), out.string(), rs.integ.t_end);
    RunSettings s = rs;
    s.integ.progress = [&](double t, long long steps, double h) { progress(t, steps, h); };
    CsvWriter csv((out / "trajectory.csv").string(), strict::trajectory_columns(loop));
    st = strict::run(loop, info.x0, info.theta_hat0, s, [&](double t, const double* X, const strict::Sample& smp) {
      const auto row = strict::trajectory_row(loop, t, X, smp);
      csv.add(row.data(), row.size());
      csv.end_row();
    });
  }
  info.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string why_not = "--no-plots";
  std::vector<std::string> figs;
  if (!a.no_plots) figs = strict::figures(loop, st, out.string(), why_not);
  auto sum = strict::summary(loop, rs, st, info);
  sum["figures"] = figs;
  if (!a.no_plots && !why_not.empty()) sum["warnings"] = {"no figures: " + why_not};
  write_atomically(out.string(), {{"summary.json", sum.dump(2) + "\n"}});
  if (!a.quiet) {
    std::printf("%s\n", print_line(st, pr.name).c_str());
    std::printf("wrote %s/trajectory.csv, summary.json%s\n", out.c_str(), figs.empty() ? "" : " and figures");
  } else if (!passed(st)) {
    std::fprintf(stderr, "tfsim strict: %s\n", print_line(st, pr.name).c_str());
  }
  return passed(st) ? 0 : 1;
}

}  // namespace

int strict_main(int argc, char** argv) {
  CLI::App app{"tfsim strict: simulate a strict-feedback closed loop (docs/strict-feedback.md)", "tfsim strict"};
  Args a;
  app.add_option("problem", a.problem, "the problem file (examples/strict/*.json)")->required();
  app.add_option("--controller", a.controller, "the controller NAME.hpp of tfgen strict FILE, its NAME.json beside it")->required();
  app.add_option("--theta", a.theta, "the true parameters: NAME=VALUE,... (every theta of the file)")->required();
  app.add_option("--reference", a.reference, "step:A,T (A through 1/(T s+1)^(n+1)), sin:A,w[,phase], or a sum sin:...+sin:... (default sin:1,0.5)");
  app.add_option("--c", a.c, "gains c_i > 0: n values or one for all (default 1)");
  app.add_option("--kappa", a.kappa, "damping problems: kappa_i >= 0, n values or one (default 0.1)");
  app.add_option("--gamma", a.gamma, "adaptation gain Gamma: gamma (gamma I), p values (diagonal) or p*p (row-major) (default 1)");
  app.add_option("--x0", a.x0, "initial state x(0): n values (default 0)");
  app.add_option("--theta-hat0", a.theta_hat0, "initial estimate: p values or NAME=VALUE,... (default 0)");
  app.add_option("--t-end", a.t_end, "simulated time in s (default 20)");
  app.add_option("--integrator", a.integrator, "auto (default: Dormand-Prince, Rosenbrock once stiff), adaptive, rosenbrock, rk4")
      ->check(CLI::IsMember({"auto", "adaptive", "rosenbrock", "rk4"}));
  app.add_option("--dt", a.dt, "RK4 step; first step of the others (default 1e-3)");
  app.add_option("--rtol", a.rtol, "relative tolerance (default 1e-9)");
  app.add_option("--atol", a.atol, "absolute tolerance (default 1e-12)");
  app.add_option("--sample", a.sample, "output interval in s (default 0.01)");
  app.add_option("--bound", a.bound, "|x_i| or |theta_hat_j| above this: diverged, the run stops (default 1e6)");
  app.add_option("--transient", a.transient, "max |e| is taken after this time (default t_end / 2)");
  app.add_option("--v-tol", a.v_tol, "V non-increasing: every rise below v_tol (1 + V(0)) (default 1e-6)");
  app.add_option("--max-steps", a.max_steps, "stop after this many steps (default 5e6; 0: no limit)");
  app.add_option("--max-wall", a.max_wall, "stop after this many seconds of wall time (default 60; 0: no limit)");
  std::string max_output;
  auto* max_out = app.add_option("--max-output", max_output,
                                 "refuse a run whose output is estimated above this many bytes (k, M, G suffixes; "
                                 "default 2G; 0: no limit)");
  app.add_option("--plant", a.plant, "the true plant from this header (slots of NAME_plant.hpp) instead of the problem file's");
  app.add_flag("--no-plots", a.no_plots, "skip the PNG figures");
  app.add_flag("--quiet", a.quiet, "print nothing on success");
  app.add_option("--out", a.out, "output directory")->required();
  app.add_option("--cache", a.cache, "compile cache (default $TFGEN_CACHE_DIR, $XDG_CACHE_HOME/tfgen or ~/.cache/tfgen)");
  app.add_option("--cxx", a.cxx, "C++ compiler (default $TFGEN_CXX, $CXX, clang++ when installed, else c++)");
  if (const int rc = parse_command_line(app, argc, argv, "tfsim strict"); rc >= 0) return rc;
  for (const char* o : {"--kappa", "--rtol", "--atol", "--transient"}) a.given[o] = app.count(o) > 0;
  try {
    if (max_out->count() > 0) a.max_output = parse_output_limit(max_output);
    return run(a, command_line("tfsim strict", argc, argv));
  } catch (const BadInput& e) {
    std::fprintf(stderr, "tfsim strict: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tfsim strict: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace tfgen::rt

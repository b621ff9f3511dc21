// tfsim: generate (or take) a tuning-functions controller, compile and load
// it, simulate the closed loop of spec section 5, and write
// trajectory.csv, summary.json and PNG plots. docs/runtime.md has every
// option and column. Exit status: 0 ok, 1 the run diverged, a bound was
// violated or a tool failed, 2 bad input. The work is in the libraries:
// tfloop/ (the runs), report/ (--report sensitivity), building/ (`tfsim
// building`); this file is the command line.
#include "cli/building_cli.hpp"
#include "cli/state_cli.hpp"
#include "cli/strict_cli.hpp"
#include "cli/parse_cli.hpp"
#include "report/session.hpp"
#include "sim/files.hpp"
#include "sim/output_limit.hpp"
#include "sim/parse.hpp"
#include "sim/shard.hpp"
#include "tfloop/case.hpp"
#include "tfloop/options.hpp"

#include "tf/generate.hpp"
#include "tf/spec.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace tfgen::rt;

// The sensitivity report's command line; merged: `tfsim merge` of its shards.
int tfsim_main(int argc, char** argv, const ShardSet* merged);

namespace {

struct Args : SimRequest {
  std::string report;           // --report sensitivity
  ReportRequest rr;
  std::string shard;            // --shard I/N (docs/scale-out.md)
  std::set<std::string> given;  // the options on the command line
  bool has(const std::string& option) const { return given.count(option) > 0; }
};

// The one rule for options (issue 10): an option without effect in the given
// combination names the option it needs; contradictory options name both.
// Checks the command line alone, before anything is generated or compiled.
void check_needs(const Args& a) {
  auto needs = [&](const char* option, bool ok, const std::string& need) {
    if (a.has(option) && !ok) throw BadInput(fmt::format("{} needs {}", option, need));
  };
  const bool report = a.has("--report"), rk4 = a.integrator == "rk4";
  needs("--eps", report, "--report sensitivity");
  needs("--sensitivity-input", report, "--report sensitivity");
  needs("--shard", report, "--report sensitivity (the sweep over gains and plants that is sharded)");
  needs("--rtol", !rk4, "an adaptive --integrator (RK4 takes fixed steps of --dt)");
  needs("--atol", !rk4, "an adaptive --integrator (RK4 takes fixed steps of --dt)");
  needs("--seed", a.perturb.find(":random") != std::string::npos, "--perturb VAR=EPS:random (it seeds that noise)");
  for (const char* o : {"--n", "--rho", "--m", "--known", "--name"})
    if (a.has("--header") && a.has(o))
      throw BadInput(fmt::format("--header and {} contradict: the header fixes n, rho, the known coefficients and the name", o));
  if (a.has("--m") && a.has("--rho") && a.rho != a.n - a.m)
    throw BadInput(fmt::format("--rho {} and --m {} contradict (rho = n - m with --n {})", a.rho, a.m, a.n));
  if (a.trajectory_init && a.init.find("yr[") != std::string::npos)
    throw BadInput("--trajectory-init and --init yr[...] contradict: trajectory initialization sets yr(0), yr'(0), ...");
  if (report && !a.perturb.empty())
    throw BadInput("--report sensitivity analyses the unperturbed run; drop --perturb");
}

// Numbers and names on the command line alone.
void check_values(const Args& a) {
  if (!(a.t_end > 0) || !(a.dt > 0) || !(a.sample > 0) || !std::isfinite(a.t_end) || !std::isfinite(a.sample))
    throw BadInput("--t-end, --dt, --sample must be finite and > 0");
  if (!(a.rtol > 0) || !(a.atol > 0)) throw BadInput("--rtol and --atol must be > 0");
  if (a.integrator != "rk4" && a.integrator != "adaptive" && a.integrator != "rosenbrock" && a.integrator != "auto")
    throw BadInput("--integrator must be auto, adaptive, rosenbrock or rk4");
  if (a.max_steps < 0 || !(a.max_wall >= 0)) throw BadInput("--max-steps and --max-wall must be >= 0 (0: no limit)");
  // The step is the step: --sample is a whole number of steps of --dt.
  if (a.integrator == "rk4")
    if (const std::string e = rk4_sample_mismatch(a.sample, a.dt); !e.empty()) throw BadInput(e);
  if (!(a.bound > 0) || !std::isfinite(a.bound)) throw BadInput("--bound must be a finite number > 0");
  if (a.tail_from && (!(*a.tail_from >= 0) || !(*a.tail_from <= a.t_end)))
    throw BadInput("--tail-from must lie in [0, --t-end]");
  if (a.seed < 0) throw BadInput("--seed must be an integer >= 0");
  if (!(a.ref_xi > 0) || !std::isfinite(a.ref_xi) || !(a.ref_omega > 0) || !std::isfinite(a.ref_omega))
    throw BadInput("--ref-xi and --ref-omega must be finite and > 0 (the reference filter must be stable)");
  if (a.has("--report")) {
    if (a.report != "sensitivity") throw BadInput("--report: the only report is 'sensitivity'");
    if (!(a.rr.eps > 0) || !std::isfinite(a.rr.eps)) throw BadInput("--eps must be a finite number > 0");
  }
  const Perturbation p = parse_perturb(a.perturb, static_cast<std::uint64_t>(a.seed));
  if (p.random && a.integrator != "rk4")
    throw BadInput("--perturb ...:random draws fresh noise at every evaluation, which defeats the adaptive step "
                   "control: give --integrator rk4 (and a --dt)");
}

// The controller: generated in memory from --n/--rho/--m/--known/--name
// (written by write_controller once every check has passed), or --header.
struct Generation {
  std::optional<tfgen::Spec> spec;
  std::optional<tfgen::Generated> files;
};

ControllerSource controller_source(const Args& a, Generation& gen) {
  if (!a.header.empty()) {
    json man = read_manifest(a.header);
    check_header_manifest(a.header, man);  // a header beside another's manifest runs with the wrong slots
    return source_from_manifest(a.header, std::move(man));
  }
  if (a.n == 0 || (a.rho == 0 && a.m < 0)) throw BadInput("give --n and --rho or --m (or --header)");
  try {
    gen.spec = tfgen::make_spec(a.n, a.m >= 0 ? a.n - a.m : a.rho, a.known, tfgen::DesignKind::Ideal, a.name);
  } catch (const tfgen::SpecError& e) {
    throw BadInput(e.what());
  }
  tfgen::OutputOptions opt;
  opt.jacobian = true;  // the exact Jacobian: poles, sampling limits, Rosenbrock (docs/runtime.md)
  opt.jacobian_mode = tfgen::JacobianMode::Auto;  // by forward mode for a large eval: compiles in seconds
  gen.files = tfgen::generate(*gen.spec, opt);
  const std::string header = (fs::path(a.out) / "controller" / gen.files->header_file).string();
  return source_from_manifest(header, json::parse(gen.files->manifest));
}

// The size the runs will write (trajectory.csv, and the report's
// sensitivity.csv), refused above --max-output before anything is written.
void check_output(const Args& a, const Setup& su, const SweepPlan& plan) {
  const int n = su.src.n, rho = n - su.src.m, q = static_cast<int>(su.src.unknown.size());
  double columns = 4 + (3 * n + q + 1) + rho + 1 + rho;  // t, y, yr, u, the loop's states, z, V, yr[j]
  if (!a.report.empty()) columns += static_cast<double>(su.src.shape.in.size()) + 4;  // sensitivity.csv
  const double runs = static_cast<double>(su.plants.size() * su.gains.size()) / (plan.shard.given ? plan.shard.count : 1);
  const double rows = sample_rows(a.t_end, a.sample);
  check_output_size(runs * csv_bytes(rows, columns), a.max_output,
                    fmt::format("{:g} run(s) of {:.3g} rows of {:g} numbers", std::ceil(runs), rows, columns));
}

void write_controller(const Args& a, const Generation& gen) {
  if (!gen.files) return;
  const std::string dir = (fs::path(a.out) / "controller").string();
  fs::create_directories(dir);
  tfgen::write_atomically(dir, *gen.files);
}

std::optional<LoadResult> load(const Args& a, const Setup& su, const CompileOptions& co) {
  try {
    LoadResult loaded = load_controller(su.src.header, co);
    if (!a.quiet)
      std::printf("controller %s: %s (%s)\n", loaded.controller.name.c_str(), loaded.so_path.c_str(),
                  loaded.cache_hit ? "cached" : fmt::format("compiled in {:.2f} s", loaded.compile_seconds).c_str());
    return loaded;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tfsim: error: %s\n", e.what());
    return std::nullopt;
  }
}

// A run's directory, OUT/REL, from the shard that ran it (merge); REL empty:
// the files at the top of the shard's directory but its shard.json.
void copy_run(const fs::path& shard, const fs::path& out, const fs::path& rel) {
  if (!rel.empty()) {
    fs::create_directories((out / rel).parent_path());
    fs::copy(shard / rel, out / rel, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    return;
  }
  for (const auto& e : fs::directory_iterator(shard))
    if (e.is_regular_file() && e.path().filename() != "shard.json")
      fs::copy_file(e.path(), out / e.path().filename(), fs::copy_options::overwrite_existing);
}

int run(const Args& a, const SweepCommand& sweep, const SweepPlan& plan) {
  check_values(a);
  check_needs(a);
  Generation gen;
  const Setup su = prepare(a, controller_source(a, gen));
  const bool report = !a.report.empty();
  if (report) check_report(a.rr, su);
  check_output(a, su, plan);
  create_output_dir(a.out, "--out");
  write_controller(a, gen);
  CompileOptions co;
  co.cache_dir = a.cache;
  co.cxx = a.cxx;
  co.progress = !a.quiet;  // a line while the compiler runs, on a terminal only
  const std::optional<LoadResult> loaded = load(a, su, co);
  if (!loaded) return 1;
  std::unique_ptr<SensitivitySession> session;
  if (report) session = std::make_unique<SensitivitySession>(a, a.rr, su, report_spec(su.src, gen.spec), *loaded, co);
  // One run per (plant, κ): OUT/[plant_P/][kappa_K/] (a level only when it
  // has several entries). Item p * (number of gains) + g of a sharded sweep.
  int status = 0;
  json runs = json::array(), items = json::array();
  long long item = 0;
  for (std::size_t p = 0; p < su.plants.size(); ++p)
    for (const auto& [kappa, g] : su.gains) {
      fs::path rel;
      if (su.plants.size() > 1) rel /= fmt::format("plant_{}", p + 1);
      if (su.gains.size() > 1) rel /= fmt::format("kappa_{}", *kappa);
      const fs::path dir = rel.empty() ? fs::path(a.out) : fs::path(a.out) / rel;
      const long long k = item++;
      if (plan.merged) {  // the run's files and its part of the report, from its shard
        const MergedItem& m = plan.merged->at(k);
        copy_run(m.dir, a.out, rel);
        status = std::max(status, m.result["exit_status"].get<int>());
        runs.push_back(m.result["run"]);
        continue;
      }
      if (!plan.runs(k)) continue;
      CaseResult c = run_case(a, su, *loaded, su.plants[p], g, kappa, dir, session ? session->hooks() : HookFactory{});
      status = std::max(status, c.exit_status);
      if (!session) continue;
      if (!a.quiet) SensitivitySession::print_run(c.hook);
      c.hook["dir"] = rel.empty() ? "." : rel.string();
      if (su.plants.size() > 1) c.hook["plant_dir"] = fmt::format("plant_{}", p + 1);
      if (plan.shard.given) items.push_back({{"index", k}, {"result", {{"run", c.hook}, {"exit_status", c.exit_status}}}});
      runs.push_back(std::move(c.hook));
    }
  if (plan.shard.given) {
    write_shard(a.out, sweep, plan.shard, items);
    if (!a.quiet)
      std::printf("shard %d/%d: %zu runs, wrote %s/shard.json\n", plan.shard.index, plan.shard.count, items.size(),
                  a.out.c_str());
    return status;
  }
  if (session) session->write(std::move(runs));
  return status;
}

// `tfsim merge --out DIR SHARD_DIR...` (docs/scale-out.md): the shards'
// command, with merge's --out, writes the report from the shards' items.
int merge_main(int argc, char** argv) {
  CLI::App app{"tfsim merge: combine the shards of one sweep into the report the unsharded command writes "
               "(docs/scale-out.md)",
               "tfsim merge"};
  std::string out;
  std::vector<std::string> dirs;
  app.add_option("--out", out, "output directory: the --out the unsharded command would have had")->required();
  app.add_option("shards", dirs, "the --out directories of the N --shard runs")->required();
  if (const int rc = parse_command_line(app, argc, argv, "tfsim merge"); rc >= 0) return rc;
  ShardSet set;
  try {
    set = load_shards(dirs);
  } catch (const BadInput& e) {
    std::fprintf(stderr, "tfsim: error: %s\n", e.what());
    return 2;
  }
  std::vector<std::string> args = set.cmd.with_out(out);
  std::vector<char*> av;
  for (std::string& s : args) av.push_back(s.data());
  av.push_back(nullptr);
  const int ac = static_cast<int>(args.size());
  std::error_code ec;
  const bool had_out = fs::exists(out, ec);
  const int rc = set.cmd.kind == "building" ? building_main(ac, av.data(), &set)
                 : set.cmd.kind == "basin"  ? state_main(ac, av.data(), &set)
                                            : tfsim_main(ac, av.data(), &set);
  if (rc == 2 && !had_out) fs::remove_all(out, ec);  // a refused merge leaves no --out
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  // `tfsim building ...`: the base-isolated building of Chapter 4 (docs/building.md).
  if (argc > 1 && std::string(argv[1]) == "building") return tfgen::rt::building_main(argc - 1, argv + 1);
  // `tfsim state FILE ...`: the Part II closed loops (docs/convex.md).
  if (argc > 1 && std::string(argv[1]) == "state") return tfgen::rt::state_main(argc - 1, argv + 1);
  // `tfsim strict FILE ...`: the strict-feedback closed loop (docs/strict-feedback.md).
  if (argc > 1 && std::string(argv[1]) == "strict") return tfgen::rt::strict_main(argc - 1, argv + 1);
  // `tfsim merge --out DIR SHARD_DIR...`: the shards of a sweep (docs/scale-out.md).
  if (argc > 1 && std::string(argv[1]) == "merge") return merge_main(argc - 1, argv + 1);
  return tfsim_main(argc, argv, nullptr);
}

int tfsim_main(int argc, char** argv, const ShardSet* merged) {
  CLI::App app{"tfsim: simulate a tuning-functions adaptive controller in closed loop (docs/runtime.md).\n"
               "`tfsim building --help`: the base-isolated building of Chapter 4 (docs/building.md).\n"
               "`tfsim state --help`: the closed loops of Part II, convex synthesis (docs/convex.md).\n"
               "`tfsim strict --help`: the strict-feedback closed loop, adaptive backstepping (docs/strict-feedback.md).\n"
               "`tfsim merge --help`: the shards of a sweep (--shard I/N) into its report (docs/scale-out.md).",
               "tfsim"};
  Args a;
  app.add_option("--n", a.n, "plant order n (generates the controller)");
  app.add_option("--rho", a.rho, "relative degree rho; or give --m");
  app.add_option("--m", a.m, "degree of B(s), 0 <= m < n; rho = n - m (as in tfgen)");
  app.add_option("--known", a.known, "known coefficients, e.g. a0=0");
  app.add_option("--name", a.name, "controller name (default tf_n<n>_m<m>)");
  app.add_option("--header", a.header, "use this generated header (and its .json manifest) instead of generating");
  app.add_option("--plant", a.plants,
                 "true plant coefficients, e.g. b0=1,a2=1,a1=5 (all unknown ones); give it again for more plants "
                 "(one run each, OUT/plant_1, ...)")
      ->required()
      ->allow_extra_args(false);
  app.add_option("--gains", a.gains,
                 "kappa=K[,K2...] (c=d=gamma=K, Gamma=K I; several: one run each), then c=, d=, gamma=, Gamma=, "
                 "c[i]=, d[i]=, Gamma[i][j]=");
  app.add_option("--k", a.k, "filter gains k1,...,kn (default: K(s) = (s+4)^n)");
  app.add_option("--init", a.init,
                 "initial values by state name: x[i], eta[i], lambda[i], theta_hat[i], rho_hat, yr[j] (e.g. x[1]=0.1)");
  app.add_flag("--trajectory-init", a.trajectory_init, "set yr(0), yr'(0), ... so that z(0) = 0 ((2.112)-(2.114))");
  app.add_option("--reference", a.reference, "signal r filtered into y_r: step, step:A, sine:A,f, file:PATH (default step)");
  app.add_option("--ref-xi", a.ref_xi, "damping of the reference filter's factors (default 0.7)");
  app.add_option("--ref-omega", a.ref_omega, "natural frequency of the reference filter's factors (default 4.9)");
  app.add_option("--disturbance", a.disturbance, "output disturbance p(t): step:A, sine:A,f, file:PATH");
  app.add_option("--perturb", a.perturb,
                 "VAR=EPS[:const|:random]: add EPS (or fresh noise in [-EPS, EPS], rk4 only) to one input of the law");
  app.add_option("--seed", a.seed, "seed of the random perturbation (default 1)");
  app.add_option("--integrator", a.integrator,
                 "auto (default: Dormand-Prince 5(4), Rosenbrock 4(3) once the loop is stiff), adaptive, rosenbrock "
                 "(with the exact Jacobian) or rk4 (fixed step)");
  app.add_option("--max-steps", a.max_steps, "stop a run after this many steps, with a diagnosis (default 5e6; 0: none)");
  app.add_option("--max-wall", a.max_wall, "stop a run after this many seconds of wall time (default 60; 0: none)");
  std::string max_output;
  auto* max_out = app.add_option("--max-output", max_output,
                                 "refuse a command whose output is estimated above this many bytes (k, M, G suffixes; "
                                 "default 2G; 0: no limit)");
  app.add_option("--dt", a.dt, "RK4 step (--sample must be a whole number of it); first step of the adaptive method (default 1e-3)");
  app.add_option("--rtol", a.rtol, "adaptive: relative tolerance (default 1e-9)");
  app.add_option("--atol", a.atol, "adaptive: absolute tolerance (default 1e-12)");
  app.add_option("--t-end", a.t_end, "simulated time in s, honoured exactly (default 20)");
  app.add_option("--sample", a.sample, "output interval in s (default 0.01)");
  app.add_option("--bound", a.bound, "stop when |u| or a state exceeds this (default 1e6)");
  double tail_from = 0;
  auto* tail = app.add_option("--tail-from", tail_from, "also report |y - yr|inf over t >= this (default 0.75 t_end)");
  app.add_flag("--allow-nonminimum-phase", a.allow_nmp, "run even if B(s) is not Hurwitz (warns)");
  app.add_flag("--no-plots", a.no_plots, "skip the PNG figures");
  app.add_flag("--quiet", a.quiet, "print nothing on success");
  app.add_option("--report", a.report, "sensitivity: also write the Chapter 5 sensitivity report (docs/sensitivity.md)");
  app.add_option("--eps", a.rr.eps, "report: the perturbation epsilon of Dx (default 1e-7)");
  app.add_option("--sensitivity-input", a.rr.input, "report: the input x of the symbolic analysis (default eta[1])");
  app.add_option("--shard", a.shard, "report: I/N, run the I-th of N slices of the runs into OUT/shard.json; then "
                                     "`tfsim merge` (docs/scale-out.md)");
  app.add_option("--out", a.out, "output directory")->required();
  app.add_option("--cache", a.cache, "compile cache (default $TFGEN_CACHE_DIR, $XDG_CACHE_HOME/tfgen or ~/.cache/tfgen)");
  app.add_option("--cxx", a.cxx, "C++ compiler (default $TFGEN_CXX, $CXX, clang++ when installed, else c++)");
  if (const int rc = parse_command_line(app, argc, argv, "tfsim"); rc >= 0) return rc;
  if (tail->count() > 0) a.tail_from = tail_from;
  try {
    if (max_out->count() > 0) a.max_output = parse_output_limit(max_output);
  } catch (const BadInput& e) {
    std::fprintf(stderr, "tfsim: error: %s\n", e.what());
    return 2;
  }
  for (const CLI::Option* o : app.get_options())
    if (o->count() > 0) a.given.insert(o->get_name());
  a.rr.command = command_line("tfsim", argc, argv);
  try {
    SweepPlan plan;
    plan.merged = merged;
    if (a.has("--shard")) plan.shard = parse_shard(a.shard);
    return run(a, sweep_command("sensitivity", argc, argv), plan);
  } catch (const BadInput& e) {
    std::fprintf(stderr, "tfsim: error: %s\n", e.what());
    return 2;
  } catch (const fs::filesystem_error& e) {
    std::fprintf(stderr, "tfsim: error: %s\n", io_message(e).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tfsim: error: %s\n", e.what());
    return 1;
  }
}

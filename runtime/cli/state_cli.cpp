// tfsim state: options, their rules, the plant generated from the problem
// file (codegen/convex/plant), both evals compiled through the cache, and
// the calls into runtime/state.
#include "cli/state_cli.hpp"

#include "cli/parse_cli.hpp"
#include "cli/roa_file.hpp"

#include "convex/plant.hpp"
#include "convex/problem.hpp"
#include "emit/numbers.hpp"
#include "emit/write.hpp"
#include "sim/compile.hpp"
#include "sim/csv_writer.hpp"
#include "sim/files.hpp"
#include "sim/manifest.hpp"
#include "sim/output_limit.hpp"
#include "sim/parse.hpp"
#include "sim/progress.hpp"
#include "state/study.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

namespace tfgen::rt {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using state::RunSettings;
using state::Study;

struct Args {
  std::string problem, controller, out, integrator = "adaptive", portrait, basin, cache, cxx, shard, roa;
  std::vector<std::string> x0, param;
  double t_end = 0, dt = 1e-3, rtol = 1e-9, atol = 1e-12, sample = 0.01, bound = 1e6, tol = 1e-3, max_wall = 60;
  int per_side = 8, threads = 0;
  long long samples = 1000;
  std::uint64_t seed = 1;
  double max_output = kDefaultMaxOutput;
  bool no_plots = false, quiet = false, linearised = false;
};

// Numbers on the command line alone (before the problem file is read).
void check_values(const Args& a) {
  if (!(a.t_end >= 0) || !std::isfinite(a.t_end)) throw BadInput("--t-end must be a finite number > 0");
  if (!(a.dt > 0) || !std::isfinite(a.dt) || !(a.sample > 0) || !std::isfinite(a.sample))
    throw BadInput("--dt and --sample must be finite and > 0");
  if (!(a.rtol > 0) || !(a.atol > 0)) throw BadInput("--rtol and --atol must be > 0");
  if (!(a.bound > 0) || !std::isfinite(a.bound)) throw BadInput("--bound must be a finite number > 0");
  if (!(a.max_wall >= 0)) throw BadInput("--max-wall must be >= 0 (0: no limit)");
  if (!(a.tol > 0) || !(a.tol < a.bound)) throw BadInput("--tol must be > 0 and below --bound");
  // The step is the step: --sample is a whole number of RK4 steps of --dt (as in tfsim).
  if (a.integrator == "rk4")
    if (const std::string e = rk4_sample_mismatch(a.sample, a.dt); !e.empty()) throw BadInput(e);
}

// Every initial state lies within --bound: a run from outside it would stop
// at its first sample.
void check_initial_states(const std::vector<std::vector<double>>& x0s, double bound) {
  for (const auto& x : x0s)
    if (const double nx = state::norm(x.data(), static_cast<int>(x.size())); !(nx <= bound))
      throw BadInput(fmt::format("--x0 {}: |x(0)| = {:.6g} is beyond --bound {:g} (the run would stop at t = 0)",
                                 fmt::join(x, ","), nx, bound));
}

// The size the trajectories and the portraits will write, refused above
// --max-output before anything is written (the basin writes a row per sample).
void check_output(const Args& a, const convex::Problem& pr, std::size_t x0s, std::size_t ps, double t_end) {
  const double rows = sample_rows(t_end, a.sample);
  const double columns = 1 + pr.n() + pr.inputs.size() + 2;  // t, x, u, the certificate columns
  double bytes = 0;
  if (!a.portrait.empty() || a.basin.empty()) bytes += static_cast<double>(x0s * ps) * csv_bytes(rows, columns);
  if (!a.portrait.empty()) bytes += static_cast<double>(4 * a.per_side * ps) * csv_bytes(rows, 2);
  check_output_size(bytes, a.max_output, fmt::format("{} trajectories of {:.3g} rows", x0s * ps, rows));
}

// "NAME=LO:HI,..." over the states: (index, lo, hi) in the order given.
std::vector<std::tuple<int, double, double>> ranges(const std::string& text, const std::vector<std::string>& states,
                                                    const std::string& what) {
  std::vector<std::tuple<int, double, double>> out;
  for (const std::string& item : split(text, ',')) {
    const auto [name, range] = key_value(item, what);
    const auto lohi = split(range, ':');
    if (lohi.size() != 2) throw BadInput(fmt::format("{}: '{}' is not NAME=LO:HI", what, item));
    const auto it = std::find(states.begin(), states.end(), name);
    if (it == states.end()) throw BadInput(fmt::format("{}: no state '{}' ({})", what, name, fmt::join(states, ", ")));
    const double lo = parse_number(lohi[0], what), hi = parse_number(lohi[1], what);
    if (!(lo < hi)) throw BadInput(fmt::format("{}: '{}' is empty (LO must be below HI)", what, item));
    out.emplace_back(static_cast<int>(it - states.begin()), lo, hi);
  }
  return out;
}

// The controller's LMI design (its manifest's "design" object, tfgen lmi):
// the input bound, its x0, and whether it was designed over the box's vertices.
state::LmiDesign lmi_design(const json& man) {
  state::LmiDesign d;
  const json design = man.is_object() ? man.value("design", json::object()) : json::object();
  d.umax = design.value("umax", 0.0);
  d.robust = design.value("robust", false);
  if (design.contains("x0") && design["x0"].is_array()) d.x0 = design["x0"].get<std::vector<double>>();
  return d;
}

std::vector<std::vector<double>> initial_states(const Args& a, const convex::Problem& pr, const state::LmiDesign& design) {
  std::vector<std::vector<double>> x0;
  for (const std::string& group : a.x0)
    for (const std::string& one : split(group, ';')) {
      std::vector<double> x;
      for (const std::string& v : split(one, ',')) x.push_back(parse_number(v, "--x0"));
      if (x.size() != pr.n())
        throw BadInput(fmt::format("--x0 '{}': {} values for {} states ({})", one, x.size(), pr.n(), fmt::join(pr.states, ", ")));
      x0.push_back(x);
    }
  if (!a.x0.empty()) return x0;
  if (pr.raw.contains("simulate")) {
    for (const auto& x : pr.raw.at("simulate").value("x0", json::array())) x0.push_back(x.get<std::vector<double>>());
    return x0;
  }
  // else the x0 of an input-bounded LMI design (tfgen lmi --umax U --x0 X)
  if (design.x0.size() == pr.n()) x0.push_back(design.x0);
  return x0;
}

// One list of values per parameter (--param, else the box's lower end, centre and upper end;
// for a --robust LMI design without --param its ends: the vertices of the box);
// the runs take every combination. Values outside the box are run, with a warning.
std::vector<std::vector<double>> parameter_values(const Args& a, const convex::Problem& pr, Study& st) {
  std::vector<std::vector<double>> lists(pr.q());
  st.design.at_vertices = st.design.robust && a.param.empty() && pr.q() > 0 && !a.linearised;
  if (st.design.robust && a.linearised)
    st.warnings.push_back("--linearised: A, B at the centre of the box; the robust design's vertices are not simulated");
  for (std::size_t k = 0; k < pr.q() && st.design.at_vertices; ++k)
    lists[k] = {cln::double_approx(pr.parameters[k].lo), cln::double_approx(pr.parameters[k].hi)};
  for (std::size_t k = 0; k < pr.q() && !st.design.at_vertices; ++k) {
    const double lo = cln::double_approx(pr.parameters[k].lo), hi = cln::double_approx(pr.parameters[k].hi);
    lists[k] = {lo, (lo + hi) / 2, hi};
  }
  for (const std::string& item : a.param) {
    const auto [name, values] = key_value(item, "--param");
    std::size_t k = 0;
    while (k < pr.q() && pr.parameters[k].name != name) ++k;
    if (k == pr.q()) throw BadInput(fmt::format("--param: problem {} has no parameter '{}'", pr.name, name));
    lists[k].clear();
    for (const std::string& v : split(values, ',')) {
      const double x = parse_number(v, "--param " + name);
      const double lo = cln::double_approx(pr.parameters[k].lo), hi = cln::double_approx(pr.parameters[k].hi);
      if (x < lo || x > hi)
        st.warnings.push_back(fmt::format("{} = {} is outside [{}, {}]: no certificate covers it", name, v, lo, hi));
      lists[k].push_back(x);
    }
  }
  std::vector<std::vector<double>> combos{{}};
  for (const auto& l : lists) {
    std::vector<std::vector<double>> next;
    for (const auto& c : combos)
      for (double v : l) next.push_back(c), next.back().push_back(v);
    combos = next;
  }
  return combos;
}

state::Problem runtime_problem(const convex::Problem& pr) {
  state::Problem p{pr.name, pr.states, pr.inputs, {}};
  for (const auto& q : pr.parameters)
    p.parameters.push_back({q.name, cln::double_approx(q.lo), cln::double_approx(q.hi)});
  return p;
}

RunSettings run_settings(const Args& a, const convex::Problem& pr) {
  RunSettings rs;
  rs.integ.method = a.integrator == "rk4" ? Method::RK4 : Method::Adaptive;
  rs.integ.t_end = a.t_end > 0 ? a.t_end : pr.raw.contains("simulate") ? pr.raw["simulate"].value("t_end", 20.0) : 20.0;
  rs.integ.dt = a.dt, rs.integ.rtol = a.rtol, rs.integ.atol = a.atol, rs.integ.sample = a.sample;
  rs.integ.max_wall = a.max_wall;
  rs.bound = a.bound, rs.tol = a.tol;
  return rs;
}

nlohmann::ordered_json settings_json(const Args& a, const RunSettings& rs, int threads) {
  nlohmann::ordered_json j;
  j["integrator"] = method_name(rs.integ.method);
  j["t_end"] = rs.integ.t_end, j["sample"] = rs.integ.sample;
  if (rs.integ.method == Method::RK4) j["dt"] = rs.integ.dt;
  else j["rtol"] = rs.integ.rtol, j["atol"] = rs.integ.atol;
  j["bound"] = rs.bound, j["tol"] = rs.tol;
  if (!a.portrait.empty()) j["portrait"] = a.portrait, j["portrait_points_per_side"] = a.per_side;
  if (!a.basin.empty()) j["basin"] = a.basin, j["samples"] = a.samples, j["seed"] = a.seed;
  (void)threads;  // the results do not depend on it; it is not part of the report
  return j;
}

// The plant generated from the problem file and the controller, both compiled through the cache.
state::System load_system(const Args& a, const convex::Problem& pr, const json& man, const fs::path& out,
                          std::string& controller) {
  convex::PlantCode pc;
  try {
    pc = convex::plant_code(pr, man);
  } catch (const InputError& e) {
    throw BadInput(e.what());
  }
  write_atomically((out / "plant").string(), {{pc.name + ".hpp", pc.header}});
  CompileOptions co;
  co.cache_dir = a.cache, co.cxx = a.cxx, co.progress = !a.quiet;
  Controller plant = load_controller((out / "plant" / (pc.name + ".hpp")).string(), co).controller;
  std::optional<Controller> ctl;
  controller = "none (the system has no inputs)";
  if (!a.controller.empty()) {
    ctl = load_controller(a.controller, co).controller;
    const json cert = man.value("certificate", json::object());
    controller = fmt::format("{} ({}, certificate {}) from {}", ctl->name, man.value("kind", std::string("?")),
                             cert.value("certified", std::string("none")), a.controller);
  }
  return state::System(runtime_problem(pr), plant, ctl);
}

std::string csv_header(const state::System& sys) {
  std::vector<std::string> c{"t"};
  c.insert(c.end(), sys.problem().states.begin(), sys.problem().states.end());
  c.insert(c.end(), sys.problem().inputs.begin(), sys.problem().inputs.end());
  c.insert(c.end(), sys.certificate().begin(), sys.certificate().end());
  return fmt::format("{}", fmt::join(c, ","));
}

void trajectories(Study& st, const std::vector<std::vector<double>>& x0s, const std::vector<std::vector<double>>& ps,
                  const RunSettings& rs, const fs::path& out, bool quiet) {
  const state::System& sys = *st.system;
  const int n = sys.n(), m = sys.m(), c = static_cast<int>(sys.certificate().size());
  for (const auto& p : ps)
    for (const auto& x0 : x0s) {
      state::TrajectoryRun r{fmt::format("run_{:02}", st.runs.size() + 1), x0, p, {}};
      fs::create_directories(out / r.id);
      Progress progress(!quiet && progress_terminal(), (out / r.id).string(), rs.integ.t_end);
      RunSettings s = rs;
      s.integ.progress = [&](double t, long long steps, double h) { progress(t, steps, h); };
      CsvWriter csv((out / r.id / "trajectory.csv").string(), split(csv_header(sys), ','));
      r.stats = state::run(sys, x0, p, s, [&](double t, const double* x, const double* u, const double* cert) {
        csv.add(t), csv.add(x, static_cast<std::size_t>(n)), csv.add(u, static_cast<std::size_t>(m));
        csv.add(cert, static_cast<std::size_t>(c));
        csv.end_row();
      });
      st.runs.push_back(r);
    }
}

void portraits(Study& st, const std::vector<std::vector<double>>& ps, const RunSettings& rs, int per_side) {
  const state::System& sys = *st.system;
  const int i = st.plane.i, j = st.plane.j;
  for (const auto& p : ps) {
    state::PortraitRun pr{p, fmt::format("{},{}\n", sys.problem().states[i], sys.problem().states[j]), {}, {}, {}};
    pr.starts = state::boundary_points(st.plane, per_side);
    RunSettings s = rs;
    s.stop_when_converged = true;
    for (const auto& x0 : pr.starts) {
      pr.stats.push_back(state::run(sys, x0, p, s, [&](double, const double* x, const double*, const double*) {
        pr.data += fmt::format("{},{}\n", x[i], x[j]);
      }));
      pr.data += "\n";  // gnuplot: the next trajectory
    }
    pr.equilibria = state::equilibria(sys, p, st.plane);
    st.portraits.push_back(std::move(pr));
  }
}

// A basin sample in a shard file (sim/shard.hpp): its initial state and
// every number of its run, exactly (JSON doubles round-trip; NaN as null).
json sample_json(const state::BasinSample& s) {
  const state::RunStats& r = s.stats;
  return {{"x0", s.x0},
          {"outcome", static_cast<int>(r.outcome)},
          {"stats", {num_or_null(r.t_stop), num_or_null(r.final_norm), num_or_null(r.t_converge), num_or_null(r.t_settle),
                     num_or_null(r.max_u), num_or_null(r.min_G), num_or_null(r.max_Vdot)}},
          {"steps", r.steps}};
}

state::BasinSample sample_of(const json& j) {
  state::BasinSample s;
  s.x0 = j["x0"].get<std::vector<double>>();
  state::RunStats& r = s.stats;
  r.outcome = static_cast<state::Outcome>(j["outcome"].get<int>());
  double* v[] = {&r.t_stop, &r.final_norm, &r.t_converge, &r.t_settle, &r.max_u, &r.min_G, &r.max_Vdot};
  for (std::size_t i = 0; i < 7; ++i) *v[i] = num_or_nan(j["stats"][i]);
  r.steps = j["steps"];
  return s;
}

// The basin of parameter value k: run (all samples, or a shard's), or from
// the shards. Item index of sample s: k * samples + s (docs/scale-out.md).
state::BasinResult basin_of(const Study& st, std::size_t k, const std::vector<double>& p, const RunSettings& rs,
                            int threads, Progress& progress, const SweepPlan& plan, json& items) {
  const long long first = static_cast<long long>(k) * st.samples;
  state::BasinResult r;
  if (plan.merged) {
    for (long long s = 0; s < st.samples; ++s) r.samples.push_back(sample_of(plan.merged->at(first + s).result));
    state::summarise(r);
    return r;
  }
  std::vector<long long> only;
  for (long long s = 0; s < st.samples; ++s)
    if (plan.runs(first + s)) only.push_back(s);
  auto done = [&](long long d) { progress.items(d, static_cast<long long>(only.size()), "trajectories"); };
  r = state::basin(*st.system, p, st.box, st.samples, st.seed, rs, threads, done, plan.shard.given ? &only : nullptr);
  if (plan.shard.given)
    for (long long s : only) items.push_back({{"index", first + s}, {"result", sample_json(r.samples[static_cast<std::size_t>(s)])}});
  return r;
}

void basins(Study& st, const std::vector<std::vector<double>>& ps, const RunSettings& rs, int threads, bool quiet,
            const SweepPlan& plan, json& items) {
  const state::System& sys = *st.system;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    Progress progress(!quiet && progress_terminal(), fmt::format("basin {} of {}", k + 1, ps.size()), rs.integ.t_end);
    state::BasinRun b{ps[k], {}, basin_of(st, k, ps[k], rs, threads, progress, plan, items), {}};
    if (plan.shard.given) continue;  // a shard writes shard.json only
    b.data = "sample,outcome";
    for (const auto& x : sys.problem().states) b.data += "," + x;
    b.data += ",t_converge,final_norm\n";
    for (std::size_t s = 0; s < b.result.samples.size(); ++s) {
      const auto& smp = b.result.samples[s];
      b.data += fmt::format("{},{},{},{},{}\n", s, static_cast<int>(smp.stats.outcome), fmt::join(smp.x0, ","),
                            std::isnan(smp.stats.t_converge) ? -1.0 : smp.stats.t_converge, smp.stats.final_norm);
    }
    st.basins.push_back(std::move(b));
  }
}

// summary.json, report.md, the data of the figures, then the figures.
void write_study(const Study& st, const fs::path& out, bool no_plots) {
  std::vector<std::pair<std::string, std::string>> files;
  for (std::size_t k = 0; k < st.portraits.size(); ++k) {
    files.emplace_back(fmt::format("portrait_{:02}.csv", k + 1), st.portraits[k].data);
    std::string eq = st.system->problem().states[st.plane.i] + "," + st.system->problem().states[st.plane.j] + "\n";
    for (const auto& e : st.portraits[k].equilibria) eq += fmt::format("{},{}\n", e.x[st.plane.i], e.x[st.plane.j]);
    files.emplace_back(fmt::format("equilibria_{:02}.csv", k + 1), eq);
  }
  for (std::size_t k = 0; k < st.basins.size(); ++k) files.emplace_back(fmt::format("basin_{:02}.csv", k + 1), st.basins[k].data);
  if (st.roa) {  // the curves {V = gamma} of the figures
    for (std::size_t k = 0; k < st.portraits.size(); ++k)
      files.emplace_back(fmt::format("roa_portrait_{:02}.csv", k + 1), state::roa_portrait_curve(st, k));
    for (std::size_t k = 0; k < st.basins.size(); ++k)
      if (st.box.index.size() >= 2) files.emplace_back(fmt::format("roa_basin_{:02}.csv", k + 1), state::roa_basin_curve(st, k));
  }
  auto flush = [&] {
    std::vector<OutputFile> of;
    for (const auto& [name, text] : files) of.push_back({name, text});
    write_atomically(out.string(), of);
    files.clear();
  };
  flush();  // the figures read these
  std::vector<std::string> figs;
  std::string why_not = "--no-plots";
  if (!no_plots) figs = state::figures(st, out.string(), why_not);
  Study annotated = st;
  if (!why_not.empty() && !no_plots) annotated.warnings.push_back("no figures: " + why_not);
  files.emplace_back("summary.json", state::summary(annotated).dump(2) + "\n");
  files.emplace_back("report.md", state::report_markdown(annotated, figs));
  flush();
}

// --roa: every run and basin sample that starts inside the certified set must
// converge (spec region-of-attraction.md section 5); 1 when one did not.
int roa_verdict(const Study& st, bool quiet) {
  const long long failed = state::roa_failures(st);
  if (failed > 0) {
    std::string first;
    for (const auto& b : st.basins)
      if (first.empty() && !b.roa.failed.empty()) {
        const auto& smp = b.result.samples[static_cast<std::size_t>(b.roa.failed.front())];
        first = fmt::format(" (first: sample {} at x0 = ({}), {})", b.roa.failed.front(), fmt::join(smp.x0, ", "),
                            state::outcome_name(smp.stats.outcome));
      }
    std::fprintf(stderr, "tfsim state: --roa: %lld trajectories that start inside {V < %s} did not converge%s: a failure "
                 "of the certificate or of the simulation\n", failed, st.roa->gamma_text.c_str(), first.c_str());
    return 1;
  }
  if (!quiet)
    for (const auto& b : st.basins) {
      if (b.roa.inside == 0) {
        std::printf("roa: no sample inside {V < %s}: the basin says nothing of the certificate\n", st.roa->gamma_text.c_str());
        continue;
      }
      const double cov = b.roa.coverage();
      std::printf("roa: %lld of %zu samples inside {V < %s}, all converged; coverage %s of the converged samples\n",
                  b.roa.inside, b.result.samples.size(), st.roa->gamma_text.c_str(),
                  std::isnan(cov) ? "-" : fmt::format("{:.2f} %", 100 * cov).c_str());
    }
  return 0;
}

int run(const Args& a, const std::string& command, const SweepCommand& sweep, const SweepPlan& plan) {
  convex::Problem pr;
  try {
    pr = convex::read_problem(a.problem);
    if (a.linearised) pr = convex::linearised(pr);
  } catch (const InputError& e) {
    throw BadInput(e.what());
  }
  const fs::path out = a.out;
  Study st;
  st.command = command, st.problem_file = a.problem;
  if (!a.roa.empty()) st.roa = read_roa(a.roa, pr);
  json man;  // the controller's manifest, checked against its header
  if (!a.controller.empty()) {
    man = read_manifest(a.controller);
    check_header_manifest(a.controller, man, "--controller");
  }
  st.design = lmi_design(man);
  const auto x0s = initial_states(a, pr, st.design);
  const auto ps = parameter_values(a, pr, st);
  if (x0s.empty() && a.portrait.empty() && a.basin.empty())
    throw BadInput("give --x0, --portrait or --basin (the problem file has no simulate.x0)");
  st.plane.base = st.box.base = a.x0.empty() ? std::vector<double>(pr.n(), 0.0) : x0s.front();
  if (!a.portrait.empty()) {
    const auto r = ranges(a.portrait, pr.states, "--portrait");
    if (r.size() != 2) throw BadInput("--portrait: give the ranges of exactly two states, e.g. x1=-6:6,x2=-6:6");
    std::tie(st.plane.i, st.plane.lo_i, st.plane.hi_i) = r[0];
    std::tie(st.plane.j, st.plane.lo_j, st.plane.hi_j) = r[1];
    st.has_plane_box = true;
  }
  if (!a.basin.empty()) {
    for (const auto& [i, lo, hi] : ranges(a.basin, pr.states, "--basin"))
      st.box.index.push_back(i), st.box.lo.push_back(lo), st.box.hi.push_back(hi);
    if (a.samples < 1) throw BadInput("--samples must be at least 1");
  }
  st.samples = a.samples, st.seed = a.seed;
  const RunSettings rs = run_settings(a, pr);
  if (!a.portrait.empty() || a.basin.empty()) check_initial_states(x0s, rs.bound);
  check_output(a, pr, x0s.size(), ps.size(), rs.integ.t_end);
  for (const auto& w : st.warnings) std::fprintf(stderr, "tfsim state: warning: %s\n", w.c_str());

  check_output_dir(out, "--out");
  std::string controller;  // load_system writes OUT/plant, once the controller is known to fit
  state::System sys = load_system(a, pr, man, out, controller);
  st.system = &sys, st.controller = controller;
  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  st.settings = settings_json(a, rs, threads);
  fs::create_directories(out);
  if (!a.portrait.empty() || a.basin.empty()) trajectories(st, x0s, ps, rs, out, a.quiet);
  if (!a.portrait.empty()) portraits(st, ps, rs, a.per_side);
  json items = json::array();
  if (!a.basin.empty()) basins(st, ps, rs, threads, a.quiet, plan, items);
  if (st.roa)
    for (auto& b : st.basins) b.roa = state::roa_count(*st.roa, b.result, b.p);
  if (plan.shard.given) {
    write_shard(out.string(), sweep, plan.shard, items);
    if (!a.quiet)
      std::printf("shard %d/%d: %zu samples, wrote %s/shard.json\n", plan.shard.index, plan.shard.count, items.size(),
                  out.c_str());
    return 0;
  }
  write_study(st, out, a.no_plots);
  int status = 0;
  for (const auto& r : st.runs)
    if (r.stats.stopped) {
      std::fprintf(stderr, "tfsim state: %s stopped by --max-wall at t = %.6g s (output so far kept in %s)\n",
                   r.id.c_str(), r.stats.t_stop, (out / r.id).c_str());
      status = 1;
    }
  if (!a.quiet) {
    for (const auto& r : st.runs)
      if (r.stats.outcome == state::Outcome::Diverged)
        std::printf("%s: diverged at t = %.4g s\n", r.id.c_str(), r.stats.t_stop);
      else
        std::printf("%s: %s, final |x| = %.3g, max |u| = %.3g\n", r.id.c_str(), state::outcome_name(r.stats.outcome),
                    r.stats.final_norm, r.stats.max_u);
    if (st.design.umax > 0 && !st.runs.empty())
      std::printf("umax: max |u| over the runs = %.4g against the design's umax %.4g: %s\n", state::max_u_over_runs(st),
                  st.design.umax, state::max_u_over_runs(st) <= st.design.umax ? "within" : "exceeded");
    if (st.design.at_vertices)
      std::printf("robust: %zu runs at the vertices of the box (family.png)\n", st.runs.size());
    for (const auto& b : st.basins)
      std::printf("basin: %lld of %zu converged, %lld diverged, %lld slow\n", b.result.converged,
                  b.result.samples.size(), b.result.diverged, b.result.slow);
    std::printf("wrote %s/summary.json and %s/report.md\n", out.c_str(), out.c_str());
  }
  if (st.roa && roa_verdict(st, a.quiet) != 0) status = 1;
  return status;
}

}  // namespace

int state_main(int argc, char** argv, const ShardSet* merged) {
  CLI::App app{"tfsim state: simulate a Part II closed loop x' = f + g u(x) (docs/convex.md)", "tfsim state"};
  Args a;
  app.add_option("problem", a.problem, "the problem file (examples/convex/*.json)")->required();
  app.add_option("--controller", a.controller, "the synthesised controller NAME.hpp (tfgen lmi|sos), its NAME.json beside it");
  app.add_option("--x0", a.x0, "initial state(s): 1,0 or 1,0;5,-5 (default: the file's simulate.x0)");
  app.add_option("--param", a.param, "NAME=V1,V2,...: one run per value (default: the box's ends and centre)");
  app.add_option("--t-end", a.t_end, "simulated time in s (default: the file's simulate.t_end, else 20)");
  app.add_option("--integrator", a.integrator, "adaptive (default, Dormand-Prince 5(4)) or rk4")
      ->check(CLI::IsMember({"adaptive", "rk4"}));
  app.add_option("--dt", a.dt, "RK4 step; first step of the adaptive method (default 1e-3)");
  app.add_option("--rtol", a.rtol, "adaptive: relative tolerance (default 1e-9)");
  app.add_option("--atol", a.atol, "adaptive: absolute tolerance (default 1e-12)");
  app.add_option("--sample", a.sample, "output interval in s (default 0.01)");
  app.add_option("--bound", a.bound, "|x| above this: diverged (default 1e6)");
  app.add_option("--max-wall", a.max_wall, "stop a run after this many seconds of wall time (default 60; 0: none)");
  app.add_option("--tol", a.tol, "|x| below this: converged (default 1e-3)");
  auto* portrait = app.add_option("--portrait", a.portrait, "X=LO:HI,Y=LO:HI: trajectories from the boundary of this box, and the equilibria");
  app.add_option("--portrait-points", a.per_side, "initial states per side of the portrait's box (default 8)")->needs(portrait);
  auto* basin = app.add_option("--basin", a.basin, "X=LO:HI,...: Monte Carlo over initial states in this box (other states: --x0 or 0)");
  app.add_option("--samples", a.samples, "basin: initial states per parameter value (default 1000)")->needs(basin);
  app.add_option("--seed", a.seed, "basin: seed of the draws (default 1)")->needs(basin);
  app.add_option("--threads", a.threads, "basin: threads (default: every core)")->needs(basin);
  auto* shard = app.add_option("--shard", a.shard, "basin: I/N, run the I-th of N slices of the samples into OUT/shard.json; then "
                                     "`tfsim merge` (docs/scale-out.md)");
  std::string max_output;
  auto* max_out = app.add_option("--max-output", max_output,
                                 "refuse a run whose output is estimated above this many bytes (k, M, G suffixes; "
                                 "default 2G; 0: no limit)");
  app.add_option("--roa", a.roa, "a certificate NAME.roa.json (tfgen roa): draw {V = gamma}, count the samples "
                 "inside it; exit 1 when one of them does not converge");
  app.add_flag("--linearised", a.linearised, "simulate the linearisation x' = Ax + Bu at 0 instead (Figure 6.2)");
  app.add_flag("--no-plots", a.no_plots, "skip the PNG figures");
  app.add_flag("--quiet", a.quiet, "print nothing on success");
  app.add_option("--out", a.out, "output directory")->required();
  app.add_option("--cache", a.cache, "compile cache (default $TFGEN_CACHE_DIR, $XDG_CACHE_HOME/tfgen or ~/.cache/tfgen)");
  app.add_option("--cxx", a.cxx, "C++ compiler (default $TFGEN_CXX, $CXX, clang++ when installed, else c++)");
  if (const int rc = parse_command_line(app, argc, argv, "tfsim state"); rc >= 0) return rc;
  try {
    for (const char* o : {"--rtol", "--atol"})  // the one rule for options (cli/option_rules.hpp)
      tfgen::cli::needs(app, o, a.integrator == "adaptive", "--integrator adaptive");
    if (max_out->count() > 0) a.max_output = parse_output_limit(max_output);
    check_values(a);
    SweepPlan plan;
    plan.merged = merged;
    if (shard->count() > 0) {
      plan.shard = parse_shard(a.shard);
      if (a.basin.empty()) throw BadInput("--shard needs --basin (the basin Monte Carlo is the sweep that is sharded)");
      if (!a.portrait.empty()) throw BadInput("--shard and --portrait contradict: only the basin is sharded; run the portrait alone");
    }
    return run(a, command_line("tfsim state", argc, argv), sweep_command("basin", argc, argv), plan);
  } catch (const BadInput& e) {
    std::fprintf(stderr, "tfsim state: error: %s\n", e.what());
    return 2;
  } catch (const fs::filesystem_error& e) {
    std::fprintf(stderr, "tfsim state: error: %s\n", io_message(e).c_str());
    return 1;
  } catch (const tfgen::cli::OptionError& e) {
    std::fprintf(stderr, "tfsim state: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tfsim state: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace tfgen::rt

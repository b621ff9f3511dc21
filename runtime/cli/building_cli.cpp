// tfbuild / tfsim building: the sweep of thesis Section 4.5 (building_cli.hpp,
// docs/building.md): options, their rules, and the calls into building/.
// The robust n = 4, m = 2 law is linked at build time
// (building/linked_controller.hpp); --header loads another generated header
// at run time instead.
#include "cli/building_cli.hpp"

#include "building/linked_controller.hpp"

#include "building/building_sweep.hpp"
#include "sim/compile.hpp"
#include "sim/files.hpp"
#include "sim/manifest.hpp"
#include "sim/output_limit.hpp"
#include "sim/parse.hpp"
#include "sim/progress.hpp"
#include "sim/shard.hpp"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace tfgen::rt {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// --header must be the robust n = 4, m = 2 design: checked on its manifest,
// before the header is compiled.
void check_header_design(const std::string& header) {
  nlohmann::json man;
  try {
    man = read_manifest(header);
    check_header_manifest(header, man);
  } catch (const BadInput& e) {
    throw Usage(e.what());
  }
  if (man.value("design", std::string("ideal")) != "robust" || man.value("n", 0) != 4 || man.value("m", -1) != 2)
    throw Usage("--header " + header + " is not a robust n = 4, m = 2 controller (tfgen --n 4 --rho 2 --design robust)");
}

const char* kHelp = R"(usage: %s --out DIR [options]

The sweep of thesis Section 4.5: the base-isolated building of Chapter 4
(Tables 4.1-4.2, Bouc-Wen isolator) under a ground motion, uncontrolled and
with the robust tuning-functions controller of Figure 4.3 for each gain
c0 = d0 = g0, in relative and/or absolute coordinates. Writes DIR/report.md,
DIR/report.json, DIR/cases/*.csv and PNG figures (docs/building.md).

  --record FILE.AT2      PEER ground motion (default: the built-in synthetic record)
  --synthetic-seed S     seed of the synthetic record (default 1; 30 s, 0.3 g)
  --coords C             relative, absolute or both (default both)
  --gains LIST           c0 = d0 = g0 values, > 0 (default 5,10,15,20,25,30)
  --out DIR              output directory (required)
  --monte-carlo N        also N structures drawn from the intervals (default 0)
  --seed S               seed of the draws (default 1)
  --spread R             with --monte-carlo: intervals nominal * [1 - R, 1 + R] (default 0.2; alpha clipped to [0, 1])
  --interval P=LO:HI,... with --monte-carlo: these intervals instead (P: m1 m2 k1 k2 c1 c2 k0 alpha, SI units;
                         the rest from --spread)
  --n-exp n              Bouc-Wen exponent n of (4.6) (default 1)
  --filter-pole A        K(s) = (s + A)^4 (default 60)
  --k K1,K2,K3,K4        K(s) = s^4 + K1 s^3 + K2 s^2 + K3 s + K4 instead (Hurwitz)
  --d-rule R             equal: d_i = G; harmonic: d_i = 2G, so (sum 1/d_i)^-1 = G (default equal)
  --gamma G              gamma (default 30)
  --Gamma G              Gamma = G I (default 30)
  --sigma-s S            sigma_s_theta = sigma_s_rho = S (default 40)
  --u-unit N             the controller's force unit in N (default m1 = 6e5: u is u/m1)
  --m-theta M            M_theta (default ||theta(nominal)||; with --monte-carlo the box's max)
  --m-rho M              M_rho (default the box's max 1/b2: 1.2 m1 / u-unit without --monte-carlo)
  --substeps M           RK4 step dt/M (default 0: automatic from the stiffness)
  --h-lambda X           automatic substeps (no --substeps M > 0): h * lambda_fast <= X (default 2)
  --threads T            parallel runs (default: all cores)
  --header FILE.hpp      load this generated robust n = 4, m = 2 header at run time
  --cache DIR, --cxx CXX for --header: compile cache and compiler
  --no-plots             skip gnuplot
  --no-csv               no per-case time histories
  --shard I/N            with --monte-carlo: run only the draws d with d mod N = I - 1 into DIR/shard.json
                         (no report); `tfsim merge` writes the report (docs/scale-out.md)
  --max-output B         refuse a sweep whose time histories are estimated above B bytes (k, M, G
                         suffixes; default 2G; 0: no limit)
  --quiet                print nothing on success
  --help                 this text
)";

std::string prog_name(const char* argv0) {
  const std::string b = fs::path(argv0 ? argv0 : "tfbuild").filename().string();
  return b == "building" ? "tfsim building" : b;
}

double number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw Usage(what + ": not a number: '" + text + "'");
  }
  if (used != text.size() || !std::isfinite(v)) throw Usage(what + ": not a finite number: '" + text + "'");
  return v;
}

long integer(const std::string& text, const std::string& what) {
  const double v = number(text, what);
  if (v != std::floor(v) || std::abs(v) > 1e15) throw Usage(what + ": not an integer: '" + text + "'");
  return static_cast<long>(v);
}

std::vector<double> list(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream s(text);
  std::string tok;
  while (std::getline(s, tok, ',')) v.push_back(number(tok, what));
  if (v.empty()) throw Usage(what + ": empty list");
  return v;
}

bool hurwitz4(const std::array<double, 4>& k) {
  const double a = k[0], b = k[1], c = k[2], d = k[3];
  return a > 0 && b > 0 && c > 0 && d > 0 && a * b > c && a * b * c > c * c + a * a * d;
}

struct Args {
  std::string record, out, coords = "both", gains = "5,10,15,20,25,30", d_rule = "equal";
  std::string header, cache, cxx, k, interval;
  std::uint64_t synthetic_seed = 1, seed = 1;
  int monte_carlo = 0, threads = 0, substeps = 0;
  double spread = 0.2, n_exp = 1, pole = 60, gamma = 30, Gamma = 30, sigma_t = 40, sigma_r = 40;
  double u_unit = 0, m_theta = 0, m_rho = 0, h_lambda = 2;
  double max_output = kDefaultMaxOutput;
  bool no_plots = false, no_csv = false, quiet = false, help = false;
  std::size_t intervals = 0;  // parameters --interval sets (of 8)
  Shard shard;                // --shard I/N: the Monte Carlo's draws d with d mod N = I - 1
};

// --interval m1=LO:HI,alpha=LO:HI,...: the intervals of Section 4.4.2 by
// name; returns how many it sets (of 8).
std::size_t set_intervals(BuildingIntervals& box, const std::string& spec) {
  const std::pair<const char*, Interval*> slots[] = {{"m1", &box.m1}, {"m2", &box.m2}, {"k1", &box.k1},
                                                     {"k2", &box.k2}, {"c1", &box.c1}, {"c2", &box.c2},
                                                     {"k0", &box.k0}, {"alpha", &box.alpha}};
  std::map<std::string, int> seen;
  std::size_t pos = 0;
  while (pos <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', pos), spec.size());
    const std::string item = spec.substr(pos, comma - pos);
    pos = comma + 1;
    const std::size_t eq = item.find('='), colon = item.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq)
      throw Usage("--interval: '" + item + "' is not P=LO:HI");
    const std::string name = item.substr(0, eq);
    Interval* dst = nullptr;
    for (const auto& [n, slot] : slots)
      if (name == n) dst = slot;
    if (!dst) throw Usage("--interval: unknown parameter '" + name + "' (m1 m2 k1 k2 c1 c2 k0 alpha)");
    if (seen[name]++) throw Usage("--interval: " + name + " given twice");
    const double lo = number(item.substr(eq + 1, colon - eq - 1), "--interval " + name);
    const double hi = number(item.substr(colon + 1), "--interval " + name);
    if (!(lo <= hi)) throw Usage("--interval " + name + ": LO must not exceed HI");
    if (name == "alpha" ? !(lo >= 0 && hi <= 1) : !(lo > 0))
      throw Usage("--interval " + name + (name == "alpha" ? ": must lie in [0, 1]" : ": must be > 0"));
    *dst = Interval{lo, hi};
  }
  return seen.size();
}

void check_combination(const Args& a, const std::map<std::string, std::string>& seen);

Args parse(int argc, char** argv) {
  Args a;
  std::map<std::string, std::string> seen;
  for (int i = 1; i < argc; ++i) {
    std::string opt = argv[i], val;
    bool has_val = false;
    if (opt.rfind("--", 0) != 0) throw Usage("unexpected argument '" + opt + "' (options start with --)");
    if (const auto eq = opt.find('='); eq != std::string::npos) {
      val = opt.substr(eq + 1);
      opt.resize(eq);
      has_val = true;
    }
    auto flag = [&](bool& b) {
      if (has_val) throw Usage(opt + " takes no value");
      if (b) throw Usage(opt + " given twice");  // the one rule for options: a flag too
      b = true;
    };
    if (opt == "--help" || opt == "-h") {
      a.help = true;
      return a;
    }
    if (opt == "--no-plots") {
      flag(a.no_plots);
      continue;
    }
    if (opt == "--no-csv") {
      flag(a.no_csv);
      continue;
    }
    if (opt == "--quiet") {
      flag(a.quiet);
      continue;
    }
    static const char* with_value[] = {"--record", "--synthetic-seed", "--coords", "--gains", "--out", "--monte-carlo",
                                       "--seed", "--spread", "--n-exp", "--filter-pole", "--k", "--d-rule", "--gamma",
                                       "--Gamma", "--sigma-s", "--u-unit", "--m-theta", "--m-rho", "--substeps",
                                       "--h-lambda", "--threads", "--header", "--cache", "--cxx", "--interval", "--shard",
                                       "--max-output"};
    bool known = false;
    for (const char* w : with_value) known = known || opt == w;
    if (!known) throw Usage("unknown option " + opt + " (see --help)");
    if (!has_val) {
      if (i + 1 >= argc) throw Usage(opt + " needs a value");
      val = argv[++i];
    }
    if (seen.count(opt)) throw Usage(opt + " given twice");
    seen[opt] = val;
  }
  auto get = [&](const char* o, auto& dst, auto conv) {
    if (auto it = seen.find(o); it != seen.end()) dst = conv(it->second, o);
  };
  auto str = [](const std::string& s, const std::string&) { return s; };
  auto nonneg_int = [](const std::string& s, const std::string& w) {
    const long v = integer(s, w);
    if (v < 0 || v > 1000000) throw Usage(w + ": must be an integer in [0, 1e6]");
    return static_cast<int>(v);
  };
  auto seed = [](const std::string& s, const std::string& w) {
    const long v = integer(s, w);
    if (v < 0) throw Usage(w + ": must be >= 0");
    return static_cast<std::uint64_t>(v);
  };
  auto pos = [](const std::string& s, const std::string& w) {
    const double v = number(s, w);
    if (!(v > 0)) throw Usage(w + ": must be > 0");
    return v;
  };
  get("--record", a.record, str);
  get("--out", a.out, str);
  get("--coords", a.coords, str);
  get("--gains", a.gains, str);
  get("--d-rule", a.d_rule, str);
  get("--header", a.header, str);
  get("--cache", a.cache, str);
  get("--cxx", a.cxx, str);
  get("--k", a.k, str);
  get("--interval", a.interval, str);
  get("--synthetic-seed", a.synthetic_seed, seed);
  get("--seed", a.seed, seed);
  get("--monte-carlo", a.monte_carlo, nonneg_int);
  get("--threads", a.threads, nonneg_int);
  get("--substeps", a.substeps, nonneg_int);
  get("--spread", a.spread, [](const std::string& s, const std::string& w) {
    const double v = number(s, w);
    if (!(v >= 0 && v < 1)) throw Usage(w + ": must be in [0, 1)");
    return v;
  });
  get("--n-exp", a.n_exp, pos);
  get("--filter-pole", a.pole, pos);
  get("--gamma", a.gamma, pos);
  get("--Gamma", a.Gamma, pos);
  if (seen.count("--sigma-s")) a.sigma_t = a.sigma_r = pos(seen["--sigma-s"], "--sigma-s");
  get("--u-unit", a.u_unit, pos);
  get("--m-theta", a.m_theta, pos);
  get("--m-rho", a.m_rho, pos);
  get("--h-lambda", a.h_lambda, pos);
  if (seen.count("--max-output")) try {
      a.max_output = parse_output_limit(seen["--max-output"]);
    } catch (const BadInput& e) {
      throw Usage(e.what());
    }
  if (seen.count("--shard")) try {
      a.shard = parse_shard(seen["--shard"]);
    } catch (const BadInput& e) {
      throw Usage(e.what());
    }
  if (!a.interval.empty()) {
    BuildingIntervals syntax_only;  // the nominal box needs the plant: run() sets the real one
    a.intervals = set_intervals(syntax_only, a.interval);
  }
  check_combination(a, seen);
  return a;
}

// One rule: an option without effect in the given combination is an error
// naming the option it needs; contradictory options name both.
void check_combination(const Args& a, const std::map<std::string, std::string>& seen) {
  const auto given = [&](const char* o) { return seen.count(o) > 0; };
  if (given("--k") && given("--filter-pole")) throw Usage("give --k or --filter-pole, not both");
  if (a.monte_carlo == 0 && given("--shard"))
    throw Usage("--shard needs --monte-carlo N (the draws are the sweep that is sharded)");
  if (a.monte_carlo == 0 && given("--seed")) throw Usage("--seed is the seed of --monte-carlo draws; give --monte-carlo N");
  for (const char* o : {"--spread", "--interval"})
    if (a.monte_carlo == 0 && given(o))
      throw Usage(std::string(o) + " needs --monte-carlo N (it sets the box of the draws; M_rho of the nominal sweep is --m-rho)");
  if (a.substeps > 0 && given("--h-lambda"))
    throw Usage("give --substeps M or --h-lambda, not both (--h-lambda sets the automatic substeps, --substeps 0)");
  if (a.intervals == 8 && given("--spread"))
    throw Usage("give --spread or an --interval for every parameter, not both (--interval sets all 8: --spread has no effect)");
  if (!a.record.empty() && given("--synthetic-seed")) throw Usage("--synthetic-seed is for the synthetic record; drop --record");
  if (a.header.empty() && (given("--cache") || given("--cxx"))) throw Usage("--cache and --cxx are for --header");
}

// A draw's cases in a shard file (sim/shard.hpp): what the Monte Carlo
// reads of them, exactly (JSON doubles round-trip; NaN as null).
json norms_array(const BuildingNorms& n) {
  json v = json::array();
  for (double x : {n.base, n.structure, n.drift, n.u_over_m1, n.base_vel, n.structure_vel, n.y1, n.y2, n.x1, n.x2,
                   n.vy1, n.vy2, n.vx1, n.vx2})
    v.push_back(num_or_null(x));
  return v;
}

BuildingNorms norms_of(const json& v) {
  BuildingNorms n;
  double* f[] = {&n.base, &n.structure, &n.drift, &n.u_over_m1, &n.base_vel, &n.structure_vel, &n.y1, &n.y2,
                 &n.x1,   &n.x2,        &n.vy1,   &n.vy2,       &n.vx1,      &n.vx2};
  for (std::size_t i = 0; i < 14; ++i) *f[i] = num_or_nan(v.at(i));
  return n;
}

json draw_json(const std::vector<SweepCase>& cases) {
  json v = json::array();
  for (const SweepCase& c : cases)
    v.push_back({{"coords", coords_name(c.coords)}, {"gain", c.gain}, {"ok", c.run.ok},
                 {"peak", norms_array(c.run.peak)}, {"rms", norms_array(c.run.rms)}});
  return v;
}

std::vector<SweepCase> draw_of(const json& v) {
  std::vector<SweepCase> cases;
  for (const json& e : v) {
    SweepCase c;
    c.coords = e["coords"] == "relative" ? Coords::relative : Coords::absolute;
    c.gain = e["gain"];
    c.run.ok = e["ok"];
    c.run.peak = norms_of(e["peak"]), c.run.rms = norms_of(e["rms"]);
    cases.push_back(std::move(c));
  }
  return cases;
}

// The Monte Carlo over the draws the plan runs (all, a shard's: into
// items) or from the shards (merge).
std::optional<MonteCarlo> monte_carlo(const Args& a, const BuildingController& bc, const GroundMotion& gm,
                                      const SweepOptions& om, const BuildingIntervals& box, const SweepPlan& plan,
                                      json& items) {
  std::vector<BuildingParams> plants = monte_carlo_plants(box, om.base.plant, a.monte_carlo, a.seed);
  std::vector<int> which;
  for (int d = 0; d < a.monte_carlo; ++d)
    if (plan.runs(d)) which.push_back(d);
  std::vector<std::vector<SweepCase>> ran;
  if (!which.empty()) ran = run_draws(bc, gm, om, plants, which);
  if (plan.shard.given) {
    for (std::size_t i = 0; i < which.size(); ++i) items.push_back({{"index", which[i]}, {"result", draw_json(ran[i])}});
    return std::nullopt;
  }
  std::vector<std::vector<SweepCase>> per_draw(static_cast<std::size_t>(a.monte_carlo));
  for (std::size_t i = 0; i < which.size(); ++i) per_draw[static_cast<std::size_t>(which[i])] = std::move(ran[i]);
  if (plan.merged)
    for (int d = 0; d < a.monte_carlo; ++d) per_draw[static_cast<std::size_t>(d)] = draw_of(plan.merged->at(d).result);
  return monte_carlo_of(om, box, a.seed, std::move(plants), per_draw);
}

// The nominal sweep and the Monte Carlo, timed, with a progress line on a
// terminal while they run. A shard runs its draws only; a merge runs the
// nominal sweep (its time histories make the CSVs and figures) and takes
// the draws from the shards (docs/scale-out.md).
std::vector<SweepCase> run_sweeps(const Args& a, const std::string& prog, const BuildingController& bc,
                                  const GroundMotion& gm, SweepOptions so, const BuildingIntervals& box, double U,
                                  std::optional<MonteCarlo>& mc, SweepReportInfo& info, const SweepPlan& plan,
                                  json& items) {
  Progress progress(!a.quiet && progress_terminal(), prog, 0);
  so.progress = [&progress](int done, int total) { progress.items(done, total, "cases"); };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<SweepCase> cases;
  if (!plan.shard.given) cases = run_sweep(bc, gm, so);
  const auto t1 = std::chrono::steady_clock::now();
  if (a.monte_carlo > 0) {
    SweepOptions om = so;
    om.base.keep_history = false;
    if (a.m_theta <= 0) om.base.M_theta = box_m_theta(box, om.base.nominal, U);
    mc = monte_carlo(a, bc, gm, om, box, plan, items);
  }
  const auto t2 = std::chrono::steady_clock::now();
  info.seconds_sweep = std::chrono::duration<double>(t1 - t0).count();
  info.seconds_monte_carlo = std::chrono::duration<double>(t2 - t1).count();
  return cases;
}

int run(const Args& a, const std::string& prog, const std::string& command, const SweepCommand& sweep,
        const SweepPlan& plan) {
  if (a.out.empty()) throw Usage("--out DIR is required");
  SweepOptions so;
  if (a.coords == "both") so.coords = {Coords::relative, Coords::absolute};
  else if (a.coords == "relative") so.coords = {Coords::relative};
  else if (a.coords == "absolute") so.coords = {Coords::absolute};
  else throw Usage("--coords must be relative, absolute or both, got '" + a.coords + "'");
  so.gains = list(a.gains, "--gains");
  for (std::size_t i = 0; i < so.gains.size(); ++i) {
    if (!(so.gains[i] > 0)) throw Usage("--gains: every gain must be > 0 (the uncontrolled case is always run)");
    for (std::size_t j = 0; j < i; ++j)
      if (so.gains[j] == so.gains[i]) throw Usage(fmt::format("--gains: {:g} given twice", so.gains[i]));
  }
  BuildingLoopOptions& b = so.base;
  b.plant.iso.n = a.n_exp;
  b.nominal = b.plant;
  if (!a.k.empty()) {
    const std::vector<double> k = list(a.k, "--k");
    if (k.size() != 4) throw Usage("--k: give 4 gains K1,K2,K3,K4");
    b.k = {k[0], k[1], k[2], k[3]};
    if (!hurwitz4(b.k)) throw Usage("--k: K(s) = s^4 + K1 s^3 + K2 s^2 + K3 s + K4 is not Hurwitz");
  } else {
    b.k = filter_gains_pole(a.pole);
  }
  if (a.d_rule == "equal") b.d_rule = DRule::equal;
  else if (a.d_rule == "harmonic") b.d_rule = DRule::harmonic;
  else throw Usage("--d-rule must be equal or harmonic, got '" + a.d_rule + "'");
  b.gains.gamma = a.gamma;
  b.gains.Gamma = a.Gamma;
  b.gains.sigma_s_theta = a.sigma_t;
  b.gains.sigma_s_rho = a.sigma_r;
  b.u_unit = a.u_unit;
  const double U = a.u_unit > 0 ? a.u_unit : b.nominal.m1;
  BuildingIntervals box = BuildingIntervals::around(b.nominal, a.spread);
  if (!a.interval.empty()) set_intervals(box, a.interval);
  b.M_theta = a.m_theta;  // 0: ‖θ(nominal)‖ (run_building)
  b.M_rho = a.m_rho > 0 ? a.m_rho : box_m_rho(box, U);
  b.substeps = a.substeps;
  b.h_lambda = a.h_lambda;
  b.keep_history = !a.no_csv;
  so.threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  GroundMotion gm;
  if (!a.record.empty()) {
    gm = read_at2(a.record);  // std::runtime_error "PATH:LINE: ..." → exit 2 below
  } else {
    gm = synthetic_record(a.synthetic_seed);
  }

  // The time histories (cases/*.csv), refused above --max-output before anything runs.
  if (b.keep_history) try {
      const double cases = static_cast<double>(so.coords.size() * (so.gains.size() + 1));
      check_output_size(cases * csv_bytes(static_cast<double>(gm.acc.size()), static_cast<double>(history_columns().size())),
                        a.max_output, fmt::format("{:g} time histories of {} rows", cases, gm.acc.size()),
                        "a shorter record, fewer --gains or --no-csv");
    } catch (const BadInput& e) {
      throw Usage(e.what());
    }

  Controller ctl;
  std::string source;
  if (!a.header.empty()) {
    check_header_design(a.header);
    CompileOptions co;
    co.cache_dir = a.cache;
    co.cxx = a.cxx;
    co.progress = !a.quiet;
    const LoadResult lr = load_controller(a.header, co);
    ctl = lr.controller;
    source = fmt::format("{} loaded at run time from {} ({})", ctl.name, fs::absolute(a.header).string(),
                         lr.cache_hit ? "cached" : fmt::format("compiled in {:.2f} s", lr.compile_seconds));
  } else {
    ctl = building_linked_controller();
    source = "tf_building_robust (tfgen --n 4 --rho 2 --design robust), linked at build time";
  }
  std::optional<BuildingController> bc_;
  try {
    bc_.emplace(ctl);  // checks n, m, q and the robust slots
  } catch (const std::runtime_error& e) {
    throw Usage(e.what());
  }
  const BuildingController& bc = *bc_;

  try {
    check_output_dir(a.out, "--out");
  } catch (const BadInput& e) {
    throw Usage(e.what());
  }
  SweepReportInfo info;
  info.command = command;
  info.record_path = a.record;
  info.controller = source;
  info.threads = so.threads;
  std::optional<MonteCarlo> mc;
  json items = json::array();
  const std::vector<SweepCase> cases = run_sweeps(a, prog, bc, gm, so, box, U, mc, info, plan, items);
  if (plan.shard.given) {
    write_shard(a.out, sweep, plan.shard, items);
    if (!a.quiet)
      std::printf("%s: shard %d/%d: %zu draws in %.2f s, wrote %s/shard.json\n", prog.c_str(), plan.shard.index,
                  plan.shard.count, items.size(), info.seconds_monte_carlo, a.out.c_str());
    return 0;
  }
  const std::string plot_msg = write_sweep_report(a.out, gm, so, cases, mc ? &*mc : nullptr, info, a.no_plots);
  if (!plot_msg.empty()) std::fprintf(stderr, "%s: warning: %s\n", prog.c_str(), plot_msg.c_str());

  int failed = 0;
  for (const auto& c : cases)
    if (!c.run.ok) {
      ++failed;
      std::fprintf(stderr, "%s: %s coordinates, %s: %s\n", prog.c_str(), coords_name(c.coords),
                   c.controlled() ? fmt::format("G = {:g}", c.gain).c_str() : "uncontrolled", c.run.failure.c_str());
    }
  if (!a.quiet) {
    std::printf("%s: %s, %zu cases in %.2f s (%d threads)%s\n", prog.c_str(), gm.name.c_str(), cases.size(),
                info.seconds_sweep, so.threads,
                mc ? fmt::format(", Monte Carlo {} draws in {:.2f} s", mc->draws, info.seconds_monte_carlo).c_str() : "");
    for (const auto& c : cases) {
      const char* q = c.coords == Coords::relative ? "y" : "x";
      std::printf("  %-8s %-13s %s  |%s1|inf %.4e  |%s2|inf %.4e  |drift|inf %.4e  |u/m1|inf %.4e  substeps %d\n",
                  coords_name(c.coords), c.controlled() ? fmt::format("G = {:g}", c.gain).c_str() : "uncontrolled",
                  c.run.ok ? "ok  " : "FAIL", q, c.run.peak.base, q, c.run.peak.structure, c.run.peak.drift,
                  c.run.peak.u_over_m1, c.run.substeps);
    }
    std::printf("  files: %s/report.md, report.json%s%s\n", a.out.c_str(), a.no_csv ? "" : ", cases/*.csv",
                a.no_plots || !plot_msg.empty() ? "" : ", *.png");
  }
  return failed ? 1 : 0;
}

}  // namespace

int building_main(int argc, char** argv, const ShardSet* merged) {
  const std::string prog = prog_name(argc > 0 ? argv[0] : nullptr);
  Args a;
  try {
    a = parse(argc, argv);
  } catch (const Usage& e) {
    std::fprintf(stderr, "%s: error: %s\n", prog.c_str(), e.what());
    return 2;
  }
  if (a.help) {
    std::printf(kHelp, prog.c_str());
    return 0;
  }
  try {
    SweepPlan plan;
    plan.shard = a.shard;
    plan.merged = merged;
    return run(a, prog, command_line(prog, argc, argv), sweep_command("building", argc, argv), plan);
  } catch (const Usage& e) {
    std::fprintf(stderr, "%s: error: %s\n", prog.c_str(), e.what());
    return 2;
  } catch (const fs::filesystem_error& e) {
    std::fprintf(stderr, "%s: error: %s\n", prog.c_str(), io_message(e).c_str());
    return 1;
  } catch (const std::exception& e) {
    // A malformed record (read_at2: "PATH:LINE: ...") is bad input too.
    const std::string msg = e.what();
    const bool bad_record = !a.record.empty() && msg.rfind(a.record + ":", 0) == 0;
    std::fprintf(stderr, "%s: error: %s\n", prog.c_str(), msg.c_str());
    return bad_record ? 2 : 1;
  }
}

}  // namespace tfgen::rt

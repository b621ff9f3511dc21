#include "building/building_sweep.hpp"

#include "sim/plots.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <thread>

namespace tfgen::rt {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Runs job(i) for i in [0, n) on `threads` threads.
// job(order[k]) in the order given (longest first balances the load);
// progress(done, n) after every job, one call at a time.
void parallel_for(int n, int threads, const std::function<void(int)>& job, const std::vector<int>* order = nullptr,
                  const std::function<void(int, int)>& progress = {}) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, n);
  std::mutex progress_mutex;
  int done = 0;
  auto tick = [&] {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(++done, n);
  };
  if (threads <= 1) {
    for (int i = 0; i < n; ++i) job(order ? (*order)[i] : i), tick();
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (int i; (i = next++) < n;) {
        try {
          job(order ? (*order)[i] : i);
        } catch (...) {
          if (!failed.exchange(true)) error = std::current_exception();
        }
        tick();
      }
    });
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

struct Job {
  Coords coords;
  double gain;
};

std::vector<Job> jobs_of(const SweepOptions& o) {
  std::vector<Job> jobs;
  for (Coords c : o.coords) {
    jobs.push_back({c, 0.0});
    for (double g : o.gains) jobs.push_back({c, g});
  }
  return jobs;
}

BuildingLoopOptions options_of(const SweepOptions& o, const Job& j) {
  BuildingLoopOptions b = o.base;
  b.coords = j.coords;
  b.controlled = j.gain > 0;
  if (b.controlled) b.gains.c0 = b.gains.d0 = b.gains.g0 = j.gain;
  return b;
}

// Indices 0..n-1 by decreasing cost(i).
std::vector<int> longest_first(int n, const std::function<double(int)>& cost) {
  std::vector<int> order(n);
  std::vector<double> c(n);
  for (int i = 0; i < n; ++i) {
    order[i] = i;
    c[i] = cost(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return c[a] > c[b]; });
  return order;
}

SweepCase run_case(const BuildingController& ctl, const GroundMotion& gm, const SweepOptions& o, const Job& j,
                   bool keep_history) {
  SweepCase c;
  c.coords = j.coords;
  c.gain = j.gain;
  BuildingLoopOptions b = options_of(o, j);
  b.keep_history = keep_history;
  c.run = run_building(ctl, gm, b);
  while (!c.run.ok && o.base.substeps == 0 && c.retries < o.retries) {
    ++c.retries;
    b.substeps = 4 * c.run.substeps;
    c.run = run_building(ctl, gm, b);
  }
  return c;
}

// --- statistics --------------------------------------------------------------

Spread spread_of(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return {kNaN, kNaN, kNaN, kNaN};
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0.0;
  return s;
}

double ratio(double a, double b) { return b > 0 ? 100 * a / b : kNaN; }

// --- thesis Tables 4.4–4.8 (Taft) --------------------------------------------

// Rows: uncontrolled, G = 5, 10, ..., 30. NaN: blank in the seed's text.
struct ThesisRow {
  double base, structure, drift;
};
const ThesisRow kT44[] = {{1.9845e-2, 1.9987e-2, 1.4490e-4}, {1.0452e-2, 1.0767e-2, 3.3969e-4},
                          {6.7747e-3, 6.8965e-3, 4.6492e-4}, {5.0135e-3, 5.0869e-3, 5.6237e-4},
                          {4.0826e-3, 4.2223e-3, 6.2589e-4}, {3.4416e-3, 3.6495e-3, 7.1248e-4},
                          {2.9699e-3, 3.2397e-3, 7.8056e-4}};
const ThesisRow kT45[] = {{5.9997e-2, 6.0083e-2, 1.4467e-4}, {7.1816e-3, 7.2513e-3, 9.4010e-5},
                          {3.9191e-3, 3.9812e-3, 6.9284e-5}, {2.6517e-3, 2.6885e-3, 5.6743e-5},
                          {1.9928e-3, 2.0169e-3, 4.8190e-5}, {1.5920e-3, 1.6107e-3, 4.1966e-5},
                          {1.3244e-3, 1.3397e-3, 3.6834e-5}};
const ThesisRow kT46[] = {{8.0442e-3, 8.0979e-3, 5.6761e-5}, {3.7167e-3, 3.8174e-3, 1.2670e-4},
                          {2.3630e-3, 2.4540e-3, 1.3924e-4}, {1.7106e-3, 1.7972e-3, 1.5492e-4},
                          {1.3342e-3, 1.4195e-3, 1.7007e-4}, {1.0909e-3, 1.1770e-3, 1.8394e-4},
                          {9.2174e-4, 1.0102e-3, 1.9653e-4}};
const ThesisRow kT47[] = {{2.5625e-2, 2.5651e-2, 5.6761e-5}, {2.0534e-3, 2.0755e-3, 2.9725e-5},
                          {1.1099e-3, 1.1241e-3, 2.0244e-5}, {7.4547e-4, 7.5564e-4, 1.5422e-5},
                          {kNaN, 5.6620e-4, 1.2545e-5},      {kNaN, 4.5193e-4, 1.0629e-5},
                          {3.7025e-4, 3.7564e-4, 9.2508e-6}};
// Table 4.8: relative ∞, RMS, absolute ∞, RMS of u/m1 for G = 5..30.
const double kT48[6][4] = {{7.7510e-1, 2.8360e-1, 9.8850e-1, 4.7200e-1}, {1.0269, 3.2800e-1, 9.8690e-1, 4.6580e-1},
                           {1.2487, 3.6760e-1, 9.9210e-1, 4.6340e-1},    {1.5035, 4.0060e-1, 9.9180e-1, 4.6220e-1},
                           {1.6938, 4.2870e-1, 9.9040e-1, 4.6150e-1},    {1.8487, 4.5250e-1, 9.8960e-1, 4.6100e-1}};

// Row of the thesis's tables for gain g (0: uncontrolled); -1 if none.
int thesis_row(double g) {
  if (g == 0) return 0;
  for (int i = 1; i <= 6; ++i)
    if (g == 5.0 * i) return i;
  return -1;
}

// --- formatting --------------------------------------------------------------

std::string num(double v) {
  if (!std::isfinite(v)) return "—";
  return fmt::format("{:.4e}", v);
}
std::string pct(double v) {
  if (!std::isfinite(v)) return "—";
  return fmt::format("{:.2f}", v);
}
json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string gain_label(double g) { return g > 0 ? fmt::format("c0 = d0 = g0 = {:g}", g) : "uncontrolled"; }
std::string case_stem(const SweepCase& c) {
  return fmt::format("{}_{}", coords_name(c.coords), c.controlled() ? fmt::format("G{:g}", c.gain) : "uncontrolled");
}

json norms_json(const BuildingNorms& n) {
  return {{"base", jnum(n.base)},
          {"structure", jnum(n.structure)},
          {"drift", jnum(n.drift)},
          {"u_over_m1", jnum(n.u_over_m1)},
          {"base_velocity", jnum(n.base_vel)},
          {"structure_velocity", jnum(n.structure_vel)},
          {"y1", jnum(n.y1)},
          {"y2", jnum(n.y2)},
          {"x1", jnum(n.x1)},
          {"x2", jnum(n.x2)},
          {"vy1", jnum(n.vy1)},
          {"vy2", jnum(n.vy2)},
          {"vx1", jnum(n.vx1)},
          {"vx2", jnum(n.vx2)}};
}
json mu_json(const MuIndex& m) {
  return {{"base", jnum(m.base)},
          {"structure", jnum(m.structure)},
          {"drift", jnum(m.drift)},
          {"base_velocity", jnum(m.base_vel)},
          {"structure_velocity", jnum(m.structure_vel)}};
}
json spread_json(const Spread& s) {
  return {{"mean", jnum(s.mean)}, {"sd", jnum(s.sd)}, {"min", jnum(s.min)}, {"max", jnum(s.max)}};
}
json spread_norms_json(const SpreadNorms& s, bool with_u) {
  json j = {{"base", spread_json(s.base)}, {"structure", spread_json(s.structure)}, {"drift", spread_json(s.drift)}};
  if (with_u) j["u_over_m1"] = spread_json(s.u_over_m1);
  return j;
}

// Signal names as the thesis writes them, per coordinate choice.
struct Names {
  const char *base, *structure, *drift, *vbase, *vstructure;
};
Names names_of(Coords c) {
  if (c == Coords::relative) return {"y1", "y2", "y2 − y1", "ẏ1", "ẏ2"};
  return {"x1", "x2", "x2 − x1", "ẋ1", "ẋ2"};
}

void write_csv(const fs::path& path, const BuildingRun& r) {
  const auto& cols = history_columns();
  fmt::memory_buffer buf;
  for (std::size_t j = 0; j < cols.size(); ++j) fmt::format_to(std::back_inserter(buf), "{}{}", j ? "," : "", cols[j]);
  buf.push_back('\n');
  const std::size_t nc = cols.size();
  for (int i = 0; i < r.rows; ++i) {
    for (std::size_t j = 0; j < nc; ++j)
      fmt::format_to(std::back_inserter(buf), "{}{:.9g}", j ? "," : "", r.history[i * nc + j]);
    buf.push_back('\n');
  }
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  f.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

double peak_of(const std::vector<double>& x) {
  double p = 0;
  for (double v : x) p = std::max(p, std::abs(v));
  return p;
}

}  // namespace

const char* coords_name(Coords c) { return c == Coords::relative ? "relative" : "absolute"; }

std::vector<SweepCase> run_sweep(const BuildingController& ctl, const GroundMotion& gm, const SweepOptions& o) {
  const std::vector<Job> jobs = jobs_of(o);
  std::vector<SweepCase> cases(jobs.size());
  const int n = static_cast<int>(jobs.size());
  const std::vector<int> order = longest_first(n, [&](int i) { return building_stiffness(options_of(o, jobs[i])); });
  parallel_for(n, o.threads, [&](int i) { cases[i] = run_case(ctl, gm, o, jobs[i], o.base.keep_history); }, &order,
               o.progress);
  return cases;
}

const SweepCase& uncontrolled_of(const std::vector<SweepCase>& cases, Coords c) {
  for (const auto& k : cases)
    if (k.coords == c && !k.controlled()) return k;
  throw std::logic_error("no uncontrolled case for these coordinates");
}

MuIndex mu(const BuildingNorms& c, const BuildingNorms& u) {
  return {ratio(c.base, u.base), ratio(c.structure, u.structure), ratio(c.drift, u.drift),
          ratio(c.base_vel, u.base_vel), ratio(c.structure_vel, u.structure_vel)};
}

double box_m_theta(const BuildingIntervals& b, const BuildingParams& base, double U) {
  const Interval iv[8] = {b.m1, b.m2, b.k1, b.k2, b.c1, b.c2, b.k0, b.alpha};
  double best = 0;
  for (int corner = 0; corner < 256; ++corner) {
    BuildingParams p = base;
    double* f[8] = {&p.m1, &p.m2, &p.k1, &p.k2, &p.c1, &p.c2, &p.iso.k0, &p.iso.alpha};
    for (int i = 0; i < 8; ++i) *f[i] = (corner >> i & 1) ? iv[i].hi : iv[i].lo;
    best = std::max(best, building_theta_scaled(p, U).norm());
  }
  return best;
}

double box_m_rho(const BuildingIntervals& b, double U) { return b.m1.hi / U; }

std::vector<BuildingParams> monte_carlo_plants(const BuildingIntervals& box, const BuildingParams& base, int draws,
                                               std::uint64_t seed) {
  std::vector<BuildingParams> plants;
  std::mt19937_64 rng(seed);
  for (int d = 0; d < draws; ++d) plants.push_back(box.draw(rng, base));
  return plants;
}

std::vector<std::vector<SweepCase>> run_draws(const BuildingController& ctl, const GroundMotion& gm, const SweepOptions& o,
                                              const std::vector<BuildingParams>& plants, const std::vector<int>& which) {
  const std::vector<Job> jobs = jobs_of(o);
  const int nj = static_cast<int>(jobs.size()), nd = static_cast<int>(which.size());
  std::vector<SweepCase> all(static_cast<std::size_t>(nd) * nj);
  auto opts = [&](int i) {
    SweepOptions od = o;
    od.base.plant = plants[static_cast<std::size_t>(which[static_cast<std::size_t>(i / nj)])];
    return od;
  };
  const std::vector<int> order =
      longest_first(nd * nj, [&](int i) { return building_stiffness(options_of(opts(i), jobs[i % nj])); });
  parallel_for(nd * nj, o.threads, [&](int i) { all[i] = run_case(ctl, gm, opts(i), jobs[i % nj], false); }, &order,
               o.progress);
  std::vector<std::vector<SweepCase>> per_draw(which.size());
  for (int d = 0; d < nd; ++d)
    per_draw[d].assign(all.begin() + static_cast<std::ptrdiff_t>(d) * nj, all.begin() + static_cast<std::ptrdiff_t>(d + 1) * nj);
  return per_draw;
}

MonteCarlo run_monte_carlo(const BuildingController& ctl, const GroundMotion& gm, const SweepOptions& o,
                           const BuildingIntervals& box, int draws, std::uint64_t seed) {
  std::vector<BuildingParams> plants = monte_carlo_plants(box, o.base.plant, draws, seed);
  std::vector<int> every(static_cast<std::size_t>(draws));
  for (int d = 0; d < draws; ++d) every[static_cast<std::size_t>(d)] = d;
  const auto per_draw = run_draws(ctl, gm, o, plants, every);
  return monte_carlo_of(o, box, seed, std::move(plants), per_draw);
}

MonteCarlo monte_carlo_of(const SweepOptions& o, const BuildingIntervals& box, std::uint64_t seed,
                          std::vector<BuildingParams> plants, const std::vector<std::vector<SweepCase>>& per_draw) {
  MonteCarlo mc;
  mc.draws = static_cast<int>(plants.size());
  mc.seed = seed;
  mc.box = box;
  mc.plants = std::move(plants);
  const int draws = mc.draws;
  const std::vector<Job> jobs = jobs_of(o);
  const int nj = static_cast<int>(jobs.size());
  for (int j = 0; j < nj; ++j) {
    MonteCarloCase mcc;
    mcc.coords = jobs[j].coords;
    mcc.gain = jobs[j].gain;
    std::vector<double> v[4][4];  // [peak, rms, mu_inf, mu_rms][base, structure, drift, u]
    for (int d = 0; d < draws; ++d) {
      const SweepCase& c = per_draw[static_cast<std::size_t>(d)][static_cast<std::size_t>(j)];
      if (!c.run.ok) {
        ++mcc.failures;
        continue;
      }
      const BuildingNorms* n[2] = {&c.run.peak, &c.run.rms};
      for (int k = 0; k < 2; ++k) {
        v[k][0].push_back(n[k]->base);
        v[k][1].push_back(n[k]->structure);
        v[k][2].push_back(n[k]->drift);
        v[k][3].push_back(n[k]->u_over_m1);
      }
      // The same draw's uncontrolled case: the first job with these coords.
      int ju = 0;
      while (!(jobs[ju].coords == jobs[j].coords && jobs[ju].gain == 0)) ++ju;
      const SweepCase& u = per_draw[static_cast<std::size_t>(d)][static_cast<std::size_t>(ju)];
      if (c.controlled() && u.run.ok) {
        const MuIndex mi = mu(c.run.peak, u.run.peak), mr = mu(c.run.rms, u.run.rms);
        v[2][0].push_back(mi.base);
        v[2][1].push_back(mi.structure);
        v[2][2].push_back(mi.drift);
        v[3][0].push_back(mr.base);
        v[3][1].push_back(mr.structure);
        v[3][2].push_back(mr.drift);
      }
    }
    SpreadNorms* out[4] = {&mcc.peak, &mcc.rms, &mcc.mu_inf, &mcc.mu_rms};
    for (int k = 0; k < 4; ++k) {
      out[k]->base = spread_of(v[k][0]);
      out[k]->structure = spread_of(v[k][1]);
      out[k]->drift = spread_of(v[k][2]);
      out[k]->u_over_m1 = spread_of(v[k][3]);
    }
    mc.cases.push_back(mcc);
  }
  return mc;
}

// --- report ------------------------------------------------------------------

namespace {

// What every part of the sweep report reads.
struct SweepReport {
  fs::path dir;
  const GroundMotion& gm;
  const SweepOptions& o;
  const std::vector<SweepCase>& cases;
  const MonteCarlo* mc;
  const SweepReportInfo& info;
  std::vector<std::string> csv;  // per case: "cases/<stem>.csv", "" without a time history
  const BuildingRun* any_controlled = nullptr;
  bool taft = false;
  double pga = 0, pgv = 0, pgd = 0;
};

// Outputs of an earlier run into the same directory (other gains or
// coordinates) would read as this run's: remove what this writes.
void clear_outputs(const fs::path& dir) {
  fs::create_directories(dir / "cases");
  for (const auto& e : fs::directory_iterator(dir / "cases"))
    if (e.path().extension() == ".csv") fs::remove(e.path());
  for (const char* f : {"ground.png", "time_relative.png", "time_absolute.png", "mu_inf_relative.png",
                        "mu_inf_absolute.png", "mu_rms_relative.png", "mu_rms_absolute.png", "control.png",
                        "mu_relative.dat", "mu_absolute.dat", "control.dat", "plots.log"})
    fs::remove(dir / f);
}

// DIR/cases/*.csv of the runs that kept their histories; their names.
std::vector<std::string> write_case_csvs(const fs::path& dir, const std::vector<SweepCase>& cases) {
  std::vector<std::string> csv(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (cases[i].run.rows == 0) continue;
    csv[i] = "cases/" + case_stem(cases[i]) + ".csv";
    write_csv(dir / csv[i], cases[i].run);
  }
  return csv;
}

// ---- report.json ----

json setup_json(const SweepReport& R) {
  const BuildingLoopOptions& b = R.o.base;
  const BuildingRun* ac = R.any_controlled;
  json s = {{"controller", R.info.controller},
            {"u_unit", ac ? ac->u_unit : (b.u_unit > 0 ? b.u_unit : b.nominal.m1)},
            {"k", b.k},
            {"d_rule", b.d_rule == DRule::equal ? "equal" : "harmonic"},
            {"gamma", b.gains.gamma},
            {"Gamma", b.gains.Gamma},
            {"sigma_s_theta", b.gains.sigma_s_theta},
            {"sigma_s_rho", b.gains.sigma_s_rho},
            {"M_theta", ac ? jnum(ac->M_theta) : json(nullptr)},
            {"M_rho", ac ? jnum(ac->M_rho) : json(nullptr)},
            {"bouc_wen_n", b.plant.iso.n},
            {"substeps", b.substeps},
            {"h_lambda", b.h_lambda},
            {"min_substeps", b.min_substeps}};
  const Eigen::VectorXd th = building_theta_scaled(b.nominal, ac ? ac->u_unit : b.nominal.m1);
  s["theta_hat0"] = std::vector<double>(th.data(), th.data() + th.size());
  s["rho_hat0"] = 1 / th(0);
  return s;
}

json cases_json(const SweepReport& R) {
  json jc = json::array();
  for (std::size_t i = 0; i < R.cases.size(); ++i) {
    const SweepCase& c = R.cases[i];
    const SweepCase& u = uncontrolled_of(R.cases, c.coords);
    json e = {{"coords", coords_name(c.coords)},
              {"gain", c.controlled() ? json(c.gain) : json(nullptr)},
              {"ok", c.run.ok},
              {"peak", norms_json(c.run.peak)},
              {"rms", norms_json(c.run.rms)},
              {"substeps", c.run.substeps},
              {"steps", c.run.steps},
              {"retries", c.retries},
              {"theta_hat_norm_max", c.run.theta_hat_norm_max},
              {"rho_hat_min", c.run.rho_hat_min},
              {"rho_hat_max", c.run.rho_hat_max},
              {"csv", R.csv[i].empty() ? json(nullptr) : json(R.csv[i])}};
    if (!c.run.ok) e["failure"] = c.run.failure;
    if (c.controlled()) {
      e["mu_inf"] = mu_json(mu(c.run.peak, u.run.peak));
      e["mu_rms"] = mu_json(mu(c.run.rms, u.run.rms));
    }
    jc.push_back(e);
  }
  return jc;
}

json monte_carlo_json(const MonteCarlo& mc) {
  json m = {{"draws", mc.draws}, {"seed", mc.seed}};
  const BuildingIntervals& bx = mc.box;
  const std::pair<const char*, Interval> iv[] = {{"m1", bx.m1}, {"m2", bx.m2}, {"k1", bx.k1},   {"k2", bx.k2},
                                                 {"c1", bx.c1}, {"c2", bx.c2}, {"k0", bx.k0}, {"alpha", bx.alpha}};
  for (const auto& [name, v] : iv) m["intervals"][name] = {v.lo, v.hi};
  json mcs = json::array();
  for (const auto& c : mc.cases) {
    json e = {{"coords", coords_name(c.coords)},
              {"gain", c.gain > 0 ? json(c.gain) : json(nullptr)},
              {"failures", c.failures},
              {"peak", spread_norms_json(c.peak, true)},
              {"rms", spread_norms_json(c.rms, true)}};
    if (c.gain > 0) {
      e["mu_inf"] = spread_norms_json(c.mu_inf, false);
      e["mu_rms"] = spread_norms_json(c.mu_rms, false);
    }
    mcs.push_back(e);
  }
  m["cases"] = mcs;
  return m;
}

json report_json(const SweepReport& R) {
  const GroundMotion& gm = R.gm;
  json j;
  j["tool"] = "tfbuild (thesis Section 4.5 sweep)";
  j["command"] = R.info.command;
  j["record"] = {{"name", gm.name},      {"path", R.info.record_path}, {"dt", gm.dt},
                 {"npts", gm.acc.size()}, {"duration", gm.duration()},  {"pga", R.pga},
                 {"pgv", R.pgv},          {"pgd", R.pgd}};
  j["setup"] = setup_json(R);
  j["cases"] = cases_json(R);
  if (R.mc) j["monte_carlo"] = monte_carlo_json(*R.mc);
  return j;
}

// ---- mu_<coords>.dat, control.dat: the data of Figures 4.7–4.11 ----

void write_figure_data(const SweepReport& R) {
  for (Coords c : R.o.coords) {
    const SweepCase& u = uncontrolled_of(R.cases, c);
    std::string s = "# gain mu_inf(base structure drift base_vel structure_vel) mu_rms(same)\n";
    for (const auto& k : R.cases) {
      if (k.coords != c || !k.controlled() || !k.run.ok) continue;
      const MuIndex a = mu(k.run.peak, u.run.peak), r = mu(k.run.rms, u.run.rms);
      s += fmt::format("{:g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g}\n", k.gain, a.base,
                       a.structure, a.drift, a.base_vel, a.structure_vel, r.base, r.structure, r.drift, r.base_vel,
                       r.structure_vel);
    }
    std::ofstream(R.dir / fmt::format("mu_{}.dat", coords_name(c))) << s;
  }
  std::string s = "# gain u_inf u_rms (m/s^2)\n";
  for (Coords c : R.o.coords) {
    s += fmt::format("# {}\n", coords_name(c));
    for (const auto& k : R.cases)
      if (k.coords == c && k.controlled() && k.run.ok)
        s += fmt::format("{:g} {:.6g} {:.6g}\n", k.gain, k.run.peak.u_over_m1, k.run.rms.u_over_m1);
    s += "\n\n";
  }
  std::ofstream(R.dir / "control.dat") << s;
}

// ---- figures.gp: one function per figure; each adds its PNG to pngs ----

// Figure 4.4: the ground motion, from any case's CSV.
void ground_gp(const SweepReport& R, std::string& gp, std::vector<std::string>& pngs) {
  std::string any_csv;
  for (const auto& s : R.csv)
    if (!s.empty()) {
      any_csv = s;
      break;
    }
  if (any_csv.empty()) return;
  gp += fmt::format(
      "set output 'ground.png'\nset multiplot layout 3,1 title '{0}: ground motion (Figure 4.4)'\n"
      "set xlabel 't [s]'\nset ylabel 'm/s^2'\nplot '{1}' using 1:(column('d_ddot')) with lines notitle\n"
      "set ylabel 'm/s'\nplot '{1}' using 1:(column('d_dot')) with lines notitle\n"
      "set ylabel 'm'\nplot '{1}' using 1:(column('d')) with lines notitle\nunset multiplot\n",
      R.gm.name, any_csv);
  pngs.push_back("ground.png");
}

// Figures 4.5/4.6: the largest gain against the uncontrolled case.
void time_gp(const SweepReport& R, Coords c, std::string& gp, std::vector<std::string>& pngs) {
  const SweepCase* best = nullptr;
  std::string best_csv, open_csv;
  for (std::size_t i = 0; i < R.cases.size(); ++i) {
    const SweepCase& k = R.cases[i];
    if (k.coords != c || R.csv[i].empty()) continue;
    if (!k.controlled()) open_csv = R.csv[i];
    else if (k.run.ok && (!best || k.gain > best->gain)) best = &k, best_csv = R.csv[i];
  }
  if (!best || open_csv.empty()) return;
  const bool rel = c == Coords::relative;
  const std::string png = fmt::format("time_{}.png", coords_name(c));
  gp += fmt::format(
      "set output '{png}'\nset multiplot layout 3,2 title '{t}, {c} coordinates, c0 = d0 = g0 = {g:g} "
      "(Figure {fig}): closed loop solid, open loop dashed'\nset xlabel 't [s]'\n"
      "set ylabel 'u/m1 [m/s^2]'\nplot '{cl}' using 1:(column('u_over_m1')) with lines lt 1 notitle\n"
      "set ylabel 'drift [m]'\nplot '{cl}' using 1:(column('drift')) with lines lt 8 title 'closed', "
      "'{ol}' using 1:(column('drift')) with lines lt 7 title 'open'\n"
      "set ylabel '{q1} [m]'\nplot '{cl}' using 1:(column('{q1}')) with lines lt 1 notitle, "
      "'{ol}' using 1:(column('{q1}')) with lines lt 2 dt 2 notitle\n"
      "set ylabel '{q2} [m]'\nplot '{cl}' using 1:(column('{q2}')) with lines lt 1 notitle, "
      "'{ol}' using 1:(column('{q2}')) with lines lt 2 dt 2 notitle\n"
      "set ylabel 'd{q1}/dt [m/s]'\nplot '{cl}' using 1:(column('{v1}')) with lines lt 1 notitle, "
      "'{ol}' using 1:(column('{v1}')) with lines lt 2 dt 2 notitle\n"
      "set ylabel 'd{q2}/dt [m/s]'\nplot '{cl}' using 1:(column('{v2}')) with lines lt 1 notitle, "
      "'{ol}' using 1:(column('{v2}')) with lines lt 2 dt 2 notitle\nunset multiplot\n",
      fmt::arg("png", png), fmt::arg("t", R.gm.name), fmt::arg("c", coords_name(c)), fmt::arg("g", best->gain),
      fmt::arg("fig", rel ? "4.5" : "4.6"), fmt::arg("cl", best_csv), fmt::arg("ol", open_csv),
      fmt::arg("q1", rel ? "y1" : "x1"), fmt::arg("q2", rel ? "y2" : "x2"), fmt::arg("v1", rel ? "vy1" : "vx1"),
      fmt::arg("v2", rel ? "vy2" : "vx2"));
  pngs.push_back(png);
}

// Figures 4.7–4.10: μ∞ (which = 0) or μRMS (1) against the gain.
void mu_gp(const SweepReport& R, Coords c, int which, std::string& gp, std::vector<std::string>& pngs) {
  const bool rel = c == Coords::relative;
  const Names nm = names_of(c);
  const std::string png = fmt::format("mu_{}_{}.png", which ? "rms" : "inf", coords_name(c));
  const char* fig = which ? (rel ? "4.9" : "4.10") : (rel ? "4.7" : "4.8");
  const int off = which ? 7 : 2;
  gp += fmt::format(
      "set output '{png}'\nset title '{t}: index mu_{w} [%], {c} coordinates (Figure {fig})'\n"
      "set xlabel 'c0 = d0 = g0'\nset ylabel 'mu [%]'\n"
      "plot '{dat}' using 1:{a} with linespoints title '{b}', '' using 1:{a1} with linespoints title '{s}', "
      "'' using 1:{a2} with linespoints title '{d}', '' using 1:{a3} with linespoints title '{vb}', "
      "'' using 1:{a4} with linespoints title '{vs}'\n",
      fmt::arg("png", png), fmt::arg("t", R.gm.name), fmt::arg("w", which ? "RMS" : "inf"),
      fmt::arg("c", coords_name(c)), fmt::arg("fig", fig), fmt::arg("dat", fmt::format("mu_{}.dat", coords_name(c))),
      fmt::arg("a", off), fmt::arg("a1", off + 1), fmt::arg("a2", off + 2), fmt::arg("a3", off + 3),
      fmt::arg("a4", off + 4), fmt::arg("b", nm.base), fmt::arg("s", nm.structure), fmt::arg("d", nm.drift),
      fmt::arg("vb", nm.vbase), fmt::arg("vs", nm.vstructure));
  pngs.push_back(png);
}

// Figure 4.11: the control effort.
void control_gp(const SweepReport& R, std::string& gp, std::vector<std::string>& pngs) {
  std::string p1, p2;
  for (std::size_t i = 0; i < R.o.coords.size(); ++i) {
    p1 += fmt::format("{}'control.dat' index {} using 1:2 with linespoints title '{}'", i ? ", " : "", i,
                      coords_name(R.o.coords[i]));
    p2 += fmt::format("{}'control.dat' index {} using 1:3 with linespoints title '{}'", i ? ", " : "", i,
                      coords_name(R.o.coords[i]));
  }
  gp += fmt::format(
      "set output 'control.png'\nset terminal pngcairo size 800,800 noenhanced\nset key bottom right\n"
      "set multiplot layout 2,1 title '{}: control effort u/m1 (Figure 4.11)'\nset title ''\n"
      "set xlabel 'c0 = d0 = g0'\nset ylabel '||u/m1||_inf [m/s^2]'\nplot {}\n"
      "set ylabel '||u/m1||_RMS [m/s^2]'\nplot {}\nunset multiplot\n",
      R.gm.name, p1, p2);
  pngs.push_back("control.png");
}

// Writes DIR/figures.gp; returns the PNGs it makes.
std::vector<std::string> write_figures_gp(const SweepReport& R) {
  std::vector<std::string> pngs;
  std::string gp = fmt::format(
      "# Figures of a tfbuild sweep (thesis Figures 4.4-4.11); rerun with: gnuplot figures.gp\n"
      "set datafile separator ','\nset terminal pngcairo size 1000,900 noenhanced\nset grid\n{}"
      "set key autotitle columnhead\n",
      gnuplot_linetypes());
  ground_gp(R, gp, pngs);
  for (Coords c : R.o.coords) time_gp(R, c, gp, pngs);
  gp += "set datafile separator whitespace\nset terminal pngcairo size 800,500 noenhanced\nset key noautotitle outside right top\n";
  for (Coords c : R.o.coords)
    for (int which = 0; which < 2; ++which) mu_gp(R, c, which, gp, pngs);
  control_gp(R, gp, pngs);
  std::ofstream(R.dir / "figures.gp") << gp;
  return pngs;
}

// ---- report.md: one function per section ----

// Title, command, record, controller and (one coordinate choice) what
// --coords both adds.
std::string header_md(const SweepReport& R) {
  const GroundMotion& gm = R.gm;
  std::string md = "# Base-isolated building: the sweep of thesis Section 4.5\n\n";
  md += fmt::format("Command: `{}`\n\n", R.info.command);
  md += fmt::format("Record: **{}**{}, dt = {:g} s, {} samples ({:.2f} s); PGA {:.3f} m/s² ({:.3f} g), "
                    "PGV {:.4f} m/s, PGD {:.4f} m (after the baseline correction).\n\n",
                    gm.name, R.info.record_path.empty() ? " (built-in synthetic)" : " (" + R.info.record_path + ")",
                    gm.dt, gm.acc.size(), gm.duration(), R.pga, R.pga / kGravity, R.pgv, R.pgd);
  md += fmt::format("Controller: {}; robust design of Figure 4.3, y_r ≡ 0.\n\n", R.info.controller);
  if (R.o.coords.size() == 1) {
    const char* c = coords_name(R.o.coords[0]);
    const bool rel = R.o.coords[0] == Coords::relative;
    md += fmt::format("Only {} coordinates were run (`--coords {}`): this report has Tables {} and {} and the "
                      "{}-coordinate column of Table 4.8, and Figures {} and 4.11; `--coords both` adds Tables {} and {} "
                      "and Figures {}.\n\n",
                      c, c, rel ? "4.4" : "4.5", rel ? "4.6" : "4.7", c, rel ? "4.5, 4.7, 4.9" : "4.6, 4.8, 4.10",
                      rel ? "4.5" : "4.4", rel ? "4.7" : "4.6", rel ? "4.6, 4.8 and 4.10" : "4.5, 4.7 and 4.9");
  }
  return md;
}

// The setting table, then a line per failed run.
std::string setting_md(const SweepReport& R) {
  const BuildingLoopOptions& b = R.o.base;
  const auto& k = b.k;
  std::string md = "| setting | value |\n|---|---|\n";
  md += fmt::format("| c_i, d_i, g0 | c_1 = c_2 = G, d_1 = d_2 = {}, g0 = G |\n",
                    b.d_rule == DRule::equal ? "G" : "2G (so that d_0 = (Σ 1/d_i)⁻¹ = G)");
  md += fmt::format("| γ, Γ | {:g}, {:g} I |\n| σ_sθ, σ_sρ | {:g}, {:g} |\n", b.gains.gamma, b.gains.Gamma,
                    b.gains.sigma_s_theta, b.gains.sigma_s_rho);
  md += fmt::format("| K-filter k | {:g}, {:g}, {:g}, {:g} |\n", k[0], k[1], k[2], k[3]);
  if (const BuildingRun* ac = R.any_controlled) {
    md += fmt::format("| force unit of the controller | {:g} N (u/m1 of the nominal plant is the controller's u) |\n",
                      ac->u_unit);
    md += fmt::format("| M_θ, M_ρ | {:.6g}, {:.6g} |\n", ac->M_theta, ac->M_rho);
  }
  md += "| θ̂(0), ρ̂(0) | the nominal θ of (4.13) (Tables 4.1–4.2), ρ̂(0) = 1/b̂_2(0) |\n";
  md += fmt::format("| Bouc–Wen n | {:g} |\n", b.plant.iso.n);
  md += fmt::format("| integration | RK4, h = dt / substeps, substeps {} |\n",
                    b.substeps > 0 ? fmt::format("{}", b.substeps)
                                   : fmt::format("automatic (h · λ_fast ≤ {:g}, at least {})", b.h_lambda, b.min_substeps));
  md += "\n";  // the wall time: timing.json
  for (const auto& c : R.cases)
    if (!c.run.ok)
      md += fmt::format("**Run failed**: {} coordinates, {}: {}\n\n", coords_name(c.coords), gain_label(c.gain),
                        c.run.failure);
  return md;
}

// One of Tables 4.4–4.7: peak or RMS norms in coordinates c, beside the
// thesis's (Taft) when given.
std::string norms_table_md(const SweepReport& R, Coords c, bool peak, const char* caption, const ThesisRow* thesis) {
  const Names nm = names_of(c);
  const char* w = peak ? "∞" : "RMS";
  std::string md = fmt::format("### {}\n\n", caption);
  md += fmt::format("| | ‖{0}‖{3} | ‖{1}‖{3} | ‖{2}‖{3} |{4}\n|---|---|---|---|{5}\n", nm.base, nm.structure, nm.drift, w,
                    thesis ? " thesis ‖" + std::string(nm.base) + "‖ | thesis ‖" + nm.structure + "‖ | thesis ‖" +
                                 nm.drift + "‖ |"
                           : "",
                    thesis ? "---|---|---|" : "");
  for (const auto& k : R.cases) {
    if (k.coords != c) continue;
    const BuildingNorms& n = peak ? k.run.peak : k.run.rms;
    std::string row = fmt::format("| {} | {} | {} | {} |", gain_label(k.gain), num(n.base), num(n.structure), num(n.drift));
    if (thesis) {
      const int r = thesis_row(k.gain);
      row += r >= 0 ? fmt::format(" {} | {} | {} |", num(thesis[r].base), num(thesis[r].structure), num(thesis[r].drift))
                    : " | | |";
    }
    md += row + "\n";
  }
  return md + "\n";
}

// Table 4.8: the control effort per gain and coordinate choice.
std::string control_table_md(const SweepReport& R) {
  std::string md = "### Control effort u/m1 (Table 4.8)\n\n| |";
  for (Coords c : R.o.coords) md += fmt::format(" {0} ‖u/m1‖∞ | {0} ‖u/m1‖RMS |", coords_name(c));
  if (R.taft) md += " thesis rel ∞ | thesis rel RMS | thesis abs ∞ | thesis abs RMS |";
  md += "\n|---|";
  for (std::size_t i = 0; i < R.o.coords.size(); ++i) md += "---|---|";
  if (R.taft) md += "---|---|---|---|";
  md += "\n";
  for (double g : R.o.gains) {
    std::string row = fmt::format("| {} |", gain_label(g));
    for (Coords c : R.o.coords)
      for (const auto& k : R.cases)
        if (k.coords == c && k.gain == g) row += fmt::format(" {} | {} |", num(k.run.peak.u_over_m1), num(k.run.rms.u_over_m1));
    if (R.taft) {
      const int r = thesis_row(g);
      row += r > 0 ? fmt::format(" {} | {} | {} | {} |", num(kT48[r - 1][0]), num(kT48[r - 1][1]), num(kT48[r - 1][2]),
                                 num(kT48[r - 1][3]))
                   : " | | | |";
    }
    md += row + "\n";
  }
  return md;
}

// Tables 4.4–4.8.
std::string tables_md(const SweepReport& R) {
  std::string md = "## Tables (the layout of thesis Tables 4.4–4.8; metres, m/s²)\n\n";
  for (Coords c : R.o.coords) {
    const bool rel = c == Coords::relative;
    md += norms_table_md(R, c, true,
                         rel ? "Peak values, relative coordinates (Table 4.4)" : "Peak values, absolute coordinates (Table 4.5)",
                         R.taft ? (rel ? kT44 : kT45) : nullptr);
  }
  for (Coords c : R.o.coords) {
    const bool rel = c == Coords::relative;
    md += norms_table_md(R, c, false,
                         rel ? "RMS values, relative coordinates (Table 4.6)" : "RMS values, absolute coordinates (Table 4.7)",
                         R.taft ? (rel ? kT46 : kT47) : nullptr);
  }
  return md + control_table_md(R);
}

// μ∞ and μRMS (4.18)–(4.19) per coordinate choice.
std::string indices_md(const SweepReport& R) {
  std::string md = "\n## Indices μ∞ and μRMS (4.18)–(4.19), % of the uncontrolled response (Figures 4.7–4.10)\n\n";
  for (Coords c : R.o.coords) {
    const Names nm = names_of(c);
    const SweepCase& u = uncontrolled_of(R.cases, c);
    md += fmt::format("### {} coordinates\n\n| | μ∞ {} | μ∞ {} | μ∞ {} | μ∞ {} | μ∞ {} | μRMS {} | μRMS {} | μRMS {} | μRMS {} | μRMS {} |\n"
                      "|---|---|---|---|---|---|---|---|---|---|---|\n",
                      coords_name(c), nm.base, nm.structure, nm.drift, nm.vbase, nm.vstructure, nm.base, nm.structure,
                      nm.drift, nm.vbase, nm.vstructure);
    for (const auto& k : R.cases) {
      if (k.coords != c || !k.controlled()) continue;
      const MuIndex a = mu(k.run.peak, u.run.peak), r = mu(k.run.rms, u.run.rms);
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", gain_label(k.gain), pct(a.base),
                        pct(a.structure), pct(a.drift), pct(a.base_vel), pct(a.structure_vel), pct(r.base), pct(r.structure),
                        pct(r.drift), pct(r.base_vel), pct(r.structure_vel));
    }
    md += "\n";
  }
  return md;
}

// "mean ± sd [min, max]" of a norm (sci) or of μ (pct).
std::string spread_sci(const Spread& s) {
  if (!std::isfinite(s.mean)) return "—";
  return fmt::format("{:.4e} ± {:.2e} [{:.4e}, {:.4e}]", s.mean, s.sd, s.min, s.max);
}
std::string spread_pct(const Spread& s) {
  if (!std::isfinite(s.mean)) return "—";
  return fmt::format("{:.2f} ± {:.2f} [{:.2f}, {:.2f}]", s.mean, s.sd, s.min, s.max);
}

// The Monte Carlo box.
std::string mc_intervals_md(const MonteCarlo& mc) {
  std::string md = fmt::format("## Monte Carlo over the intervals of Section 4.4.2 ({} draws, seed {})\n\n", mc.draws, mc.seed);
  md += "Each parameter uniform in its interval:\n\n| parameter | interval |\n|---|---|\n";
  const BuildingIntervals& bx = mc.box;
  const std::pair<const char*, Interval> iv[] = {{"m1 [kg]", bx.m1}, {"m2 [kg]", bx.m2}, {"k̄1 [N/m]", bx.k1},
                                                 {"k̄2 [N/m]", bx.k2}, {"c̄1 [N s/m]", bx.c1}, {"c̄2 [N s/m]", bx.c2},
                                                 {"k0 [N/m]", bx.k0}, {"α", bx.alpha}};
  for (const auto& [name, v] : iv) md += fmt::format("| {} | [{:.6g}, {:.6g}] |\n", name, v.lo, v.hi);
  md += "\nEvery table entry as mean ± sd [min, max] over the draws; the controller keeps the nominal design "
        "(θ̂(0), ρ̂(0)) and M_θ, M_ρ of the box.\n\n";
  return md;
}

// The Monte Carlo peak or RMS norms in coordinates c.
std::string mc_norms_md(const MonteCarlo& mc, Coords c, bool peak) {
  const Names nm = names_of(c);
  const char* w = peak ? "∞" : "RMS";
  std::string md = fmt::format("### {} coordinates, {} norms\n\n| | failures | ‖{}‖{} | ‖{}‖{} | ‖{}‖{} | ‖u/m1‖{} |\n|---|---|---|---|---|---|\n",
                               coords_name(c), peak ? "peak" : "RMS", nm.base, w, nm.structure, w, nm.drift, w, w);
  for (const auto& k : mc.cases) {
    if (k.coords != c) continue;
    const SpreadNorms& s = peak ? k.peak : k.rms;
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", gain_label(k.gain), k.failures, spread_sci(s.base),
                      spread_sci(s.structure), spread_sci(s.drift), k.gain > 0 ? spread_sci(s.u_over_m1) : "0");
  }
  return md + "\n";
}

// The Monte Carlo μ∞ and μRMS in coordinates c.
std::string mc_mu_md(const MonteCarlo& mc, Coords c) {
  const Names nm = names_of(c);
  std::string md = fmt::format("### {} coordinates, μ∞ and μRMS [%]\n\n| | μ∞ {} | μ∞ {} | μ∞ {} | μRMS {} | μRMS {} | μRMS {} |\n"
                               "|---|---|---|---|---|---|---|\n",
                               coords_name(c), nm.base, nm.structure, nm.drift, nm.base, nm.structure, nm.drift);
  for (const auto& k : mc.cases)
    if (k.coords == c && k.gain > 0)
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", gain_label(k.gain), spread_pct(k.mu_inf.base),
                        spread_pct(k.mu_inf.structure), spread_pct(k.mu_inf.drift), spread_pct(k.mu_rms.base),
                        spread_pct(k.mu_rms.structure), spread_pct(k.mu_rms.drift));
  return md + "\n";
}

std::string monte_carlo_md(const SweepReport& R) {
  if (!R.mc) return "";
  std::string md = mc_intervals_md(*R.mc);
  for (Coords c : R.o.coords) md += mc_norms_md(*R.mc, c, true) + mc_norms_md(*R.mc, c, false) + mc_mu_md(*R.mc, c);
  return md;
}

// One row per run: substeps, steps, retries, θ̂ and ρ̂ ranges, its CSV.
std::string runs_md(const SweepReport& R) {
  std::string md = "## Runs\n\n| coords | case | ok | substeps | steps | retries | max ‖θ̂‖ | ρ̂ range | time histories |\n"
                   "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < R.cases.size(); ++i) {
    const SweepCase& c = R.cases[i];
    const std::string& csv = R.csv[i];
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", coords_name(c.coords), gain_label(c.gain),
                      c.run.ok ? "yes" : "**no**", c.run.substeps, c.run.steps, c.retries,
                      c.controlled() ? fmt::format("{:.6g}", c.run.theta_hat_norm_max) : "—",
                      c.controlled() ? fmt::format("[{:.4f}, {:.4f}]", c.run.rho_hat_min, c.run.rho_hat_max) : "—",
                      csv.empty() ? "—" : "[" + csv + "](" + csv + ")");
  }
  return md + "\n";
}

// The figures, or why they were not made (plot_msg: gnuplot's failure).
std::string figures_md(const std::vector<std::string>& pngs, bool no_plots, const std::string& plot_msg) {
  if (no_plots) return "Figures: not made (--no-plots); `gnuplot figures.gp` in this directory makes them.\n";
  if (!plot_msg.empty())
    return fmt::format("Figures: not made ({}); `gnuplot figures.gp` in this directory makes them.\n", plot_msg);
  std::string md = "## Figures\n\n";
  for (const auto& p : pngs) md += fmt::format("![{0}]({0})\n\n", p);
  return md;
}

}  // namespace

std::string write_sweep_report(const std::string& dir_s, const GroundMotion& gm, const SweepOptions& o,
                               const std::vector<SweepCase>& cases, const MonteCarlo* mc,
                               const SweepReportInfo& info, bool no_plots) {
  SweepReport R{fs::path(dir_s), gm, o, cases, mc, info, {}, nullptr, false, 0, 0, 0};
  clear_outputs(R.dir);
  R.taft = gm.name.find("TAF") != std::string::npos;
  for (const auto& c : cases)
    if (c.controlled()) {
      R.any_controlled = &c.run;
      break;
    }
  R.pga = peak_of(gm.acc), R.pgv = peak_of(gm.vel), R.pgd = peak_of(gm.disp);
  R.csv = write_case_csvs(R.dir, cases);
  std::ofstream(R.dir / "report.json") << report_json(R).dump(2) << "\n";
  std::ofstream(R.dir / "timing.json") << json{{"sweep_seconds", info.seconds_sweep},
                                               {"monte_carlo_seconds", info.seconds_monte_carlo},
                                               {"threads", info.threads}}
                                              .dump(2)
                                       << "\n";
  write_figure_data(R);
  const std::vector<std::string> pngs = write_figures_gp(R);
  const std::string plot_msg = no_plots ? "" : run_gnuplot((R.dir / "figures.gp").string());
  std::ofstream(R.dir / "report.md") << header_md(R) + setting_md(R) + tables_md(R) + indices_md(R) + monte_carlo_md(R) +
                                            runs_md(R) + figures_md(pngs, no_plots, plot_msg);
  return plot_msg;
}

}  // namespace tfgen::rt

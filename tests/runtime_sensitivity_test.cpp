// The sensitivity report (thesis Section 5.3, issue 4): Dx(t) of
// `tfsim --report sensitivity` recomputed from trajectory.csv by a separate
// path, the contract of report.json, the verdict per κ and the summary of
// report.md, the high-precision law against exact rational arithmetic,
// ν_{1,J}(t) against the closed form of `tfgen --format json`, and the
// ordering of Tables 5.1/5.2.
#include "case_n3_m0_a0.hpp"
#include "case_n4_m2.hpp"

#include "tfloop/closed_loop.hpp"
#include "tf/design.hpp"
#include "emit/evaluate.hpp"
#include "report/fp_error.hpp"
#include "tfloop/options.hpp"
#include "report/sensitivity.hpp"
#include "tfloop/simulate.hpp"
#include "report/thesis_ch5.hpp"

#include <catch2/catch.hpp>
#include <cln/dfloat.h>
#include <cln/rational.h>
#include <cln/real.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace tfgen::rt;

namespace {

struct Csv {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end()) FAIL("no column " << name);
    return static_cast<int>(it - head.begin());
  }
};

// Numbers are shortest round-trip: strtod gives back the very doubles.
Csv read_csv(const fs::path& path) {
  std::ifstream f(path);
  REQUIRE(f);
  Csv c;
  std::string line, cell;
  std::getline(f, line);
  for (std::istringstream s(line); std::getline(s, cell, ',');) c.head.push_back(cell);
  while (std::getline(f, line)) {
    std::vector<double> row;
    for (std::istringstream s(line); std::getline(s, cell, ',');) row.push_back(std::strtod(cell.c_str(), nullptr));
    REQUIRE(row.size() == c.head.size());
    c.rows.push_back(std::move(row));
  }
  return c;
}

json read_json(const fs::path& path) {
  std::ifstream f(path);
  REQUIRE(f);
  return json::parse(f);
}

// Removed when the test process ends.
struct TempDir {
  fs::path path;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// `tfsim ARGS --report sensitivity --eps 1e-7 --quiet` into a fresh DIR
// with the tests' compile cache; returns tfsim's exit status.
int tfsim_report(const fs::path& dir, const std::string& args) {
  fs::remove_all(dir);
  const std::string cmd = std::string("'") + TFGEN_TFSIM + "' " + args +
                          " --report sensitivity --eps 1e-7 --quiet --cache '" TFGEN_TEST_CACHE "' --out '" +
                          dir.string() + "' 2>/dev/null";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A report made once per test process (tag names its directory).
fs::path cached_report(const std::string& tag, const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("tfgen_sensitivity_test_" + tag + std::to_string(::getpid()));
  if (tfsim_report(dir, args) != 0) throw std::runtime_error("failed: tfsim " + args);
  return dir;
}

// The command, run once per test process; figures off
// (tests/tfsim_cli.sh checks them).
fs::path run_report() {
  static const TempDir out{cached_report(
      "", "--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=0.5,2 --t-end 4 --no-plots")};
  return out.path;
}

// `tfsim --report sensitivity` with K(s) = (s + 1)^3, k = (3, 3, 1), at
// κ = 0.5 only: no input passes the 1 % limit (docs/sensitivity.md), the
// one safe κ of the docs' runs.
fs::path run_report_k331() {
  static const TempDir out{cached_report(
      "k331_", "--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --k 3,3,1 --gains kappa=0.5 --t-end 4 --no-plots")};
  return out.path;
}

std::string read_text(const fs::path& path) {
  std::ifstream f(path);
  REQUIRE(f);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// The parameter vector of case_n3_m0_a0 from a run's summary.json.
std::vector<double> params_of(const json& sum) {
  const json& g = sum["gains"];
  std::map<std::string, double> by_name{{"gamma", g["gamma"].get<double>()},
                                        {"sgn_b", sum["plant"]["theta"]["b0"].get<double>() > 0 ? 1.0 : -1.0}};
  for (int i = 0; i < 3; ++i) {
    const std::string s = "[" + std::to_string(i + 1) + "]";
    by_name["k" + s] = g["k"][i];
    by_name["c" + s] = g["c"][i];
    by_name["d" + s] = g["d"][i];
    for (int j = 0; j < 3; ++j) by_name["Gamma" + s + "[" + std::to_string(j + 1) + "]"] = g["Gamma"][i][j];
  }
  std::vector<double> par;
  for (const char* name : case_n3_m0_a0::PAR_NAMES) par.push_back(by_name.at(name));
  return par;
}

// max_t Dx on Chapter 5's loop (a0 = 0 known, a2 = b0 = 1), t ∈ [0, 4],
// ε = 1e-7, adaptive integrator; slots in sensitivity_slots order.
std::pair<std::vector<std::string>, std::vector<double>> chapter5_max_D(const char* k_text, const char* plant_text,
                                                                        double kappa) {
  const Controller ctl = TFGEN_LINKED_CONTROLLER(case_n3_m0_a0);
  const Eigen::VectorXd k = *k_text ? parse_filter_gains(k_text, 3) : default_filter_gains(3);
  Reference ref;
  ref.D = thesis_reference_filter(3);
  ref.r = parse_signal("step");
  ClosedLoop loop(ctl, parse_plant(plant_text, 3, 0, {{3, 0.0}}), {0, 1, 2}, kappa_gains(k, 3, 3, kappa), ref);
  SensitivityRecorder rec(loop, 1e-7);
  SimOptions so;  // adaptive: κ = 2 is too stiff for RK4 at dt = 1e-3
  so.t_end = 4.0;
  const SimResult res = simulate(loop, loop.default_state(), so, [&](const double* s, const Signals& g) { rec.add(s, g.t); });
  REQUIRE(res.finished);
  return {rec.slots(), rec.max_D()};
}

}  // namespace

TEST_CASE("sensitivity report: Dx of tfsim equals |u - u~_x| / max|u| recomputed from trajectory.csv",
          "[runtime][sensitivity]") {
  const fs::path out = run_report();
  const json report = read_json(out / "report.json");
  for (const char* run : {"kappa_0.5", "kappa_2"}) {
    SECTION(run) {
      const Csv traj = read_csv(out / run / "trajectory.csv"), sens = read_csv(out / run / "sensitivity.csv");
      const std::vector<double> par = params_of(read_json(out / run / "summary.json"));
      REQUIRE(traj.rows.size() == sens.rows.size());
      // The law's inputs by slot name: "yr[0]" is trajectory.csv's "yr".
      std::vector<int> from;
      for (const std::string name : case_n3_m0_a0::IN_NAMES) from.push_back(traj.col(name == "yr[0]" ? "yr" : name));
      std::vector<std::string> slots;
      for (const std::string& h : sens.head)
        if (h.rfind("D[", 0) == 0) slots.push_back(h.substr(2, h.size() - 3));
      CHECK(slots.size() == 11);  // y, eta[1..3], lambda[1..3], theta_hat[1..3], rho_hat
      double in[case_n3_m0_a0::N_IN], o[case_n3_m0_a0::N_OUT];
      std::vector<double> u;
      std::vector<std::vector<double>> delta(slots.size());
      for (const auto& row : traj.rows) {
        for (int i = 0; i < case_n3_m0_a0::N_IN; ++i) in[i] = row[from[i]];
        case_n3_m0_a0::eval(in, par.data(), o);
        u.push_back(o[0]);
        for (std::size_t j = 0; j < slots.size(); ++j) {
          const int s = static_cast<int>(std::find(std::begin(case_n3_m0_a0::IN_NAMES), std::end(case_n3_m0_a0::IN_NAMES), slots[j]) -
                                         std::begin(case_n3_m0_a0::IN_NAMES));
          REQUIRE(s < case_n3_m0_a0::N_IN);
          const double x = in[s];
          in[s] = x + 1e-7;
          case_n3_m0_a0::eval(in, par.data(), o);
          in[s] = x;
          delta[j].push_back(std::fabs(u.back() - o[0]));
        }
      }
      double max_u = 0;
      for (double v : u) max_u = std::max(max_u, std::fabs(v));
      double worst = 0;
      for (std::size_t k = 0; k < u.size(); ++k) {
        CHECK(u[k] == traj.rows[k][traj.col("u")]);  // the run's own u
        CHECK(u[k] == sens.rows[k][sens.col("u")]);
        for (std::size_t j = 0; j < slots.size(); ++j) {
          const double D = delta[j][k] / max_u, got = sens.rows[k][sens.col("D[" + slots[j] + "]")];
          worst = std::max(worst, std::fabs(got - D) / std::max(D, 1e-300));
        }
      }
      INFO("largest relative difference " << worst);
      CHECK(worst <= 1e-9);
    }
  }
}

TEST_CASE("sensitivity report: report.json has the contract's runs", "[runtime][sensitivity]") {
  const json r = read_json(run_report() / "report.json");
  REQUIRE(r["runs"].size() == 2);
  const std::vector<std::string> slots{"y", "eta[1]", "eta[2]", "eta[3]", "lambda[1]", "lambda[2]",
                                       "lambda[3]", "theta_hat[1]", "theta_hat[2]", "theta_hat[3]", "rho_hat"};
  for (std::size_t i = 0; i < 2; ++i) {
    const json& run = r["runs"][i];
    for (const char* key : {"kappa", "plant", "k", "eps", "max_abs_u", "max_D"}) CHECK(run.contains(key));
    CHECK(run["kappa"] == (i == 0 ? 0.5 : 2.0));
    CHECK(run["plant"] == json{{"b0", 1.0}, {"a2", 1.0}, {"a1", 5.0}});
    CHECK(run["k"] == json{12.0, 48.0, 64.0});  // K(s) = (s + 4)^3
    CHECK(run["eps"] == 1e-7);
    CHECK(run["max_abs_u"].get<double>() > 0);
    CHECK(run["max_D"].size() == slots.size());
    for (const auto& s : slots) CHECK(run["max_D"][s].get<double>() >= 0);
    CHECK(run["fp_error"]["measured"].get<double>() > 0);
    CHECK(run["fp_error"]["predicted"].get<double>() > 0);
  }
  // (5.20) with the generated ν_ij reproduces the measured |u − ũ_x| (the
  // symbolic and the numerical side agree; measured: 2e-11).
  REQUIRE(r["sensitivity"]["available"] == true);
  REQUIRE(r["sensitivity"]["code"].contains("header"));
  CHECK(r["sensitivity"]["I"] == 9);  // (5.20) for η_1: ε^1..ε^9, κ^0..κ^12
  CHECK(r["sensitivity"]["J"] == 12);
  for (const auto& run : r["runs"]) {
    INFO("kappa " << run["kappa"]);
    CHECK(run["model_check"]["relative"].get<double>() < 1e-6);
    CHECK(run["nu_1_J"]["max_abs"].get<double>() > 0);
  }
}

TEST_CASE("Tables 5.1 and 5.2: eta[1] is the most sensitive input and max D eta[1] grows > 100x from kappa 0.5 to 2",
          "[runtime][sensitivity][table5.1]") {
  for (const char* k_text : {"", "3,3,1"}) {
    for (const char* plant_text : {"b0=1,a2=1,a1=5", "b0=1,a2=1,a1=-1"}) {
      std::map<double, std::vector<double>> maxD;
      std::vector<std::string> slots;
      for (double kappa : {0.5, 2.0}) std::tie(slots, maxD[kappa]) = chapter5_max_D(k_text, plant_text, kappa);
      const std::size_t eta1 = std::find(slots.begin(), slots.end(), "eta[1]") - slots.begin();
      std::ostringstream table;
      for (std::size_t i = 0; i < slots.size(); ++i) table << slots[i] << ": " << maxD[0.5][i] << ", " << maxD[2.0][i] << "\n";
      INFO("k = " << (*k_text ? k_text : "12,48,64") << ", plant " << plant_text << ", max Dx (kappa 0.5, 2):\n" << table.str());
      for (double kappa : {0.5, 2.0})
        CHECK(std::max_element(maxD[kappa].begin(), maxD[kappa].end()) - maxD[kappa].begin() == static_cast<long>(eta1));
      CHECK(maxD[2.0][eta1] > 100 * maxD[0.5][eta1]);
    }
  }
}

TEST_CASE("with the thesis's filter gains k = (12.26, 62.5, 135), Tables 5.1 and 5.2 are reproduced within 5 %",
          "[runtime][sensitivity][table5.1]") {
  // k is the fit of (5.21) in tests/sensitivity_test.cpp (the thesis does
  // not state it). Every one of the 44 entries agrees within 5 % (measured:
  // within 1 % but Dη_1 at κ = 0.5, 2.8 % and 2.9 % above the thesis).
  for (const auto& [plant_text, table] : {std::pair{"b0=1,a2=1,a1=5", thesis::kTable51},
                                          std::pair{"b0=1,a2=1,a1=-1", thesis::kTable52}}) {
    for (double kappa : {0.5, 2.0}) {
      const auto [slots, maxD] = chapter5_max_D("12.26,62.5,135", plant_text, kappa);
      for (const thesis::MaxD* t = table; t != table + std::size(thesis::kTable51); ++t) {
        const double ours = maxD[std::find(slots.begin(), slots.end(), t->slot) - slots.begin()];
        const double theirs = kappa == 0.5 ? t->kappa_05 : t->kappa_2;
        INFO(plant_text << ", kappa " << kappa << ", " << t->slot << ": " << ours << " (thesis " << theirs << ")");
        CHECK(std::fabs(ours / theirs - 1) < 0.05);
      }
    }
  }
}

TEST_CASE("sensitivity report: the stable and the unstable plant in one report", "[runtime][sensitivity][plants]") {
  // --plant twice: one run per (plant, κ) in OUT/plant_P/kappa_K, every run
  // with its own plant in report.json, and per plant its Table 5.1/5.2-style
  // maxima, verdicts and figures against κ in report.md.
  const fs::path dir = fs::temp_directory_path() / ("tfgen_sensitivity_plants_" + std::to_string(::getpid()));
  const TempDir guard{dir};
  REQUIRE(tfsim_report(dir, "--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --plant b0=1,a2=1,a1=-1"
                            " --k 12.26,62.5,135 --gains kappa=0.5,2 --t-end 1") == 0);
  const json r = read_json(dir / "report.json");
  REQUIRE(r["plants"].size() == 2);
  CHECK(r["plant"].is_null());
  REQUIRE(r["runs"].size() == 4);
  const char* dirs[] = {"plant_1/kappa_0.5", "plant_1/kappa_2", "plant_2/kappa_0.5", "plant_2/kappa_2"};
  const double a1[] = {5, 5, -1, -1}, kappa[] = {0.5, 2, 0.5, 2};
  for (int i = 0; i < 4; ++i) {
    const json& run = r["runs"][i];
    INFO(dirs[i]);
    CHECK(run["dir"] == dirs[i]);
    CHECK(run["plant"]["a1"] == a1[i]);
    CHECK(run["kappa"] == kappa[i]);
    CHECK(fs::exists(dir / dirs[i] / "sensitivity.csv"));
    CHECK(run["max_D"]["eta[1]"].get<double>() > 0);
  }
  // The two plants differ (Tables 5.1 and 5.2 are not the same numbers).
  CHECK(r["runs"][0]["max_D"]["eta[1]"] != r["runs"][2]["max_D"]["eta[1]"]);
  for (const char* f : {"plant_1/max_D_kappa.png", "plant_2/fp_error_kappa.png"}) {
    INFO(f);
    CHECK(std::find(r["figures"].begin(), r["figures"].end(), json(f)) != r["figures"].end());
    CHECK(fs::file_size(dir / f) > 1000);
  }
  const std::string md = read_text(dir / "report.md");
  CHECK(md.find("# plant_1: b0 = 1, a2 = 1, a1 = 5") != std::string::npos);
  CHECK(md.find("# plant_2: b0 = 1, a2 = 1, a1 = -1") != std::string::npos);
  CHECK(md.find("| thesis Table 5.1 (t ∈ [0, 4]), κ = 0.5 |") != std::string::npos);
  CHECK(md.find("| thesis Table 5.2 (t ∈ [0, 4]), κ = 0.5 |") != std::string::npos);
  CHECK(md.find("](plant_2/kappa_2/sensitivity.png)") != std::string::npos);
  // One analysis for all plants needs one sign of b_m.
  CHECK(tfsim_report(dir / "bad", "--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --plant b0=-1,a2=1,a1=5"
                                  " --t-end 0.1 --no-plots") == 2);
}

TEST_CASE("sensitivity report: one verdict per kappa from both criteria", "[runtime][sensitivity][verdict]") {
  const json r = read_json(run_report() / "report.json");
  const double unsafe_D = r["criteria"]["unsafe_D"], marginal_D = r["criteria"]["marginal_D"],
               safe_error = r["criteria"]["safe_error"];
  CHECK(unsafe_D == 1e-1);
  CHECK(marginal_D == 1e-2);
  CHECK(safe_error == 1e-6);
  REQUIRE(r["runs"].size() == 2);
  for (const auto& run : r["runs"]) {
    INFO("kappa " << run["kappa"]);
    // The separate criteria, recomputed from the run's own numbers.
    std::set<std::string> over, between, listed, listed_marginal;
    for (const auto& [x, v] : run["max_D"].items()) {
      if (v.get<double>() > unsafe_D) over.insert(x);
      else if (v.get<double>() > marginal_D) between.insert(x);
    }
    for (const auto& x : run["unsafe_inputs"]) listed.insert(x.get<std::string>());
    for (const auto& x : run["marginal_inputs"]) listed_marginal.insert(x.get<std::string>());
    CHECK(listed == over);
    CHECK(listed_marginal == between);
    const bool rounding = run["rounding_criterion"].get<double>() < safe_error &&
                          run["fp_error"]["measured"].get<double>() < safe_error;
    CHECK(run["rounding_safe"] == rounding);
    // The one verdict combines them.
    const bool safe = over.empty() && rounding && run["status"] == "ok";
    CHECK(run["safe"] == safe);
    CHECK(run["not_safe_because"].empty() == safe);
    CHECK(run["verdict"] == (!safe ? "not safe" : between.empty() ? "safe" : "marginal"));
  }
  // κ = 2 on the thesis's plant: rounding is fine, but an error of ε in
  // η_1, η_2, η_3 moves u by more than 10 % of max|u| (Dη_1 = 65): not safe.
  const json& k2 = r["runs"][1];
  REQUIRE(k2["kappa"] == 2.0);
  CHECK(k2["safe"] == false);
  CHECK(k2["verdict"] == "not safe");
  CHECK(k2["rounding_safe"] == true);
  CHECK(k2["unsafe_inputs"] == json{"eta[1]", "eta[2]", "eta[3]"});
  CHECK(k2["marginal_inputs"] == json{"y", "lambda[1]", "lambda[2]"});
  // κ = 0.5: no input past 10 %, but η_1 (Dη_1 = 0.086) and η_2 (0.014)
  // past 1 %: marginal, which the thesis calls harmless.
  const json& k05 = r["runs"][0];
  REQUIRE(k05["kappa"] == 0.5);
  CHECK(k05["rounding_safe"] == true);
  CHECK(k05["unsafe_inputs"].empty());
  CHECK(k05["marginal_inputs"] == json{"eta[1]", "eta[2]"});
  CHECK(k05["safe"] == true);
  CHECK(k05["verdict"] == "marginal");

  // With k = (3, 3, 1), κ = 0.5 has no input past 1 % (max Dx 1.6e-5): safe.
  const json r331 = read_json(run_report_k331() / "report.json");
  REQUIRE(r331["runs"].size() == 1);
  const json& s = r331["runs"][0];
  CHECK(s["kappa"] == 0.5);
  CHECK(s["unsafe_inputs"].empty());
  CHECK(s["marginal_inputs"].empty());
  CHECK(s["rounding_safe"] == true);
  CHECK(s["safe"] == true);
  CHECK(s["verdict"] == "safe");
  CHECK(s["not_safe_because"].empty());
}

TEST_CASE("sensitivity report: report.md states the verdict and a plain-language summary", "[runtime][sensitivity][verdict]") {
  const std::string md = read_text(run_report() / "report.md");
  const auto contains = [&](const std::string& text) {
    INFO("report.md lacks: " << text);
    CHECK(md.find(text) != std::string::npos);
  };
  contains("## Summary");
  contains("- κ = 0.5: marginal: no input is unsafe;");
  contains("- κ = 2: not safe: unsafe inputs: eta[1], eta[2], eta[3];");
  // The paragraph, generated from the numbers.
  const std::size_t at = md.find("In plain words: ");
  REQUIRE(at != std::string::npos);
  const std::string para = md.substr(at, md.find("\n\n", at) - at);
  INFO(para);
  CHECK(para.find("eta[1] amplifies numerical error the most in every run") != std::string::npos);
  CHECK(para.find("none at κ = 0.5; 3 at κ = 2 (eta[1], eta[2], eta[3])") != std::string::npos);
  CHECK(para.find("Marginal (between 1 % and 10 %): κ = 0.5 (eta[1], eta[2])") != std::string::npos);
  CHECK(para.find("Rounding inside the double-precision law is not the problem") != std::string::npos);
  CHECK(para.find("Safe (no input past the limit and rounding below 1e-06): κ = 0.5 (marginal)") != std::string::npos);
  CHECK(para.find("not safe: κ = 2 (3 input(s) past the limit") != std::string::npos);
  // The old verdict, "safe" by the rounding criterion alone, is gone.
  CHECK(md.find("Safe κ by the machine-precision criterion") == std::string::npos);

  const std::string md331 = read_text(run_report_k331() / "report.md");
  CHECK(md331.find("- κ = 0.5: safe: no input is unsafe;") != std::string::npos);
  CHECK(md331.find("Safe (no input past the limit and rounding below 1e-06): κ = 0.5.") != std::string::npos);
}

namespace {

// report.json without what differs between two runs of one setting: the
// command line, the output directory and the wall times.
json comparable(json r, const fs::path& dir) {
  r.erase("command");
  std::string text = json(r).dump();
  for (std::size_t at; (at = text.find(dir.string())) != std::string::npos;) text.replace(at, dir.string().size(), "OUT");
  json c = json::parse(text);
  c["sensitivity"].erase("seconds");
  return c;
}

// report.md without its "Made by `COMMAND`" line.
std::string without_command(const std::string& md) {
  const std::size_t at = md.find("Made by `");
  REQUIRE(at != std::string::npos);
  return md.substr(0, at) + md.substr(md.find('\n', at));
}

}  // namespace

TEST_CASE("sensitivity report: a kappa whose run did not finish gets no verdict, and the report says why",
          "[runtime][sensitivity][verdict][diverged]") {
  const fs::path dir = fs::temp_directory_path() / ("tfgen_sensitivity_diverged_" + std::to_string(::getpid()));
  const TempDir guard{dir};
  SECTION("the issue's run: RK4 at dt = 2.9e-3 diverges at t = 0.35 s at kappa = 0.5") {
    REQUIRE(tfsim_report(dir, "--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=0.5 --integrator rk4"
                              " --dt 2.9e-3 --sample 0.0029 --t-end 1 --no-plots") == 1);
    const json r = read_json(dir / "report.json");
    REQUIRE(r["runs"].size() == 1);
    const json& run = r["runs"][0];
    CHECK(run["status"] == "diverged");
    CHECK(run["verdict"] == "did not finish");
    for (const char* k : {"safe", "rounding_safe", "unsafe_inputs", "marginal_inputs", "not_safe_because"}) {
      INFO(k);
      CHECK(run[k].is_null());
    }
    CHECK(run["divergence"]["signal"] == "u");
    CHECK(std::fabs(run["divergence"]["t"].get<double>() - 0.35) < 0.01);
    const std::string message = run["divergence"]["message"];
    CHECK(message.find("exceeds the bound") != std::string::npos);
    const std::string md = read_text(dir / "report.md");
    INFO(md);
    CHECK(md.find("- κ = 0.5: did not finish: " + message + "; no verdict.") != std::string::npos);
    CHECK(md.find("In plain words: no run finished, so there is no verdict: κ = 0.5 (" + message + ").") != std::string::npos);
    CHECK(md.find("| κ = 0.5 (did not finish) | — | — | — | no verdict |") != std::string::npos);
    // None of the old verdicts on the partial run.
    for (const char* claim : {"moves u by", "rounding safe", "not safe", "marginal:", "grows", "| yes |"}) {
      INFO(claim);
      CHECK(md.find(std::string("- κ = 0.5: ") + claim) == std::string::npos);
      CHECK(md.find(std::string("In plain words: ") + claim) == std::string::npos);
    }
    CHECK(md.find("in it alone moves u by") == std::string::npos);  // the plain-words claim, not the criteria
    CHECK(md.find("grows") == std::string::npos);
  }
  SECTION("kappa = 2 diverges under RK4 at dt = 1e-3, kappa = 0.5 finishes: verdicts only for kappa = 0.5") {
    REQUIRE(tfsim_report(dir, "--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=2,0.5 --integrator rk4"
                              " --dt 1e-3 --sample 0.01 --t-end 1 --no-plots") == 1);
    const json r = read_json(dir / "report.json");
    REQUIRE(r["runs"].size() == 2);
    CHECK(r["runs"][0]["kappa"] == 0.5);
    CHECK(r["runs"][0]["status"] == "ok");
    CHECK(r["runs"][0]["safe"].is_boolean());
    const json& k2 = r["runs"][1];
    CHECK(k2["kappa"] == 2.0);
    CHECK(k2["verdict"] == "did not finish");
    CHECK(k2["safe"].is_null());
    const std::string message = k2["divergence"]["message"];
    const std::string md = read_text(dir / "report.md");
    INFO(md);
    CHECK(md.find("- κ = 2: did not finish: " + message + "; no verdict.") != std::string::npos);
    CHECK(md.find("Did not finish, so no verdict: κ = 2 (" + message + ").") != std::string::npos);
    CHECK(md.find("| x | κ = 0.5 | κ = 2 (did not finish) |") != std::string::npos);
    // No growth between a finished and an unfinished run; no claim about "every κ tried".
    CHECK(md.find("grows") == std::string::npos);
    CHECK(md.find("every κ tried") == std::string::npos);
    CHECK(md.find("at κ = 2") == std::string::npos);
    // The data against κ: the finished run only.
    const Csv sweep = read_csv(dir / "kappa_sweep.csv");
    REQUIRE(sweep.rows.size() == 1);
    CHECK(sweep.rows[0][0] == 0.5);
  }
}

TEST_CASE("sensitivity report: kappa sorted ascending whatever the order of --gains", "[runtime][sensitivity]") {
  const fs::path dir = fs::temp_directory_path() / ("tfgen_sensitivity_order_" + std::to_string(::getpid()));
  const TempDir guard{dir};
  const std::string args = "--n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --t-end 1 --no-plots --gains kappa=";
  REQUIRE(tfsim_report(dir / "up", args + "0.5,2") == 0);
  REQUIRE(tfsim_report(dir / "down", args + "2,0.5") == 0);
  const json up = read_json(dir / "up" / "report.json"), down = read_json(dir / "down" / "report.json");
  CHECK(down["runs"][0]["kappa"] == 0.5);
  CHECK(down["runs"][1]["kappa"] == 2.0);
  CHECK(comparable(down, dir / "down") == comparable(up, dir / "up"));
  const std::string md_up = read_text(dir / "up" / "report.md"), md_down = read_text(dir / "down" / "report.md");
  CHECK(without_command(md_down) == without_command(md_up));
  // The growth from the smallest κ up (> 1), beside the thesis's κ = 0.5 column the κ = 0.5 run.
  CHECK(md_down.find("- From κ = 0.5 to κ = 2, max Deta[1] grows ") != std::string::npos);
  CHECK(md_down.find("| x | κ = 0.5 | κ = 2 | thesis Table 5.1 (t ∈ [0, 4]), κ = 0.5 |") != std::string::npos);
  CHECK(read_text(dir / "down" / "kappa_sweep.csv") == read_text(dir / "up" / "kappa_sweep.csv"));
}

TEST_CASE("sensitivity report: --no-plots skips the PNGs only, kappa_sweep.csv is written", "[runtime][sensitivity]") {
  const fs::path out = run_report();  // --gains kappa=0.5,2 --no-plots
  const Csv sweep = read_csv(out / "kappa_sweep.csv");
  REQUIRE(sweep.rows.size() == 2);
  CHECK(sweep.rows[0][0] == 0.5);
  CHECK(sweep.rows[1][0] == 2.0);
  const json r = read_json(out / "report.json");
  CHECK(sweep.rows[1][sweep.col("D[eta[1]]")] == r["runs"][1]["max_D"]["eta[1]"].get<double>());
  CHECK(fs::exists(out / "report.gp"));
  for (const char* run : {"kappa_0.5", "kappa_2"}) {
    INFO(run);
    for (const char* f : {"sensitivity.csv", "fp_error.csv", "trajectory.csv", "summary.json", "sensitivity.gp"})
      CHECK(fs::exists(out / run / f));
  }
  CHECK(r["figures"].empty());
  for (const auto& e : fs::recursive_directory_iterator(out)) CHECK(e.path().extension() != ".png");
}

namespace {

// The law's u in exact rational arithmetic from a freshly derived design,
// with the slots mapped by Layout (not by the controller's names).
void check_high_precision_law(const char* what, int n, int rho, const char* known, const tfgen::rt::Controller& ctl,
                              int points) {
  const tfgen::Spec spec = tfgen::make_spec(n, rho, known, tfgen::DesignKind::Ideal, "");
  const HighPrecisionLaw hp(spec, ctl);
  const auto design = tfgen::derive(spec);
  const tfgen::Layout& L = design->layout;
  REQUIRE(L.in.size() == ctl.in.size());
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 1.5), kd(1.0, 3.0);
  double worst_u = 0, worst_err = 0, worst_rel = 0;
  for (int p = 0; p < points; ++p) {
    std::vector<double> in(L.in.size()), par(L.par.size());
    for (auto& x : in) x = u(rng);
    in[L.rho_hat()] = pos(rng);
    for (int i = 1; i <= L.n; ++i) par[L.slot(L.k(i))] = kd(rng);
    for (int i = 1; i <= L.rho; ++i) par[L.slot(L.c(i))] = pos(rng), par[L.slot(L.d(i))] = pos(rng);
    for (int i = 1; i <= L.q; ++i)
      for (int j = 1; j <= L.q; ++j) par[L.slot(L.Gamma(i, j))] = i == j ? pos(rng) : 0.0;
    par[L.slot(L.gamma())] = pos(rng);
    par[L.slot(L.sgn_b())] = u(rng) < 0 ? -1.0 : 1.0;
    // The controller's vectors, by name.
    std::vector<double> cin(ctl.in.size()), cpar(ctl.par.size()), out(ctl.out.size());
    for (std::size_t i = 0; i < L.in.size(); ++i) cin[ctl.in_slot(L.in[i])] = in[i];
    for (std::size_t i = 0; i < L.par.size(); ++i) cpar[ctl.par_slot(L.par[i])] = par[i];
    ctl.eval(cin.data(), cpar.data(), out.data());
    const double u_double = out[ctl.out_slot("u")];
    const cln::cl_RA exact = tfgen::evaluate<cln::cl_RA>(
        *design->dag, {design->u.id()},
        [&](std::uint32_t v) { return cln::rational(cln::cl_DF(L.is_input(v) ? in[L.slot(v)] : par[L.slot(v)])); },
        [](const tfgen::Rational& r) { return r; })[0];
    const double ue = cln::double_approx(exact);
    const double err_exact = cln::double_approx(cln::abs(cln::rational(cln::cl_DF(u_double)) - exact));
    const HighPrecisionLaw::Value v = hp.eval(cin.data(), cpar.data(), u_double);
    REQUIRE(std::isfinite(ue));
    worst_u = std::max(worst_u, std::fabs(v.u - ue) / std::max(std::fabs(ue), 1e-300));
    worst_err = std::max(worst_err, std::fabs(v.abs_err - err_exact) / std::max(err_exact, 1e-300));
    worst_rel = std::max(worst_rel, err_exact / std::max(std::fabs(ue), 1e-300));
  }
  INFO(what << ": worst |u_hp - u_exact| / |u_exact| = " << worst_u << ", worst relative error of abs_err = " << worst_err
            << ", worst |u_double - u_exact| / |u_exact| = " << worst_rel);
  // Measured: 0 and 0 (both cases); 2.0e-14 (n = 3) and 1.6e-13 (n = 4).
  CHECK(worst_u <= 2.3e-16);   // u_exact rounded to double: at most 1 ulp apart
  CHECK(worst_err <= 1e-14);   // |u_double − u_exact| from 60 digits agrees with the exact one
  CHECK(worst_rel < 1e-10);    // the double eval is accurate at these points
  CHECK(worst_rel > 0);        // and not identical: the comparison sees rounding
}

}  // namespace

TEST_CASE("HighPrecisionLaw (CLN, 60 digits) agrees with the law in exact rational arithmetic at seeded points",
          "[runtime][sensitivity][fp_error]") {
  check_high_precision_law("n = rho = 3, a0 known", 3, 3, "a0=0", TFGEN_LINKED_CONTROLLER(case_n3_m0_a0), 40);
  check_high_precision_law("n = 4, m = 2", 4, 2, "", TFGEN_LINKED_CONTROLLER(case_n4_m2), 20);
}

TEST_CASE("sensitivity report: the measured rounding error along the run and the eps-model's prediction",
          "[runtime][sensitivity][fp_error]") {
  const fs::path out = run_report();
  const json r = read_json(out / "report.json");
  REQUIRE(r["runs"].size() == 2);
  for (const auto& run : r["runs"]) {
    const json& f = run["fp_error"];
    const double meas = f["measured"], pred = f["predicted"];
    INFO("kappa " << run["kappa"] << ": measured " << meas << ", predicted " << pred << ", ratio " << pred / meas);
    CHECK(meas > 0);
    CHECK(meas < 1e-8);  // measured: 9.4e-13 (κ = 0.5), 7.7e-10 (κ = 2) of max|u|
    // The ε-model's pred = max_t Σ_x Dx |x| 2^-53 / ε over-predicts the
    // measured error: by 6.1x (κ = 0.5) and 4.6x (κ = 2) here, 1.8x to 6.1x
    // over the 17 runs of scripts/sensitivity_report.sh. [1, 20] keeps a
    // margin of 1.8x below and 3.3x above what was measured.
    CHECK(pred / meas >= 1.0);
    CHECK(pred / meas <= 20.0);
    CHECK(f["samples"] == run["samples"]);  // t_end 4 s: CLN at every sample
    // fp_error.csv: err = |u − u_exact| / max|u| row by row, its max the
    // reported one, and u the run's own.
    const std::string dir = run["dir"];
    const Csv csv = read_csv(out / dir / "fp_error.csv"), sens = read_csv(out / dir / "sensitivity.csv");
    REQUIRE(csv.rows.size() == sens.rows.size());
    double worst = 0, mx = 0;
    for (std::size_t k = 0; k < csv.rows.size(); ++k) {
      const auto& row = csv.rows[k];
      CHECK(row[csv.col("u")] == sens.rows[k][sens.col("u")]);
      const double err = std::fabs(row[csv.col("u")] - row[csv.col("u_exact")]) / run["max_abs_u"].get<double>();
      // u_exact is rounded to double: err is exact only to about 1 ulp of u.
      worst = std::max(worst, std::fabs(err - row[csv.col("err")]));
      mx = std::max(mx, row[csv.col("err")]);
    }
    CHECK(worst <= 4e-16 * 30);  // max|u| ≈ 28: 1 ulp of u relative to max|u|
    CHECK(mx == meas);
  }
}

TEST_CASE("sensitivity report: nu_1_J(t) equals the closed form of tfgen --format json at every sample",
          "[runtime][sensitivity][nu]") {
  const fs::path out = run_report();
  const json r = read_json(out / "report.json");
  // The closed form from the generator's command line, for the run's k.
  const fs::path gen = out / "tfgen_closed_form";
  const std::string cmd = std::string("'") + TFGEN_TFGEN +
                          "' --n 3 --rho 3 --known a0=0 --sensitivity eta1 --k 12,48,64 --format json --out '" +
                          gen.string() + "' > '" + (out / "closed_form.json").string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const json cf = read_json(out / "closed_form.json");
  CHECK(cf["input"] == "eta[1]");
  CHECK(cf["k"] == r["runs"][0]["k"]);
  REQUIRE(cf["leading"]["j"] == 12);
  REQUIRE(cf["leading"]["terms"].size() == 12);
  for (const char* run : {"kappa_0.5", "kappa_2"}) {
    const Csv traj = read_csv(out / run / "trajectory.csv"), sens = read_csv(out / run / "sensitivity.csv");
    REQUIRE(traj.rows.size() == sens.rows.size());
    double worst = 0, peak = 0;
    for (std::size_t k = 0; k < traj.rows.size(); ++k) {
      double v = 0;
      for (const auto& term : cf["leading"]["terms"]) {
        double t = term["coeff"];
        for (const auto& [name, e] : term["powers"].items())
          t *= std::pow(traj.rows[k][traj.col(name == "yr[0]" ? "yr" : name)], e.get<int>());
        v += t;
      }
      const double got = sens.rows[k][sens.col("nu_1_J")];
      worst = std::max(worst, std::fabs(got - v));
      peak = std::max(peak, std::fabs(v));
    }
    INFO(run << ": max |nu_1_J - closed form| = " << worst << ", max |nu_{1,12}| = " << peak);
    CHECK(peak > 5e5);  // ν_{1,12} ≈ 1e6 (Figure 5.3): 1.6e6 and 2.8e6 here
    CHECK(worst <= 1e-13 * peak);  // measured: 3.9e-15 (κ = 0.5), 3.3e-15 (κ = 2)
  }
}

// Issue 14: the closed-loop poles against κ. Each run's fastest pole is the
// one of its summary.json; the fast pole grows with κ, and the sampling
// limit (from the one-period maps of the firmware steps, a computation of
// its own) sits where forward Euler's stability limit on that pole is,
// |λ|max T ≈ 2, for both steps: they hold u over the period.
TEST_CASE("sensitivity report: the closed-loop poles against kappa", "[runtime][sensitivity][poles]") {
  const fs::path out = run_report();  // --gains kappa=0.5,2
  const json r = read_json(out / "report.json");
  REQUIRE(r["runs"].size() == 2);
  double last = 0;
  for (const auto& run : r["runs"]) {
    INFO(run["kappa"]);
    const json sum = read_json(out / run["dir"].get<std::string>() / "summary.json");
    const json& p = run["poles"];
    CHECK(p["fastest"] == sum["poles"]["fastest"]);
    CHECK(p["sampling_limits"] == sum["sampling_limits"]);
    const double fastest = p["fastest"]["abs"];
    CHECK(fastest > 4 * last);  // 1.4e3 at κ = 0.5, 1.1e5 at κ = 2
    last = fastest;
    for (const char* step : {"step_euler", "step_rk4"}) {
      INFO(step);
      const double T = p["sampling_limits"][step];
      CHECK(fastest * T > 1.8);
      CHECK(fastest * T < 2.2);
    }
    // The slowest pole at the end belongs to the update laws: |Re| tiny.
    CHECK(std::abs(p["final_slowest"][0].get<double>()) < 1e-2);
  }
  const Csv sweep = read_csv(out / "kappa_sweep.csv");
  REQUIRE(sweep.rows.size() == 2);
  CHECK(sweep.rows[1][sweep.col("fastest_pole")] == r["runs"][1]["poles"]["fastest"]["abs"].get<double>());
  CHECK(sweep.rows[0][sweep.col("T_rk4")] == r["runs"][0]["poles"]["sampling_limits"]["step_rk4"].get<double>());
  const std::string md = read_text(out / "report.md");
  CHECK(md.find("## Closed-loop poles") != std::string::npos);
  CHECK(md.find("| κ = 2 | -1.1") != std::string::npos);
  CHECK(md.find("From κ = 0.5 to κ = 2 the fastest pole grows from 1.4e+03 to 1.13e+05 1/s") != std::string::npos);
}

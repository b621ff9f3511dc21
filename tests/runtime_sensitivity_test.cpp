// The sensitivity report (thesis Section 5.3, issue 4): Dx(t) of
// `tfsim --report sensitivity` recomputed from trajectory.csv by a separate
// path, the contract of report.json, and the ordering of Tables 5.1/5.2.
#include "case_n3_m0_a0.hpp"

#include "closed_loop.hpp"
#include "options.hpp"
#include "sensitivity.hpp"
#include "simulate.hpp"
#include "thesis_ch5.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <tuple>
#include <sstream>
#include <stdexcept>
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

// The command, run once per test process; figures off
// (tests/tfsim_cli.sh checks them).
fs::path run_report() {
  static const TempDir out{[] {
    const fs::path dir = fs::temp_directory_path() / ("tfgen_sensitivity_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const std::string cmd = std::string("'") + TFGEN_TFSIM +
                            "' --n 3 --rho 3 --known a0=0 --plant b0=1,a2=1,a1=5 --gains kappa=0.5,2 --t-end 4"
                            " --report sensitivity --eps 1e-7 --no-plots --quiet --cache '" TFGEN_TEST_CACHE "' --out '" +
                            dir.string() + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("failed: " + cmd);
    return dir;
  }()};
  return out.path;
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

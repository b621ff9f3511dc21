// report.json, report.md and the figures against κ (report.hpp).
#include "report.hpp"

#include "plots.hpp"
#include "thesis_ch5.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tfgen::rt {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string sci(const json& v) { return v.is_number() ? fmt::format("{:.4e}", v.get<double>()) : "n/a"; }
std::string g(const json& v) { return v.is_number() ? fmt::format("{}", v.get<double>()) : "n/a"; }
std::string kappa_label(const json& run) { return run["kappa"].is_number() ? "κ = " + g(run["kappa"]) : "(gains)"; }

// Table 5.1's row order: η, λ, θ̂, ρ̂, y.
std::vector<std::string> thesis_order(const json& inputs) {
  std::vector<std::string> v;
  for (const char* group : {"eta[", "lambda[", "theta_hat[", "rho_hat", "y"})
    for (const auto& s : inputs)
      if (s.get<std::string>().rfind(group, 0) == 0 && (std::string(group) != "y" || s == "y")) v.push_back(s);
  return v;
}

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string r;
  for (std::size_t i = 0; i < v.size(); ++i) r += (i ? sep : "") + v[i];
  return r;
}

// θ's order: b_m..b_0, a_{n−1}..a_0.
std::string coefs(const json& m) {
  std::vector<std::pair<std::string, double>> v;
  for (const auto& [k, x] : m.items()) v.emplace_back(k, x.get<double>());
  std::sort(v.begin(), v.end(), [](const auto& p, const auto& q) {
    return p.first[0] != q.first[0] ? p.first[0] > q.first[0] : std::stoi(p.first.substr(1)) > std::stoi(q.first.substr(1));
  });
  std::vector<std::string> t;
  for (const auto& [k, x] : v) t.push_back(k + " = " + fmt::format("{}", x));
  return t.empty() ? "none" : join(t);
}

std::string numbers(const json& a) {
  std::vector<std::string> v;
  for (const auto& x : a) v.push_back(g(x));
  return join(v);
}

// Table 5.1 (a1 = 5) or 5.2 (a1 = −1) when this is the thesis's setting.
const thesis::MaxD* thesis_table(const json& r, std::string& which) {
  const json& p = r["plant"];
  if (r["n"] != 3 || r["m"] != 0 || r["known"] != json{{"a0", 0.0}} || r["eps"] != 1e-7) return nullptr;
  if (p.size() != 3 || p.value("b0", 0.0) != 1.0 || p.value("a2", 0.0) != 1.0) return nullptr;
  if (p.value("a1", 0.0) == 5.0) return which = "Table 5.1", thesis::kTable51;
  if (p.value("a1", 0.0) == -1.0) return which = "Table 5.2", thesis::kTable52;
  return nullptr;
}

void degrees_section(std::string& md, const json& r) {
  const json& s = r["sensitivity"];
  md += "## Degrees of u − ũ_x in ε and κ (5.20)\n\n"
        "With c_i = d_i = γ = κ and Γ = κI, u − ũ_x = Σ_{i=1..I} ε^i Σ_{j=0..J} ν_ij κ^j, the ν_ij "
        "polynomials in the other inputs (codegen/sensitivity.hpp; u is never expanded).\n\n";
  if (!s.value("available", false)) {
    md += fmt::format("Not available: {}.\n\n", s.value("reason", "unknown"));
    return;
  }
  md += "| x | I (degree in ε) | J (degree in κ) |\n|---|---|---|\n";
  for (const auto& d : s["degrees"]) md += fmt::format("| {} | {} | {} |\n", d["input"].get<std::string>(), d["I"].get<int>(), d["J"].get<int>());
  md += fmt::format("\nFor x = {}, the powers of κ present at each power of ε (ν_ij ≢ 0 for j_min ≤ j ≤ j_max):\n\n"
                    "| i | j_min | j_max |\n|---|---|---|\n",
                    s["input"].get<std::string>());
  for (const auto& d : s["degrees"])
    if (d["input"] == s["input"])
      for (std::size_t i = 0; i < d["j_range"].size(); ++i)
        md += fmt::format("| {} | {} | {} |\n", i + 1, d["j_range"][i][0].dump(), d["j_range"][i][1].dump());
  md += "\n";
}

void nu_section(std::string& md, const json& r, bool thesis) {
  const json& s = r["sensitivity"];
  if (!s.value("available", false)) return;
  const std::string x = s["input"], J = std::to_string(s["J"].get<int>());
  md += fmt::format("## ν_{{1,{0}}} for x = {1} in closed form (5.21)\n\n"
                    "The dominant coefficient, ν_{{1,{0}}} = −[κ^{0}] ∂u/∂x, with the filter gains k above:\n\n"
                    "```text\nnu[1][{0}] = {2}\n```\n\n",
                    J, x, s["leading_text"].get<std::string>());
  if (thesis && x == "eta[1]")
    md += fmt::format("The thesis's (5.21), for the author's (unstated) k:\n\n```text\nnu[1][12] = {}\n```\n\n", thesis::kNu112);
  if (!s["code"].contains("header")) {
    md += fmt::format("No ν_{{1,{}}}(t): {}.\n\n", J, s["code"].value("reason", "no code"));
    return;
  }
  md += fmt::format("Along the runs (Figure 5.3), and (5.20) with every ν_ij evaluated by the generated code "
                    "against the measured |u − ũ_x|:\n\n"
                    "| run | max_t \\|ν_{{1,{0}}}\\| | at t [s] | ν_{{1,{0}}}(0) | max \\|(5.20) − (u − ũ_x)\\| / max \\|u − ũ_x\\| "
                    "| \\|ν_{{1,{0}}} ε κ^{0}\\| / \\|u − ũ_x\\| where \\|u − ũ_x\\| peaks |\n"
                    "|---|---|---|---|---|---|\n",
                    J);
  for (const auto& run : r["runs"]) {
    if (run["nu_1_J"].is_null()) continue;
    const json& v = run["nu_1_J"];
    const json& mc = run["model_check"];
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", kappa_label(run), sci(v["max_abs"]), g(v["t_max_abs"]),
                      sci(v["initial"]), mc.is_null() ? "n/a" : sci(mc["relative"]),
                      mc.is_null() ? "n/a" : fmt::format("{:.3g} (t = {} s)", mc["leading_share"].get<double>(), g(mc["t_max_delta"])));
  }
  md += "\n";
}

void maxima_section(std::string& md, const json& r, const thesis::MaxD* table, const std::string& which) {
  const json& runs = r["runs"];
  md += fmt::format("## max_t Dx(t), ε = {} (Table 5.1 layout)\n\n| x |", g(r["eps"]));
  std::string rule = "|---|";
  for (const auto& run : runs) md += " " + kappa_label(run) + " |", rule += "---|";
  if (table) md += fmt::format(" thesis {} (t ∈ [0, 4]), κ = 0.5 | thesis, κ = 2 |", which), rule += "---|---|";
  md += "\n" + rule + "\n";
  for (const std::string& x : thesis_order(r["inputs"])) {
    md += "| " + x + " |";
    for (const auto& run : runs) {
      const double v = run["max_D"][x];
      md += " " + (v > r["criteria"]["unsafe_D"].get<double>() ? "**" + sci(v) + "**" : sci(v)) + " |";
    }
    if (table)
      for (const thesis::MaxD* t = table; t != table + 11; ++t)
        if (t->slot == x) md += " " + sci(t->kappa_05) + " | " + sci(t->kappa_2) + " |";
    md += "\n";
  }
  md += fmt::format("| max_t \\|u\\| |");
  for (const auto& run : runs) md += " " + fmt::format("{:.4g}", run["max_abs_u"].get<double>()) + " |";
  if (table) md += " | |";
  md += fmt::format("\n\nBold: above {} (unsafe inputs, see the summary).", g(r["criteria"]["unsafe_D"]));
  if (table)
    md += fmt::format(" The thesis's columns are its {} for the same plant and ε; its filter gains are not stated, "
                      "ours are k = ({}).", which, numbers(r["k"]));
  md += "\n\n";
}

void figures_section(std::string& md, const json& r) {
  md += "## Figures\n\n";
  for (const auto& run : r["runs"]) {
    const std::string dir = run["dir"], pre = dir == "." ? "" : dir + "/";
    md += "### " + kappa_label(run) + "\n\n";
    for (const auto& f : run["figures"]) {
      const std::string name = f;
      const std::string what = name == "sensitivity.png" ? "Dx(t), semilog (Figure 5.2)"
                               : name == "nu.png"        ? "ν_{1,J}(t) (Figure 5.3)"
                                                         : "rounding error of the double eval, measured and predicted";
      md += fmt::format("![{}, {}]({}{})\n\n", what, kappa_label(run), pre, name);
    }
    md += fmt::format("Data: [{0}sensitivity.csv]({0}sensitivity.csv), [{0}trajectory.csv]({0}trajectory.csv)\n\n", pre);
  }
  for (const auto& f : r.value("figures", json::array())) md += fmt::format("![{}]({})\n\n", f.get<std::string>(), f.get<std::string>());
}

void fp_section(std::string& md, const json& r) {
  const json& c = r["criteria"];
  md += fmt::format(
      "## Rounding error of the double-precision eval\n\n"
      "At every {}sample u is also computed from the design's DAG in CLN at 60 decimal digits, from the same "
      "double inputs and parameters (converted exactly): err(t) = |u_double − u_CLN| / max|u|, the rounding error "
      "the generated code really makes. The first-order ε-model of Section 5.3 gives, if every input carried a "
      "relative error of 2^-53: pred(t) = Σ_x Dx(t) |x(t)| 2^-53 / ε, and its worst single input "
      "criterion = max_x max_t Dx · max_t |x| · 2^-53 / ε (an estimate, not a bound).\n\n"
      "| run | measured max_t err | predicted max_t pred | criterion | safe (criterion < {}) |\n|---|---|---|---|---|\n",
      r["fp_stride"] == 1 ? std::string("") : fmt::format("{}th ", r["fp_stride"].get<int>()), g(c["safe_error"]));
  for (const auto& run : r["runs"]) {
    const json& f = run["fp_error"];
    md += fmt::format("| {} | {} | {} | {} | {} |\n", kappa_label(run), f.is_null() ? "n/a" : sci(f["measured"]),
                      f.is_null() ? "n/a" : sci(f["predicted"]), sci(run["rounding_criterion"]), run["safe"].get<bool>() ? "yes" : "no");
  }
  md += "\n";
}

void summary_section(std::string& md, const json& r) {
  const json& runs = r["runs"];
  const json& c = r["criteria"];
  md += fmt::format(
      "## Summary\n\n"
      "Criteria. An input is *unsafe* at a κ when max_t Dx > {0} at ε = {1}: an error of ε in that input alone "
      "moves u by more than {2} % of max|u|. A κ is *safe* when the ε-model's error at machine precision, "
      "max_x max_t Dx · max_t |x| · 2^-53 / ε, stays below {3} of max|u|.\n\n",
      g(c["unsafe_D"]), g(r["eps"]), c["unsafe_D"].get<double>() * 100, g(c["safe_error"]));
  std::vector<std::string> safe, unsafe;
  for (const auto& run : runs) {
    std::vector<std::string> bad;
    for (const auto& x : run["unsafe_inputs"]) bad.push_back(x);
    std::string top;
    double best = -1;
    for (const auto& [x, v] : run["max_D"].items())
      if (v.get<double>() > best) best = v, top = x;
    md += fmt::format("- {}: {}; the most sensitive input is {} (max Dx = {}){}.\n", kappa_label(run),
                      bad.empty() ? "no input is unsafe" : "unsafe inputs: " + join(bad), top, sci(best),
                      run["status"] == "ok" ? "" : " — the run diverged, maxima up to t = " + g(run["t_stop"]));
    (run["safe"].get<bool>() ? safe : unsafe).push_back(g(run["kappa"]));
  }
  if (runs.size() >= 2 && runs.front()["kappa"].is_number() && runs.back()["kappa"].is_number()) {
    const json &a = runs.front(), &b = runs.back();
    const std::string x = r["sensitivity"].value("input", std::string("eta[1]"));
    const double da = a["max_D"][x], db = b["max_D"][x];
    md += fmt::format("- From κ = {} to κ = {}, max D{} grows {:.3g}x", g(a["kappa"]), g(b["kappa"]), x, db / da);
    if (r["sensitivity"].value("available", false))
      md += fmt::format(" (the leading term ν_{{1,J}} ε κ^J of (5.20) alone would grow ({}/{})^{} = {:.3g}x)", g(b["kappa"]),
                        g(a["kappa"]), r["sensitivity"]["J"].get<int>(),
                        std::pow(b["kappa"].get<double>() / a["kappa"].get<double>(), r["sensitivity"]["J"].get<int>()));
    md += ".\n";
  }
  md += fmt::format("- Safe κ by the machine-precision criterion: {}; not safe: {}.\n", safe.empty() ? "none" : join(safe),
                    unsafe.empty() ? "none" : join(unsafe));
  double meas = 0, pred = 0;
  std::string at;
  std::vector<std::string> over;  // κ where the measured error or Σ-model pass the threshold
  const double thr = c["safe_error"];
  for (const auto& run : runs)
    if (!run["fp_error"].is_null()) {
      const double m = run["fp_error"]["measured"], p = run["fp_error"]["predicted"];
      if (m >= meas) meas = m, at = kappa_label(run);
      pred = std::max(pred, p);
      if (m >= thr || p >= thr)
        over.push_back(fmt::format("{} (measured {}, Σ-model {})", kappa_label(run), sci(m), sci(p)));
    }
  if (!at.empty())
    md += fmt::format("- The double eval's measured rounding error is at most {} of max|u| (at {}); the ε-model "
                      "predicted at most {}.\n",
                      sci(meas), at, sci(pred));
  if (!over.empty())
    md += fmt::format("- Close to the limit: the measured error or the summed ε-model pred(t) reach {} at {}.\n", g(c["safe_error"]),
                      join(over));
  md += "\n";
}

// Figures against κ from DIR/kappa_sweep.csv.
std::vector<std::string> plot_sweep(const fs::path& dir, const json& r) {
  const std::vector<std::string> xs = thesis_order(r["inputs"]);
  double lo = INFINITY, hi = 0;
  std::vector<std::string> kappas;
  for (const auto& run : r["runs"]) {
    lo = std::min(lo, run["kappa"].get<double>()), hi = std::max(hi, run["kappa"].get<double>());
    kappas.push_back(g(run["kappa"]));
  }
  const std::string tics = join(kappas);
  {
    std::ofstream f(dir / "kappa_sweep.csv");
    f << "kappa";
    for (const auto& x : xs) f << ",D[" << x << "]";
    f << ",err,pred,criterion\n";
    for (const auto& run : r["runs"]) {
      f << fmt::format("{}", run["kappa"].get<double>());
      for (const auto& x : xs) f << fmt::format(",{}", run["max_D"][x].get<double>());
      const json& e = run["fp_error"];
      f << fmt::format(",{},{},{}\n", e.is_null() ? NAN : e["measured"].get<double>(),
                       e.is_null() ? NAN : e["predicted"].get<double>(), run["rounding_criterion"].get<double>());
    }
  }
  const std::string gp = fmt::format(
      R"(# Figures against kappa; rerun with: gnuplot report.gp
set datafile separator ','
set terminal pngcairo size 1000,600 noenhanced
set key autotitle columnhead outside right
set grid
set logscale xy
set format y '1e%T'
set xlabel 'kappa = c_i = d_i = gamma'
set xrange [{3}:{4}]
set xtics ({6})
{5}set output 'max_D_kappa.png'
set title 'max_t Dx(t) against kappa, eps = {0}'
plot for [i=2:{1}] 'kappa_sweep.csv' using 1:i with linespoints lt (i-1)
set key inside top left
set output 'fp_error_kappa.png'
set title 'Rounding error of the double eval against kappa (relative to max|u|)'
plot 'kappa_sweep.csv' using 1:(column('err')) with linespoints lt 1 lw 2 title 'measured, max_t |u - u_CLN| / max|u|', \
     '' using 1:(column('pred')) with linespoints lt 2 lw 2 title 'eps-model, max_t sum_x Dx |x| 2^-53 / eps', \
     '' using 1:(column('criterion')) with linespoints lt 3 dt 2 title 'criterion, max_x Dx |x|max 2^-53 / eps', \
     {2} with lines lt 7 dt 3 title 'threshold {2}'
)",
      g(r["eps"]), xs.size() + 1, g(r["criteria"]["safe_error"]), 0.8 * lo, 1.25 * hi, gnuplot_linetypes(), tics);
  {
    std::ofstream f(dir / "report.gp");
    f << gp;
  }
  if (const std::string err = run_gnuplot((dir / "report.gp").string()); !err.empty()) {
    std::fprintf(stderr, "tfsim: warning: %s\n", err.c_str());
    return {};
  }
  return {"max_D_kappa.png", "fp_error_kappa.png"};
}

}  // namespace

std::string render_markdown(const json& r) {
  std::string which;
  const thesis::MaxD* table = thesis_table(r, which);
  std::string md = fmt::format(
      "# Sensitivity of the control law: {}\n\n"
      "Made by `{}` ({}).\n\n"
      "Thesis Chapter 5, Section 5.3: for an input x of u = f(y_r, ..., η, λ, θ̂, ρ̂, y), ũ_x = f(..., x + ε, ...) "
      "is the law re-evaluated at the run's own (unperturbed) state with x shifted by ε, and "
      "Dx(t) = |u(t) − ũ_x(t)| / max_t |u(t)| (Table 5.1). The run itself is never perturbed.\n\n"
      "| setting | value |\n|---|---|\n"
      "| plant (unknown θ) | {} |\n| known | {} |\n| filter gains k | {} |\n| ε | {} |\n"
      "| integrator | {}, t_end = {} s, sample {} s |\n\n",
      r["controller"].get<std::string>(), r["command"].get<std::string>(), r["tfsim"].get<std::string>(), coefs(r["plant"]),
      coefs(r["known"]), numbers(r["k"]), g(r["eps"]), r["integrator"]["method"].get<std::string>(),
      g(r["integrator"]["t_end"]), g(r["integrator"]["sample"]));
  degrees_section(md, r);
  nu_section(md, r, table != nullptr);
  maxima_section(md, r, table, which);
  fp_section(md, r);
  summary_section(md, r);
  figures_section(md, r);
  return md;
}

void write_report(const std::string& dir_name, json r, bool plots) {
  const fs::path dir(dir_name);
  r["figures"] = json::array();
  std::size_t with_kappa = 0;
  for (const auto& run : r["runs"]) with_kappa += run["kappa"].is_number();
  if (plots && with_kappa >= 2 && with_kappa == r["runs"].size()) r["figures"] = plot_sweep(dir, r);
  for (const auto& [name, text] : {std::pair<const char*, std::string>{"report.json", r.dump(2) + "\n"},
                                   {"report.md", render_markdown(r)}}) {
    const fs::path tmp = dir / (std::string(name) + ".tmp");
    {
      std::ofstream f(tmp);
      f << text;
      if (!f) throw std::runtime_error("cannot write " + tmp.string());
    }
    fs::rename(tmp, dir / name);
  }
}

}  // namespace tfgen::rt

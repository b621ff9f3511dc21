// report.json, report.md and the figures against κ (report.hpp).
#include "report/report.hpp"

#include "sim/plots.hpp"
#include "report/poles.hpp"
#include "report/thesis_ch5.hpp"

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

// A run that did not finish (status "diverged") has data up to t_stop and no verdict.
bool finished(const json& run) {
  const std::string s = run.value("status", std::string("ok"));
  return s != "diverged" && s != "stopped";
}

// The label of a run in a table: "κ = 0.5", or "κ = 0.5 (did not finish)".
std::string run_label(const json& run) { return kappa_label(run) + (finished(run) ? "" : " (did not finish)"); }

// Why a run did not finish: the signal and time of the divergence.
std::string why_unfinished(const json& run) {
  if (run.contains("divergence")) return run["divergence"].value("message", std::string("diverged"));
  return "stopped at t = " + g(run["t_stop"]) + " s";
}

// The finished runs of a report, in its order.
json finished_runs(const json& runs) {
  json done = json::array();
  for (const auto& run : runs)
    if (finished(run)) done.push_back(run);
  return done;
}

const char* kNoData = "—";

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
        "polynomials in the other inputs (codegen/tf/sensitivity.hpp; u is never expanded).\n\n";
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
    if (!finished(run)) {
      md += fmt::format("| {0} | {1} | {1} | {1} | {1} | {1} |\n", run_label(run), kNoData);
      continue;
    }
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
  for (const auto& run : runs) md += " " + run_label(run) + " |", rule += "---|";
  if (table) md += fmt::format(" thesis {} (t ∈ [0, 4]), κ = 0.5 | thesis, κ = 2 |", which), rule += "---|---|";
  md += "\n" + rule + "\n";
  for (const std::string& x : thesis_order(r["inputs"])) {
    md += "| " + x + " |";
    for (const auto& run : runs) {
      if (!finished(run)) {
        md += fmt::format(" {} |", kNoData);
        continue;
      }
      const double v = run["max_D"][x];
      md += " " + (v > r["criteria"]["unsafe_D"].get<double>()     ? "**" + sci(v) + "**"
                   : v > r["criteria"]["marginal_D"].get<double>() ? "*" + sci(v) + "*"
                                                                   : sci(v)) +
            " |";
    }
    if (table)
      for (const thesis::MaxD* t = table; t != table + 11; ++t)
        if (t->slot == x) md += " " + sci(t->kappa_05) + " | " + sci(t->kappa_2) + " |";
    md += "\n";
  }
  md += fmt::format("| max_t \\|u\\| |");
  for (const auto& run : runs)
    md += " " + (finished(run) ? fmt::format("{:.4g}", run["max_abs_u"].get<double>()) : std::string(kNoData)) + " |";
  if (table) md += " | |";
  md += fmt::format("\n\nBold: above {} (unsafe inputs); italic: above {} (marginal; see the summary).",
                    g(r["criteria"]["unsafe_D"]), g(r["criteria"]["marginal_D"]));
  if (finished_runs(runs).size() < runs.size())
    md += fmt::format(" {}: the run did not finish, so it has no maxima over [0, t_end] (see the summary).", kNoData);
  if (table)
    md += fmt::format(" The thesis's columns are its {} for the same plant and ε; its filter gains are not stated, "
                      "ours are k = ({}).", which, numbers(r["k"]));
  md += "\n\n";
}

void figures_section(std::string& md, const json& r) {
  md += "## Figures\n\n";
  for (const auto& run : r["runs"]) {
    const std::string dir = run["dir"], pre = dir == "." ? "" : dir + "/";
    md += "### " + run_label(run) + "\n\n";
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
      "| run | measured max_t err | predicted max_t pred | criterion | rounding safe (criterion and measured < {}) |\n|---|---|---|---|---|\n",
      r["fp_stride"] == 1 ? std::string("") : fmt::format("{}th ", r["fp_stride"].get<int>()), g(c["safe_error"]));
  for (const auto& run : r["runs"]) {
    if (!finished(run)) {
      md += fmt::format("| {0} | {1} | {1} | {1} | no verdict |\n", run_label(run), kNoData);
      continue;
    }
    const json& f = run["fp_error"];
    md += fmt::format("| {} | {} | {} | {} | {} |\n", kappa_label(run), f.is_null() ? "n/a" : sci(f["measured"]),
                      f.is_null() ? "n/a" : sci(f["predicted"]), sci(run["rounding_criterion"]), run["rounding_safe"].get<bool>() ? "yes" : "no");
  }
  md += "\n";
}

// "8.57 % of max|u|" or "65 times max|u|".
std::string share_of_u(double D) {
  return D < 1 ? fmt::format("{:.3g} % of max|u|", 100 * D) : fmt::format("{:.3g} times max|u|", D);
}

// The input with the largest max_t Dx of a run.
std::pair<std::string, double> most_sensitive(const json& run) {
  std::string top;
  double best = -1;
  for (const auto& [x, v] : run["max_D"].items())
    if (v.get<double>() > best) best = v, top = x;
  return {top, best};
}

std::vector<std::string> strings(const json& a) {
  std::vector<std::string> v;
  for (const auto& x : a) v.push_back(x);
  return v;
}

// Which input amplifies error most, and how much (tops: those inputs, one
// per run at most).
std::string worst_input_words(const json& r, const json& runs, std::vector<std::string>& tops) {
  std::vector<std::string> effects;
  for (const auto& run : runs) {
    const auto [x, D] = most_sensitive(run);
    if (std::find(tops.begin(), tops.end(), x) == tops.end()) tops.push_back(x);
    effects.push_back(fmt::format("{} at {}", share_of_u(D), kappa_label(run)));
  }
  return fmt::format("{} amplifies numerical error the most{}: an error of ε = {} in it alone moves u by {}. ",
                     tops.size() == 1 ? tops[0] : join(tops, " or "), runs.size() > 1 && tops.size() == 1 ? " in every run" : "",
                     g(r["eps"]), join(effects, ", "));
}

// Which inputs pass the per-input limit, and which are marginal.
std::string limit_words(const json& c, const json& runs) {
  std::vector<std::string> per, marg;
  for (const auto& run : runs) {
    const auto bad = strings(run["unsafe_inputs"]);
    per.push_back(bad.empty() ? fmt::format("none at {}", kappa_label(run))
                              : fmt::format("{} at {} ({})", bad.size(), kappa_label(run), join(bad)));
    const auto m = strings(run["marginal_inputs"]);
    if (!m.empty()) marg.push_back(fmt::format("{} ({})", kappa_label(run), join(m)));
  }
  std::string p = fmt::format("Inputs whose error of ε moves u by more than {} % of max|u|: {}. ",
                              c["unsafe_D"].get<double>() * 100, join(per, "; "));
  if (!marg.empty())
    p += fmt::format("Marginal (between {} % and {} %): {}. ", c["marginal_D"].get<double>() * 100,
                     c["unsafe_D"].get<double>() * 100, join(marg, "; "));
  return p;
}

// Rounding inside the double-precision law; rounding_bad: the κ where it is
// not safe; measured: whether the rounding error was measured.
std::string rounding_words(const json& c, const json& runs, const std::string& every, std::vector<std::string>& rounding_bad,
                           bool& measured) {
  double meas = -1, pred = 0;
  for (const auto& run : runs) {
    if (!run["fp_error"].is_null())
      meas = std::max(meas, run["fp_error"]["measured"].get<double>()), pred = std::max(pred, run["fp_error"]["predicted"].get<double>());
    if (!run["rounding_safe"].get<bool>()) rounding_bad.push_back(kappa_label(run));
  }
  measured = meas >= 0;
  if (measured)
    return fmt::format("Rounding inside the double-precision law is {}: its measured error is at most {} of max|u| "
                       "(the ε-model predicts {}), {}. ",
                       rounding_bad.empty() ? "not the problem" : "a problem", sci(meas), sci(pred),
                       rounding_bad.empty() ? fmt::format("below the {} limit at {}", g(c["safe_error"]), every)
                                            : fmt::format("at or above the {} limit at {}", g(c["safe_error"]), join(rounding_bad)));
  return fmt::format("The rounding error was not measured; the ε-model's criterion is {} at {}. ",
                     rounding_bad.empty() ? "below " + g(c["safe_error"]) : "at or above " + g(c["safe_error"]),
                     rounding_bad.empty() ? "every κ" : join(rounding_bad));
}

// The verdicts: "Safe ...: ...; not safe: ...." (unsafe: whether any κ is not safe).
std::string verdict_words(const json& c, const json& runs, const std::string& every, bool& any_unsafe) {
  std::vector<std::string> safe, unsafe;
  for (const auto& run : runs) {
    if (run["safe"].get<bool>()) {
      safe.push_back(kappa_label(run) + (run["verdict"] == "marginal" ? " (marginal)" : ""));
      continue;
    }
    std::vector<std::string> why;
    if (!run["unsafe_inputs"].empty()) {
      const auto [x, D] = most_sensitive(run);
      why.push_back(fmt::format("{} input(s) past the limit, {} at {:.3g} times it", run["unsafe_inputs"].size(), x,
                                D / c["unsafe_D"].get<double>()));
    }
    if (!run["rounding_safe"].get<bool>()) why.push_back("rounding");
    unsafe.push_back(fmt::format("{} ({})", kappa_label(run), join(why, ", ")));
  }
  any_unsafe = !unsafe.empty();
  std::string p = fmt::format("Safe (no input past the limit and rounding below {}): {}", g(c["safe_error"]),
                              safe.empty() ? std::string(runs.size() > 1 ? "none of the" + every.substr(std::string("every").size()) : "no") : join(safe));
  if (!unsafe.empty()) p += fmt::format("; not safe: {}", join(unsafe, "; "));
  return p + ".";
}

// The runs that did not finish, and why: "κ = 2 (u |...| exceeds ...)".
std::string unfinished_list(const json& runs) {
  std::vector<std::string> v;
  for (const auto& run : runs)
    if (!finished(run)) v.push_back(fmt::format("{} ({})", kappa_label(run), why_unfinished(run)));
  return join(v, "; ");
}

// The plain-language paragraph, from the numbers of the finished runs.
std::string plain_words(const json& r) {
  const json runs = finished_runs(r["runs"]);
  const json& c = r["criteria"];
  const std::string unfinished = unfinished_list(r["runs"]);
  if (runs.empty()) return "In plain words: no run finished, so there is no verdict: " + unfinished + ".\n\n";
  const std::string every = unfinished.empty() ? "every κ tried" : "every κ that finished";
  std::vector<std::string> tops, rounding_bad;
  bool measured = false, any_unsafe = false;
  std::string p = "In plain words: " + worst_input_words(r, runs, tops) + limit_words(c, runs) +
                  rounding_words(c, runs, every, rounding_bad, measured) + verdict_words(c, runs, every, any_unsafe);
  if (any_unsafe && rounding_bad.empty() && measured)
    p += fmt::format(" The law itself can be evaluated in double precision at {}; what must be accurate "
                     "are its inputs, {} above all.",
                     every, tops[0]);
  if (!unfinished.empty()) p += " Did not finish, so no verdict: " + unfinished + ".";
  return p + "\n\n";
}

// One line per run: its verdict and why, or why it did not finish.
std::string run_line(const json& run) {
  if (!finished(run)) return fmt::format("- {}: did not finish: {}; no verdict.\n", kappa_label(run), why_unfinished(run));
  const std::vector<std::string> bad = strings(run["unsafe_inputs"]);
  const auto [top, best] = most_sensitive(run);
  // A finished run whose trajectory broke a bound of Theorems 2-3 is not the
  // exact solution's: its numbers stand, with that said beside them.
  const bool violated = run.value("status", std::string("ok")) == "bound violated";
  return fmt::format("- {}: {}: {}; the most sensitive input is {} (max Dx = {}); rounding {}{}.\n", kappa_label(run),
                     run["verdict"].get<std::string>(), bad.empty() ? "no input is unsafe" : "unsafe inputs: " + join(bad),
                     top, sci(best), run["rounding_safe"].get<bool>() ? "safe" : "not safe",
                     violated ? " (a bound of Theorems 2-3 was violated: the trajectory is not the exact solution's)" : "");
}

// The growth of max Dx from the smallest to the largest κ that finished.
std::string growth_line(const json& r, const json& runs) {
  if (runs.size() < 2 || !runs.front()["kappa"].is_number() || !runs.back()["kappa"].is_number()) return "";
  const json &a = runs.front(), &b = runs.back();
  const std::string x = r["sensitivity"].value("input", std::string("eta[1]"));
  const double da = a["max_D"][x], db = b["max_D"][x];
  std::string md = fmt::format("- From κ = {} to κ = {}, max D{} grows {:.3g}x", g(a["kappa"]), g(b["kappa"]), x, db / da);
  if (r["sensitivity"].value("available", false))
    md += fmt::format(" (the leading term ν_{{1,J}} ε κ^J of (5.20) alone would grow ({}/{})^{} = {:.3g}x)", g(b["kappa"]),
                      g(a["kappa"]), r["sensitivity"]["J"].get<int>(),
                      std::pow(b["kappa"].get<double>() / a["kappa"].get<double>(), r["sensitivity"]["J"].get<int>()));
  return md + ".\n";
}

// The measured rounding error against the ε-model over the finished runs.
std::string rounding_lines(const json& c, const json& runs) {
  double meas = 0, pred = 0;
  std::string at, md;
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
  return md;
}

void summary_section(std::string& md, const json& r) {
  const json& c = r["criteria"];
  md += fmt::format(
      "## Summary\n\n"
      "Criteria. An input is *unsafe* at a κ when max_t Dx > {0} at ε = {1}: an error of ε in that input alone "
      "moves u by more than {2} % of max|u| (visibly corrupted), and *marginal* above {4} ({5} %). The rounding is "
      "*safe* when the ε-model's error at machine precision, max_x max_t Dx · max_t |x| · 2^-53 / ε, and the measured "
      "rounding error stay below {3} of max|u|. A κ is *not safe* with an unsafe input or unsafe rounding, "
      "*marginal* with a marginal input, else *safe*; a κ whose run did not finish gets no verdict.\n\n",
      g(c["unsafe_D"]), g(r["eps"]), c["unsafe_D"].get<double>() * 100, g(c["safe_error"]), g(c["marginal_D"]),
      c["marginal_D"].get<double>() * 100);
  for (const auto& run : r["runs"]) md += run_line(run);
  const json done = finished_runs(r["runs"]);
  md += growth_line(r, done) + rounding_lines(c, done) + "\n" + plain_words(r);
}

// ",|λ|max along the run,Re of the slowest pole at the end,T_euler,T_rk4"
// of a run (NaN where not known).
std::string pole_columns(const json& run) {
  const json p = run.value("poles", json(nullptr));
  const auto num = [](const json& v) { return v.is_number() ? v.get<double>() : NAN; };
  if (p.is_null()) return ",nan,nan,nan,nan";
  const json& lim = p["sampling_limits"];
  return fmt::format(",{},{},{},{}", num(p["fastest"]["abs"]), p["final_slowest"].is_null() ? NAN : num(p["final_slowest"][0]),
                     lim.is_object() ? num(lim["step_euler"]) : NAN, lim.is_object() ? num(lim["step_rk4"]) : NAN);
}

// DIR/kappa_sweep.csv: max Dx, the rounding error and the poles against κ,
// one row per finished run.
void write_sweep_csv(const fs::path& dir, const json& runs, const std::vector<std::string>& xs) {
  std::ofstream f(dir / "kappa_sweep.csv");
  f << "kappa";
  for (const auto& x : xs) f << ",D[" << x << "]";
  f << ",err,pred,criterion,fastest_pole,slowest_pole_re,T_euler,T_rk4\n";
  for (const auto& run : runs) {
    f << fmt::format("{}", run["kappa"].get<double>());
    for (const auto& x : xs) f << fmt::format(",{}", run["max_D"][x].get<double>());
    const json& e = run["fp_error"];
    f << fmt::format(",{},{},{}", e.is_null() ? NAN : e["measured"].get<double>(),
                     e.is_null() ? NAN : e["predicted"].get<double>(), run["rounding_criterion"].get<double>());
    f << pole_columns(run) << "\n";
  }
  if (!f) throw std::runtime_error("cannot write " + (dir / "kappa_sweep.csv").string());
}

// DIR/report.gp: the figures against κ from kappa_sweep.csv.
void write_sweep_gp(const fs::path& dir, const json& r, const json& runs, std::size_t n_inputs) {
  double lo = INFINITY, hi = 0;
  std::vector<std::string> kappas;
  for (const auto& run : runs) {
    lo = std::min(lo, run["kappa"].get<double>()), hi = std::max(hi, run["kappa"].get<double>());
    kappas.push_back(g(run["kappa"]));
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
set output 'poles_kappa.png'
set title 'Closed-loop poles against kappa (1/s)'
set ylabel '1/s'
plot 'kappa_sweep.csv' using 1:(column('fastest_pole')) with linespoints lt 1 lw 2 title 'fastest pole along the run, |lambda|max', \
     '' using 1:(2/column('T_euler')) with linespoints lt 2 dt 2 title '2 / T, T the sampling limit of step_euler', \
     '' using 1:(2/column('T_rk4')) with linespoints lt 3 dt 3 title '2 / T, T the sampling limit of step_rk4'
)",
      g(r["eps"]), n_inputs + 1, g(r["criteria"]["safe_error"]), 0.8 * lo, 1.25 * hi, gnuplot_linetypes(), join(kappas));
  std::ofstream f(dir / "report.gp");
  f << gp;
  if (!f) throw std::runtime_error("cannot write " + (dir / "report.gp").string());
}

// The data against κ (kappa_sweep.csv, report.gp) and, with plots and two
// or more finished runs, its figures; returns the figures written.
std::vector<std::string> sweep_against_kappa(const fs::path& dir, const json& r, bool plots) {
  const std::vector<std::string> xs = thesis_order(r["inputs"]);
  const json runs = finished_runs(r["runs"]);
  write_sweep_csv(dir, runs, xs);
  write_sweep_gp(dir, r, runs, xs.size());
  if (!plots || runs.size() < 2) return {};
  if (const std::string err = run_gnuplot((dir / "report.gp").string()); !err.empty()) {
    std::fprintf(stderr, "tfsim: warning: %s\n", err.c_str());
    return {};
  }
  return {"max_D_kappa.png", "fp_error_kappa.png", "poles_kappa.png"};
}

// Title, provenance and the setting table.
std::string header(const json& r, const char* plant_label, const std::string& plant_text) {
  return fmt::format(
      "# Sensitivity of the control law: {}\n\n"
      "Made by `{}` ({}).\n\n"
      "Thesis Chapter 5, Section 5.3: for an input x of u = f(y_r, ..., η, λ, θ̂, ρ̂, y), ũ_x = f(..., x + ε, ...) "
      "is the law re-evaluated at the run's own (unperturbed) state with x shifted by ε, and "
      "Dx(t) = |u(t) − ũ_x(t)| / max_t |u(t)| (Table 5.1). The run itself is never perturbed.\n\n"
      "| setting | value |\n|---|---|\n"
      "| {} | {} |\n| known | {} |\n| filter gains k | {} |\n| ε | {} |\n"
      "| integrator | {}, t_end = {} s, sample {} s |\n\n",
      r["controller"].get<std::string>(), r["command"].get<std::string>(), r["tfsim"].get<std::string>(), plant_label,
      plant_text, coefs(r["known"]), numbers(r["k"]), g(r["eps"]), r["integrator"]["method"].get<std::string>(),
      g(r["integrator"]["t_end"]), g(r["integrator"]["sample"]));
}

// The runs of the p-th plant of a report with several (--plant given more
// than once), as a report of their own.
json plant_group(const json& r, std::size_t p) {
  json s = r;
  const std::string dir = fmt::format("plant_{}", p + 1);
  s["plant"] = r["plants"][p];
  s["runs"] = json::array();
  for (const auto& run : r["runs"])
    if (run.value("plant_dir", std::string()) == dir) s["runs"].push_back(run);
  s["figures"] = json::array();
  for (const auto& f : r["figures"])
    if (f.get<std::string>().rfind(dir + "/", 0) == 0) s["figures"].push_back(f);
  return s;
}

bool several_plants(const json& r) { return r.contains("plants") && r["plants"].size() > 1; }

}  // namespace

std::string render_markdown(const json& r) {
  if (several_plants(r)) {
    // Shared: the setting, the degrees and ν_{1,J}; then each plant's tables,
    // rounding, verdicts and figures.
    std::string plants;
    for (std::size_t p = 0; p < r["plants"].size(); ++p)
      plants += fmt::format("{}plant_{}: {}", p ? "; " : "", p + 1, coefs(r["plants"][p]));
    bool thesis = false;
    for (std::size_t p = 0; p < r["plants"].size(); ++p) {
      std::string w;
      thesis = thesis || thesis_table(plant_group(r, p), w) != nullptr;
    }
    std::string md = header(r, "plants (unknown θ)", plants);
    degrees_section(md, r);
    nu_section(md, r, thesis);
    for (std::size_t p = 0; p < r["plants"].size(); ++p) {
      const json s = plant_group(r, p);
      std::string which;
      const thesis::MaxD* table = thesis_table(s, which);
      md += fmt::format("# plant_{}: {}\n\n", p + 1, coefs(s["plant"]));
      maxima_section(md, s, table, which);
      fp_section(md, s);
      summary_section(md, s);
      md += poles_section(s);
      figures_section(md, s);
    }
    return md;
  }
  std::string which;
  const thesis::MaxD* table = thesis_table(r, which);
  std::string md = header(r, "plant (unknown θ)", coefs(r["plant"]));
  degrees_section(md, r);
  nu_section(md, r, table != nullptr);
  maxima_section(md, r, table, which);
  fp_section(md, r);
  summary_section(md, r);
  md += poles_section(r);
  figures_section(md, r);
  return md;
}

namespace {

// "plant_P" → P; 0 without plant_dir (one plant).
int plant_number(const json& run) {
  const std::string d = run.value("plant_dir", std::string());
  return d.empty() ? 0 : std::stoi(d.substr(d.find('_') + 1));
}

// κ ascending within each plant, whatever the order of --gains.
void sort_by_kappa(json& runs) {
  std::vector<json> v(runs.begin(), runs.end());
  std::stable_sort(v.begin(), v.end(), [](const json& a, const json& b) {
    const auto key = [](const json& run) {
      return std::pair(plant_number(run), run["kappa"].is_number() ? run["kappa"].get<double>() : 0.0);
    };
    return key(a) < key(b);
  });
  runs = v;
}

// A run that did not finish has its data up to t_stop and no verdict: every
// judgment is null.
void withhold_verdict(json& run) {
  for (const char* k : {"unsafe_inputs", "marginal_inputs", "rounding_safe", "not_safe_because", "safe"}) run[k] = nullptr;
  run["verdict"] = "did not finish";
}

// The data and figures against κ: per plant (OUT/plant_P/) with several.
json sweeps_against_kappa(const fs::path& dir, const json& r, bool plots) {
  json figures = json::array();
  for (const auto& run : r["runs"])
    if (!run["kappa"].is_number()) return figures;
  if (!several_plants(r)) {
    if (r["runs"].size() >= 2) figures = sweep_against_kappa(dir, r, plots);
    return figures;
  }
  for (std::size_t p = 0; p < r["plants"].size(); ++p) {
    const json s = plant_group(r, p);
    if (s["runs"].size() < 2) continue;
    const std::string sub = fmt::format("plant_{}", p + 1);
    for (const std::string& f : sweep_against_kappa(dir / sub, s, plots)) figures.push_back(sub + "/" + f);
  }
  return figures;
}

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

}  // namespace

void write_report(const std::string& dir_name, json r, bool plots) {
  const fs::path dir(dir_name);
  sort_by_kappa(r["runs"]);
  for (auto& run : r["runs"])
    if (!finished(run)) withhold_verdict(run);
  r["criteria"]["safe"] = "no input with max_t Dx > unsafe_D, rounding criterion and measured rounding error < safe_error; "
                          "verdict 'marginal' when safe with an input above marginal_D; a run that did not finish has "
                          "verdict 'did not finish' and null judgments";
  r["figures"] = json::array();  // plant_group reads it
  r["figures"] = sweeps_against_kappa(dir, r, plots);
  write_atomically(dir / "report.json", r.dump(2) + "\n");
  write_atomically(dir / "report.md", render_markdown(r));
}

}  // namespace tfgen::rt

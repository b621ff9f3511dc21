#include "report/poles.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <vector>

namespace tfgen::rt {

using nlohmann::json;

namespace {

using Pole = std::complex<double>;

Pole pole(const json& p) { return {p[0].get<double>(), p[1].get<double>()}; }

std::string pole_text(const json& p) {
  if (p.is_null()) return "n/a";
  const Pole l = pole(p);
  if (l.imag() == 0) return fmt::format("{:.4g}", l.real());
  return fmt::format("{:.4g} ± {:.4g}i", l.real(), std::abs(l.imag()));
}

std::string period_text(const json& limits, const char* step) {
  if (limits.is_null() || !limits[step].is_number()) return "n/a";
  return fmt::format("{:.3e}", limits[step].get<double>());
}

std::string kappa_text(const json& run) {
  return run["kappa"].is_number() ? fmt::format("κ = {}", run["kappa"].get<double>()) : "(gains)";
}

// The runs with poles and a numeric κ, in the report's order (κ ascending).
std::vector<const json*> with_poles(const json& runs) {
  std::vector<const json*> v;
  for (const auto& run : runs)
    if (run.contains("poles") && !run["poles"].is_null() && run["kappa"].is_number()) v.push_back(&run);
  return v;
}

// "From κ = a to κ = b the fastest pole grows X× (≈ κ^p)": only between two
// finished runs, the measured exponent p = log(X) / log(b/a).
std::string growth_words(const std::vector<const json*>& runs) {
  const json* a = nullptr;
  const json* b = nullptr;
  for (const json* r : runs)
    if ((*r)["verdict"] != "did not finish") (a ? b : a) = r;
  if (!a || !b) return "";
  const double ka = (*a)["kappa"], kb = (*b)["kappa"];
  const double la = (*a)["poles"]["fastest"]["abs"], lb = (*b)["poles"]["fastest"]["abs"];
  const double grow = lb / la, p = std::log(grow) / std::log(kb / ka);
  const json& lim_a = (*a)["poles"]["sampling_limits"];
  const json& lim_b = (*b)["poles"]["sampling_limits"];
  std::string md = fmt::format(
      "From κ = {} to κ = {} the fastest pole grows from {:.3g} to {:.3g} 1/s, {:.3g}x (about κ^{:.2g}): "
      "its time constant 1/|λ| falls from {:.3g} to {:.3g} s. ",
      ka, kb, la, lb, grow, p, 1 / la, 1 / lb);
  md += "These fast poles are the high-frequency part of the loop, which the high gains create (Chapter 5): "
        "whatever excites the loop (a perturbed input, noise, rounding) moves u on the time scale 1/|λ|, "
        "and a firmware step has to resolve it";
  if (lim_a.is_object() && lim_b.is_object() && lim_a["step_rk4"].is_number() && lim_b["step_rk4"].is_number())
    md += fmt::format(": step_rk4 is stable up to a period of {:.3g} s at κ = {} and {:.3g} s at κ = {} "
                      "(|λ|max · T = {:.3g} and {:.3g}: both steps hold u over the period, so the fast loop through u "
                      "is sampled as by forward Euler, whose limit on a real pole is |λ| T = 2)",
                      lim_a["step_rk4"].get<double>(), ka, lim_b["step_rk4"].get<double>(), kb,
                      la * lim_a["step_rk4"].get<double>(), lb * lim_b["step_rk4"].get<double>());
  return md + ".\n\n";
}

}  // namespace

json report_poles(const json& summary) {
  if (!summary.contains("poles") || summary["poles"].is_null()) return nullptr;
  const json& p = summary["poles"];
  json fastest_end = nullptr, slowest_end = nullptr;
  for (const auto& l : p["final"]["poles"]) {
    if (fastest_end.is_null() || std::abs(pole(l)) > std::abs(pole(fastest_end))) fastest_end = l;
    if (slowest_end.is_null() || pole(l).real() > pole(slowest_end).real()) slowest_end = l;
  }
  return {{"fastest", p["fastest"]},
          {"final_t", p["final"]["t"]},
          {"final_fastest", fastest_end},
          {"final_slowest", slowest_end},
          {"sampling_limits", summary.value("sampling_limits", json(nullptr))}};
}

std::string poles_section(const json& r) {
  const std::vector<const json*> runs = with_poles(r["runs"]);
  if (runs.empty()) return "";
  std::string md =
      "## Closed-loop poles\n\n"
      "Eigenvalues λ of the closed loop's Jacobian (plant, K-filters, controller and update laws; tfsim's "
      "summary.json \"poles\"), in 1/s: the fastest along the run (at the sample times and the end) and when it "
      "occurred, the fastest and the slowest (largest real part) at the end, and the largest sampling periods T "
      "at which the firmware steps keep the loop stable (summary.json \"sampling_limits\", docs/embedded.md). "
      "Slowest poles with |Re λ| near 0 are the directions of θ̂: θ̂' = Γ τ is small once z is.\n\n"
      "| κ | fastest λ along the run | at t (s) | fastest λ at the end | slowest λ at the end | T step_euler (s) | "
      "T step_rk4 (s) |\n|---|---|---|---|---|---|---|\n";
  for (const json* run : runs) {
    const json& p = (*run)["poles"];
    md += fmt::format("| {}{} | {} | {:.4g} | {} | {} | {} | {} |\n", kappa_text(*run),
                      (*run)["verdict"] == "did not finish" ? " (did not finish)" : "", pole_text(p["fastest"]["pole"]),
                      p["fastest"]["t"].get<double>(), pole_text(p["final_fastest"]), pole_text(p["final_slowest"]),
                      period_text(p["sampling_limits"], "step_euler"), period_text(p["sampling_limits"], "step_rk4"));
  }
  return md + "\n" + growth_words(runs);
}

}  // namespace tfgen::rt

// The closed-loop poles in the sensitivity report (issue 14): per run, the
// fastest eigenvalue of the closed loop's Jacobian along the run and its
// poles at the end (tfloop/poles.hpp, summary.json "poles"), and the
// firmware steps' sampling limits (summary.json "sampling_limits"); in
// report.md a table against κ and the growth of the fast pole, which is
// where Chapter 5's high-frequency components of u come from.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace tfgen::rt {

// A run's "poles" entry of report.json from its summary.json: fastest
// (pole [re, im], abs, t), final_fastest, final_slowest (the pole of
// largest real part at the end), final_t, and the sampling limits (or null).
nlohmann::json report_poles(const nlohmann::json& summary);

// The section "## Closed-loop poles" of report.md (empty when no run has poles).
std::string poles_section(const nlohmann::json& report);

}  // namespace tfgen::rt

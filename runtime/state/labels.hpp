// Names beside values, for summary.json and report.md of tfsim state.
#pragma once

#include "state/system.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tfgen::rt::state {

// The problem's parameter names, in slot order.
std::vector<std::string> param_names(const System& sys);

// {"x1": v[0], ...}
nlohmann::ordered_json named(const std::vector<std::string>& names, const std::vector<double>& v);

// "x1 = 0.5, x2 = -1" at 4 significant digits ("-" for NaN); "-" when v is empty.
std::string point(const std::vector<std::string>& names, const std::vector<double>& v);

// A value at 4 significant digits, "-" for NaN.
std::string g4(double v);

}  // namespace tfgen::rt::state

#include "state/labels.hpp"

#include <fmt/format.h>

#include <cmath>

namespace tfgen::rt::state {

std::vector<std::string> param_names(const System& sys) {
  std::vector<std::string> n;
  for (const auto& p : sys.problem().parameters) n.push_back(p.name);
  return n;
}

nlohmann::ordered_json named(const std::vector<std::string>& names, const std::vector<double>& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < names.size(); ++k) j[names[k]] = v[k];
  return j;
}

std::string g4(double v) { return std::isnan(v) ? "-" : fmt::format("{:.4g}", v); }

std::string point(const std::vector<std::string>& names, const std::vector<double>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += fmt::format("{}{} = {}", k ? ", " : "", names[k], g4(v[k]));
  return s.empty() ? "-" : s;
}

}  // namespace tfgen::rt::state

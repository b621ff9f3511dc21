#include "emit/problem_file.hpp"

#include "emit/numbers.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>

namespace tfgen {

bool is_symbol_name(const std::string& s) {
  static const std::set<std::string> taken = {"sin", "cos", "tan", "exp", "log", "sqrt", "pow", "abs",
                                              "Pi", "Euler", "Catalan", "I", "asin", "acos", "atan",
                                              "sinh", "cosh", "tanh", "in", "par", "out", "eval"};
  if (s.empty() || taken.count(s) || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_'))
    return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::vector<std::string> name_list(const nlohmann::ordered_json& j, const std::string& key) {
  if (!j.contains(key)) throw InputError(key + ": missing");
  const auto& a = j.at(key);
  if (!a.is_array() || a.empty()) throw InputError(key + ": must be a non-empty list of names");
  std::vector<std::string> out;
  for (const auto& v : a) {
    if (!v.is_string() || !is_symbol_name(v.get<std::string>()))
      throw InputError(key + ": " + v.dump() + " is not a C identifier (or is reserved)");
    out.push_back(v.get<std::string>());
  }
  return out;
}

nlohmann::ordered_json read_json_file(const std::string& path) {
  std::ifstream is(path);
  if (!is) throw InputError("cannot read problem file '" + path + "'");
  try {
    return nlohmann::ordered_json::parse(is);
  } catch (const std::exception& e) {
    std::string why = e.what();
    if (const auto nl = why.find('\n'); nl != std::string::npos) why.resize(nl);
    throw InputError("'" + path + "' is not valid JSON: " + why);
  }
}

}  // namespace tfgen

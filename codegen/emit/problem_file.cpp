#include "emit/problem_file.hpp"

#include "emit/numbers.hpp"

#include <fstream>

namespace tfgen {

std::vector<std::string> name_list(const nlohmann::ordered_json& j, const std::string& key, NameRole role) {
  if (!j.contains(key)) throw InputError(key + ": missing");
  const auto& a = j.at(key);
  if (!a.is_array() || a.empty()) throw InputError(key + ": must be a non-empty list of names");
  std::vector<std::string> out;
  for (const auto& v : a) {
    if (!v.is_string()) throw InputError(key + ": " + v.dump() + " is not a name (a string)");
    check_name(key, v.get<std::string>(), role);
    out.push_back(v.get<std::string>());
  }
  return out;
}

std::string controller_name(const nlohmann::ordered_json& j) {
  if (!j.contains("name")) throw InputError("name: missing (the controller's name, a C identifier)");
  if (!j.at("name").is_string()) throw InputError("name: " + j.at("name").dump() + " is not a name (a string)");
  check_name("name", j.at("name").get<std::string>(), NameRole::Controller);
  return j.at("name").get<std::string>();
}

nlohmann::ordered_json read_json_file(const std::string& path) {
  std::ifstream is(path);
  if (!is) throw InputError("cannot read problem file '" + path + "'");
  try {
    return nlohmann::ordered_json::parse(is);
  } catch (const nlohmann::json::out_of_range& e) {  // 406: "number overflow parsing '1e400'"
    const std::string why = e.what();
    const auto q = why.find('\'');
    throw InputError("'" + path + "' is not valid JSON: the number " + (q == std::string::npos ? "" : why.substr(q) + " ") +
                     "is beyond the range of a double");
  } catch (const std::exception& e) {
    std::string why = e.what();
    if (const auto nl = why.find('\n'); nl != std::string::npos) why.resize(nl);
    if (why.rfind("[json.exception.", 0) == 0 && why.find("] ") != std::string::npos)
      why = why.substr(why.find("] ") + 2);  // the library's tag, not ours
    throw InputError("'" + path + "' is not valid JSON: " + why);
  }
}

}  // namespace tfgen

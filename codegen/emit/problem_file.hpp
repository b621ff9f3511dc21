// What every problem-file parser shares (convex, strict): reading the JSON,
// and the names it declares (states, inputs, parameters, θ), each checked by
// the one rule for names (emit/names.hpp).
#pragma once

#include "emit/names.hpp"
#include "emit/numbers.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tfgen {

// j[key]: a non-empty list of names of this role; InputError naming the key
// and the name otherwise.
std::vector<std::string> name_list(const nlohmann::ordered_json& j, const std::string& key, NameRole role);

// j["name"], the controller's name; InputError naming the key otherwise.
std::string controller_name(const nlohmann::ordered_json& j);

// The JSON of a problem file; InputError (one line) when it cannot be read or parsed.
nlohmann::ordered_json read_json_file(const std::string& path);

// parse(the JSON of the file at path); an InputError of parse names the file
// before its key: "FILE: f[0]: ..."; a JSON type error parse did not catch
// is one line naming the file, never the library's text.
template <class Parse>
auto parse_file(const std::string& path, Parse parse) {
  const nlohmann::ordered_json j = read_json_file(path);
  try {
    return parse(j);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }  catch (const nlohmann::json::exception&) {  // a shape no check above caught: our words, not the library's
    throw InputError(path + ": a value has the wrong JSON type (a list, object, string or number where another is expected)");
  }
}

}  // namespace tfgen

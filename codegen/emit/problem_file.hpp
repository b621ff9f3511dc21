// What every problem-file parser shares (convex, strict): reading the JSON,
// and the names it declares (states, inputs, parameters, θ). A name becomes a GiNaC symbol and a C identifier in the
// generated code, so it must be both, and not one the parser or the
// generated function already uses (sin, Pi, I, in, par, out, eval, ...).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace tfgen {

bool is_symbol_name(const std::string& s);

// j[key]: a non-empty list of such names; InputError naming the key otherwise.
std::vector<std::string> name_list(const nlohmann::ordered_json& j, const std::string& key);

// The JSON of a problem file; InputError (one line) when it cannot be read or parsed.
nlohmann::ordered_json read_json_file(const std::string& path);

}  // namespace tfgen

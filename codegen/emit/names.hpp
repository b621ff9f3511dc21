// Names read from problem files (every front end's states, inputs,
// parameters, θ): a name becomes a GiNaC symbol and a C identifier in the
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

}  // namespace tfgen

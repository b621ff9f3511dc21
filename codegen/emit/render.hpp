// Minimal template rendering: {{key}} is replaced by values[key]. Templates
// see only strings, never GiNaC or DAG types. An unknown key is an error.
#pragma once

#include <map>
#include <string>

namespace tfgen {

std::string render(const std::string& tpl, const std::map<std::string, std::string>& values);

// s in capitals (ASCII letters only).
std::string upper(std::string s);

// The include guard of a generated file: "TFGEN_" + name + suffix in
// capitals (include_guard("tf_n3_m0", "_STEP_HPP") = TFGEN_TF_N3_M0_STEP_HPP).
std::string include_guard(const std::string& name, const std::string& suffix);

}  // namespace tfgen

// The manifest NAME.json that tfgen writes beside every header NAME.hpp
// (spec section 7): read before the header is compiled, so a command can
// check what the header is before it spends a compilation on it.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace tfgen::rt {

// BadInput (sim/parse.hpp) "--header: ..." when missing or not JSON.
nlohmann::json read_manifest(const std::string& header);

// The header and the manifest beside it describe one controller: its name
// (the header's namespace), its design (the header's "(X design)" line) and
// its slot names (IN_NAMES, PAR_NAMES, OUT_NAMES against in, par, out).
// BadInput naming `option`, both files and the first field that differs.
void check_header_manifest(const std::string& header, const nlohmann::json& manifest,
                           const std::string& option = "--header");

}  // namespace tfgen::rt

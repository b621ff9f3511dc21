// NAME_roa.hpp / NAME_roa.h: the monitor of a certified set through the
// emission core (V(x) and inside(x) = V(x) < gamma), in every variant.
#pragma once

#include "convex/variant_cli.hpp"
#include "roa/level.hpp"

#include <string>
#include <utility>
#include <vector>

namespace tfgen::roa {

// (file name, bytes): the header (C++ or C; with --lang mex also the
// gateway of its eval) and the manifest NAME_roa.json; deterministic.
std::vector<std::pair<std::string, std::string>> monitor_files(const ClosedLoop& cl, const RoaCertificate& c,
                                                               const std::string& command,
                                                               const convex::VariantArgs& va);

}  // namespace tfgen::roa

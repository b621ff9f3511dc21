// `tfsim state --roa FILE`: the certified set of a region-of-attraction
// certificate NAME.roa.json (spec region-of-attraction.md section 4), read
// for the simulation: its V and gamma, over the problem's states and parameters.
#pragma once

#include "convex/problem.hpp"
#include "state/roa.hpp"

#include <string>

namespace tfgen::rt {

// The set {V < gamma} of the certificate at `path`, for the problem `pr`:
// BadInput (one line, "--roa FILE: KEY: ...") when it is not a
// region_of_attraction file, its states or parameters are not the
// problem's, V is not a polynomial in them or gamma not a positive rational.
// gamma is rounded down to a double (the set is never larger than certified).
state::RoaSet read_roa(const std::string& path, const convex::Problem& pr);

}  // namespace tfgen::rt

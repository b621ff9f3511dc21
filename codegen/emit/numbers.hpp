// Numbers as users write them, read exactly, and the error every front end
// raises for bad input (one line for the user, exit 2).
#pragma once

#include <cln/rational.h>

#include <stdexcept>
#include <string>

namespace tfgen {

// One line by construction: a control character the user's text carries into
// the message (a key "d\nsity" of a problem file) is printed escaped (\n, \xHH).
std::string one_line(const std::string& text);

struct InputError : std::runtime_error {
  explicit InputError(const std::string& what) : std::runtime_error(one_line(what)) {}
};

// Exact rational from "2", "-1.5", "1e-3", "3/4"; throws InputError.
cln::cl_RA parse_rational(const std::string& text);

}  // namespace tfgen

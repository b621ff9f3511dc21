// What every command line of the runtime shares: bad input as an exception
// with a one-line message (exit 2), numbers, lists and NAME=VALUE items.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tfgen::rt {

// One line by construction: control characters of the user's text escaped (\n, \xHH).
std::string one_line(const std::string& text);

struct BadInput : std::runtime_error {
  explicit BadInput(const std::string& what) : std::runtime_error(one_line(what)) {}
};

// A finite double, the whole of `text`; else BadInput "WHAT: 'text' is not a finite number".
double parse_number(const std::string& text, const std::string& what);

// "a,b,,c" → {"a", "b", "", "c"}; a trailing separator gives a last "".
std::vector<std::string> split(const std::string& s, char sep);

// "NAME=VALUE" → {NAME, VALUE}; else BadInput naming `what`.
std::pair<std::string, std::string> key_value(const std::string& item, const std::string& what);

// PROG and argv[1..] as one shell-quoted string (for the reports).
std::string command_line(const std::string& prog, int argc, char** argv);

}  // namespace tfgen::rt

// --lang, --scalar, --jacobian and --step of tfgen lmi|sos, with the rules of tfgen's
// other options: a bad value or an option without effect is an error that
// says what it needs.
#pragma once

#include "emit/unit.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace tfgen::convex {

// Parses a subcommand's argv[1..]: a parse error is an InputError (one line,
// exit 2); --help prints and gives the exit status to return.
std::optional<int> parse_subcommand(CLI::App& app, int argc, char** argv);

struct VariantArgs {
  std::string lang = "cpp", scalar = "double", step;
  bool jacobian = false;  // --jacobian (ControllerCode::jacobian)
  bool mex() const { return lang == "mex"; }  // --lang mex (ControllerCode::mex)
};

void add_variant_options(CLI::App& app, VariantArgs& a);

// The variant asked for; throws InputError for a bad value and for --step
// (u(x) is a static state feedback: there is nothing to step).
Variant variant_of(const CLI::App& app, const VariantArgs& a);

// With --lang mex the controller's name (the problem file's "name") is also a
// MATLAB/Octave function: the one rule for names (emit/names.hpp) with mex.
void check_variant_name(const VariantArgs& a, const std::string& file, const std::string& name);

// --lang, --scalar and --jacobian shape an emitted controller: an error when the command
// (`what`, e.g. "--check") writes none.
void refuse_variant(const CLI::App& app, const std::string& what);

}  // namespace tfgen::convex

// The command lines' shared rule for CLI11 parsing: --help prints and exits
// 0; a parse error or a broken option rule (cli/option_rules.hpp: an option
// given twice, an option without effect) is one line "PROG: error: ..." and
// exit 2.
#pragma once

#include "cli/option_rules.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

namespace tfgen::rt {

// -1 when the command may go on, else the exit status.
inline int parse_command_line(CLI::App& app, int argc, char** argv, const char* prog) {
  try {
    if (const auto rc = tfgen::cli::parse_options(app, argc, argv)) return *rc;
  } catch (const tfgen::cli::OptionError& e) {
    std::fprintf(stderr, "%s: error: %s\n", prog, e.what());
    return 2;
  }
  return -1;
}

}  // namespace tfgen::rt

// The command lines' shared rule for CLI11 parsing: --help prints and exits
// 0; a parse error is one line "PROG: error: ..." and exit 2.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

namespace tfgen::rt {

// -1 when the command may go on, else the exit status.
inline int parse_command_line(CLI::App& app, int argc, char** argv, const char* prog) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    if (const auto nl = msg.find('\n'); nl != std::string::npos) msg.resize(nl);
    std::fprintf(stderr, "%s: error: %s\n", prog, msg.c_str());
    return 2;
  }
  return -1;
}

}  // namespace tfgen::rt

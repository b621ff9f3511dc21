// One rule for options, shared by every command line (tfgen and tfgen
// lmi|sos|analyze|strict, tfsim and tfsim state|strict|merge; docs/generator.md
// and docs/runtime.md, "Options"):
//   - an option given twice is refused, unless it is a list by design (a
//     std::vector option such as tfsim strict --theta);
//   - an option without effect is refused with a line naming what it needs:
//     CLI11's ->needs(other) and ->excludes(other) when it is another option,
//     needs() below when it is a value of another option;
//   - a parse error is one line, without CLI11's usage text.
// Header-only, over CLI11, so that the runtime's command lines share it.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <stdexcept>
#include <string>

namespace tfgen::cli {

// A broken option rule or a parse error: one line, exit 2.
struct OptionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The first line of a CLI11 message, in our words for needs and excludes.
inline std::string option_message(const CLI::ParseError& e) {
  std::string m = e.what();
  if (const auto nl = m.find('\n'); nl != std::string::npos) m.resize(nl);
  if (dynamic_cast<const CLI::RequiresError*>(&e)) {
    if (const auto k = m.find(" requires "); k != std::string::npos)
      return m.substr(0, k) + " needs " + m.substr(k + 10) + " (it has no effect without it)";
  }
  if (dynamic_cast<const CLI::ExcludesError*>(&e)) {
    if (const auto k = m.find(" excludes "); k != std::string::npos)
      return m.substr(0, k) + " and " + m.substr(k + 10) + " contradict (give one)";
  }
  return m;
}

// A list by design takes many values; any other option takes one.
inline bool is_list(const CLI::Option* o) { return o->get_items_expected_max() > 1; }

// Parses argv by the rule. --help: prints and returns the exit status;
// otherwise std::nullopt, or OptionError for a parse error, a repeated
// option or a broken ->needs / ->excludes.
inline std::optional<int> parse_options(CLI::App& app, int argc, const char* const* argv) {
  // CLI11 would refuse a repeat in its own words, or keep the last value of
  // a flag: take all here and refuse below in one line.
  for (CLI::Option* o : app.get_options())
    if (!is_list(o)) o->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    throw OptionError(option_message(e));
  }
  for (const CLI::Option* o : app.get_options())
    if (!is_list(o) && o->count() > 1)
      throw OptionError(o->get_name() + " is given " + std::to_string(o->count()) + " times (give it once)");
  return std::nullopt;
}

// An option whose effect depends on another option's value: refused,
// naming what it needs ("--rtol needs --integrator adaptive"), unless
// `effect` holds.
inline void needs(const CLI::App& app, const std::string& option, bool effect, const std::string& what) {
  if (app.count(option) > 0 && !effect) throw OptionError(option + " needs " + what + " (it has no effect without it)");
}

}  // namespace tfgen::cli

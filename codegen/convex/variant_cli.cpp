#include "convex/variant_cli.hpp"

#include "cli/option_rules.hpp"
#include "emit/names.hpp"
#include "emit/numbers.hpp"

namespace tfgen::convex {

std::optional<int> parse_subcommand(CLI::App& app, int argc, char** argv) {
  try {
    return cli::parse_options(app, argc - 1, argv + 1);  // the one rule for options
  } catch (const cli::OptionError& e) {
    throw InputError(e.what());
  }
}
namespace {
bool given(const CLI::App& app, const char* option) { return app.count(option) > 0; }
}  // namespace

void add_variant_options(CLI::App& app, VariantArgs& a) {
  app.add_option("--lang", a.lang, "cpp (default: NAME.hpp, namespace NAME), c (NAME.h, C99, static inline\n"
                                   "functions prefixed NAME_) or mex (NAME.h and the MATLAB/Octave gateway\n"
                                   "NAME_mex.c, NAME_slots.m; double only) (e.g. --lang c)");
  app.add_option("--scalar", a.scalar, "double (default) or float: the type of every slot, float literals and\n"
                                       "float math functions throughout (e.g. --scalar float)");
  app.add_flag("--jacobian", a.jacobian, "also emit jacobian(in, par, jac): du[k]/dx[i] at jac[k * N_IN + i], and\n"
                                         "its sparsity pattern in the manifest (docs/generator.md)");
  app.add_option("--step", a.step, "not available: u(x) is a static state feedback (an error if given)");
}

Variant variant_of(const CLI::App& app, const VariantArgs& a) {
  if (given(app, "--step"))
    throw InputError("--step: u(x) is a static state feedback with no state of its own to integrate; leave --step out");
  Variant v;
  if (a.lang == "c" || a.lang == "mex") v.lang = Lang::C;  // mex: NAME.h and its gateway (ControllerCode::mex)
  else if (a.lang != "cpp") throw InputError("--lang '" + a.lang + "' is not 'cpp', 'c' or 'mex'");
  if (a.scalar == "float") v.scalar = Scalar::Float;
  else if (a.scalar != "double") throw InputError("--scalar '" + a.scalar + "' is not 'double' or 'float'");
  if (a.lang == "mex" && v.scalar == Scalar::Float)
    throw InputError("--lang mex and --scalar float contradict: MATLAB and Octave pass doubles to a MEX function");
  return v;
}

void check_variant_name(const VariantArgs& a, const std::string& file, const std::string& name) {
  if (a.mex()) check_name(file + ": name", name, NameRole::Controller, true);
}

void refuse_variant(const CLI::App& app, const std::string& what) {
  for (const char* o : {"--lang", "--scalar", "--jacobian"})
    if (given(app, o))
      throw InputError(std::string(o) + " shapes an emitted controller and " + what +
                       " writes none (it has no effect there)");
}

}  // namespace tfgen::convex

// The command line of the strict-feedback design: options, their rules, the
// calls into problem, generate and plant, and the files written all or none.
#include "strict/cli.hpp"

#include "cli/option_rules.hpp"
#include "emit/names.hpp"
#include "emit/numbers.hpp"
#include "emit/write.hpp"
#include "strict/generate.hpp"
#include "strict/plant.hpp"
#include "strict/problem.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>

namespace tfgen::strict {
namespace {

struct Args {
  std::string file, out = ".", name, lang = "cpp", scalar = "double", step;
  bool jacobian = false, plant = false, stats = false;
};

void add_options(CLI::App& app, Args& a) {
  app.add_option("FILE", a.file, "problem file (JSON, spec strict-feedback.md section 4)")->required();
  app.add_option("--out", a.out, "output directory, created if missing (default: .)");
  app.add_option("--name", a.name, "controller name, a C identifier (default: the file's \"name\")");
  app.add_option("--lang", a.lang, "cpp (default: NAME.hpp, namespace NAME), c (NAME.h, C99, prefix NAME_) or mex\n"
                                   "(NAME.h and the MATLAB/Octave gateway NAME_mex.c, NAME_slots.m; double only)");
  app.add_option("--scalar", a.scalar, "double (default) or float: the type of every slot");
  app.add_option("--step", a.step, "also write NAME_step.hpp (C: NAME_step.h): theta_hat integrated over one\n"
                                   "control period by euler or rk4, x and yr held (e.g. --step rk4)");
  app.add_flag("--jacobian", a.jacobian, "also write jacobian(in, par, jac) into the header and its pattern into the manifest");
  app.add_flag("--plant", a.plant, "also write NAME_plant.hpp: the true plant x_dot(x, u, theta), C++ double (tfsim strict)");
  app.add_flag("--stats", a.stats, "print generation statistics as one JSON line on stdout");
}

Options options_of(const CLI::App& app, const Args& a) {
  Options o;
  if (a.lang == "c" || a.lang == "mex") o.variant.lang = Lang::C;
  else if (a.lang != "cpp") throw InputError("--lang '" + a.lang + "' is not 'cpp', 'c' or 'mex'");
  o.mex = a.lang == "mex";
  if (o.mex && a.scalar == "float")
    throw InputError("--lang mex and --scalar float contradict: MATLAB and Octave pass doubles to a MEX function");
  if (a.scalar == "float") o.variant.scalar = Scalar::Float;
  else if (a.scalar != "double") throw InputError("--scalar '" + a.scalar + "' is not 'double' or 'float'");
  if (a.step == "euler") o.step = StepMethod::Euler;
  else if (a.step == "rk4") o.step = StepMethod::RK4;
  else if (app.count("--step")) throw InputError("--step '" + a.step + "' is not 'euler' or 'rk4'");
  o.jacobian = a.jacobian;
  if (app.count("--name")) check_name("--name", a.name, NameRole::Controller, o.mex);
  if (a.out.empty()) throw InputError("--out is empty (give a directory, e.g. --out .)");
  // The canonical command for the header: what shapes the files, not where they go.
  o.command = "tfgen strict " + a.file + (app.count("--name") ? " --name " + a.name : "") +
              (o.mex ? " --lang mex" : o.variant.lang == Lang::C ? " --lang c" : "") + (o.variant.scalar == Scalar::Float ? " --scalar float" : "") +
              (o.step ? " --step " + a.step : "") + (a.jacobian ? " --jacobian" : "");
  return o;
}

void print_stats(const Problem& pr, const Generated& g, double seconds) {
  std::printf("{\"name\": \"%s\", \"n\": %zu, \"p\": %zu, \"seconds\": %.4f, \"dag_nodes\": %zu, \"temporaries\": %zu, "
              "\"ops\": %ld, \"adds\": %ld, \"muls\": %ld, \"divs\": %ld, \"pows\": %ld, \"funcs\": %ld, "
              "\"header_bytes\": %zu}\n",
              pr.name.c_str(), pr.n(), pr.p(), seconds, g.dag_nodes, g.temps, g.ops.total(), g.ops.adds, g.ops.muls,
              g.ops.divs, g.ops.pows, g.ops.funcs, g.header_bytes);
}

int run(const CLI::App& app, const Args& a) {
  const Options o = options_of(app, a);
  const auto t0 = std::chrono::steady_clock::now();
  Problem pr = read_problem(a.file);
  if (app.count("--name")) pr.name = a.name;
  else check_name(a.file + ": name", pr.name, NameRole::Controller, o.mex);  // --lang mex: a MATLAB function too
  const Generated g = generate(pr, o);
  std::vector<OutputFile> files;
  for (const auto& [name, text] : g.files) files.push_back({name, text});
  PlantCode plant;
  if (a.plant) {
    plant = plant_code(pr);
    files.push_back({plant.name + ".hpp", plant.header});
  }
  write_atomically(a.out, files);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (a.stats) print_stats(pr, g, seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tfgen strict: adaptive backstepping (tuning functions, KKK95 Table 4.1) for a nonlinear plant in\n"
               "parametric strict-feedback form (spec strict-feedback.md). Writes NAME.hpp and NAME.json.\n\n"
               "Example:\n  tfgen strict examples/strict/kkk_x1sq.json --plant --out build/kkk\n",
               "tfgen strict"};
  Args a;
  add_options(app, a);
  try {
    if (const auto rc = cli::parse_options(app, argc - 1, argv + 1)) return *rc;  // the one rule for options
  } catch (const cli::OptionError& e) {
    std::fprintf(stderr, "tfgen: error: %s\n", e.what());
    return 2;
  }
  try {
    return run(app, a);
  } catch (const std::exception& e) {
    std::string why = e.what();
    if (const auto nl = why.find('\n'); nl != std::string::npos) why.resize(nl);
    std::fprintf(stderr, "tfgen: error: %s\n", why.c_str());
    return 2;
  }
}

}  // namespace tfgen::strict

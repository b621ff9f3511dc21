// tfgen: command-line front end of the generator.
//
// One rule for options (docs/generator.md, cli/option_rules.hpp): an option
// given twice is an error; an option that has no effect in the given
// combination is an error naming the option it needs (CLI11's ->needs where
// that is another option: --k, --format, --degrees-only, --no-leading need
// --sensitivity); options that contradict each other are an error naming
// both; every check runs before anything is generated or written.
#include "convex/convex.hpp"  // tfgen lmi | sos | analyze (codegen/convex)
#include "strict/cli.hpp"     // tfgen strict (codegen/strict)
#include "roa/roa.hpp"        // tfgen roa (codegen/roa)
#include "tf/generate.hpp"
#include "tf/layout.hpp"
#include "tf/sensitivity.hpp"
#include "version.hpp"
#include "cli/option_rules.hpp"
#include "emit/names.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace {

constexpr const char* kDescription =
    "tfgen: generates adaptive tuning-functions backstepping controllers\n"
    "(Krstic-Kanellakopoulos-Kokotovic 1995) for a linear plant y = B(s)/A(s) u\n"
    "of order n and relative degree rho, as flat, self-contained C++ (or C99).\n\n"
    "Example:\n"
    "  tfgen --n 3 --rho 3 --known a0=0 --out build/ctl\n"
    "  # writes build/ctl/tf_n3_m0.hpp and build/ctl/tf_n3_m0.json\n"
    "  tfgen --n 3 --rho 3 --known a0=0 --name plant_ctl --lang c --scalar float --step rk4\n"
    "  # writes plant_ctl.h, plant_ctl_step.h (one call per control period) and plant_ctl.json\n\n"
    "Subcommands: tfgen lmi|sos|analyze FILE (convex synthesis, docs/convex.md),\n"
    "tfgen strict FILE (nonlinear plants in strict-feedback form, docs/strict-feedback.md),\n"
    "tfgen roa FILE (certified regions of attraction, docs/roa.md);\n"
    "each has --help.\n";

using tfgen::SpecError;  // every bad input is a SpecError with a one-line message

int fail(const std::string& message) {
  std::fprintf(stderr, "tfgen: error: %s\n", message.c_str());
  return 2;
}

// The command line as given.
struct Args {
  int n = 0, rho = 0, m = -1;
  std::string known, out = ".", name, design = "ideal";
  bool stats = false, version = false;
  std::string sensitivity, k_text, format = "text";
  bool degrees_only = false, no_leading = false;
  std::string lang = "cpp", scalar = "double", step;
  bool jacobian = false, forward_jacobian = false;
  std::string sampling_from;
};

void add_options(CLI::App& app, Args& a) {
  app.add_option("--n", a.n, "plant order n >= 1 (e.g. --n 3)");
  app.add_option("--rho", a.rho, "relative degree 1 <= rho <= n (e.g. --rho 3); or give --m");
  app.add_option("--m", a.m, "degree of B(s), 0 <= m < n; rho = n - m (e.g. --n 4 --m 2)");
  app.add_option("--known", a.known,
                 "known plant coefficients folded in as constants, any entry of\n"
                 "theta = [b_m..b_0, a_{n-1}..a_0] but b_m (e.g. --known a0=0,b1=2.5)");
  app.add_option("--out", a.out, "output directory, created if missing (default: .; e.g. --out build/ctl)");
  app.add_option("--name", a.name,
                 "controller name, a C identifier that is not a keyword, not reserved and not std\n"
                 "(default: tf_n<n>_m<m>; e.g. --name plant_ctl)");
  app.add_option("--design", a.design, "ideal (spec section 3, default) or robust (spec section 4: sigma-modification, g0)");
  app.add_option("--lang", a.lang, "cpp (default: NAME.hpp, namespace NAME), c (NAME.h, C99, static inline\nfunctions prefixed NAME_) or mex (NAME.h and the MATLAB/Octave gateway NAME_mex.c,\nNAME_slots.m; double only) (e.g. --lang c)");
  app.add_option("--scalar", a.scalar, "double (default) or float: the type of every slot, float literals and\nfloat math functions throughout (e.g. --scalar float)");
  app.add_option("--step", a.step,
                 "also write NAME_step.hpp (C: NAME_step.h): a caller-owned State and\n"
                 "step(state, y, yr, par, dt), one control period by forward Euler or RK4\n"
                 "with y, yr and u held; euler or rk4 is what step() uses, both are\n"
                 "always there as step_euler and step_rk4 (e.g. --step rk4)");
  app.add_option("--sampling-from", a.sampling_from,
                 "with --step: quote the sampling limits of a tfsim run of this controller\n"
                 "(its summary.json: the largest stable dt of step_euler and step_rk4 for\n"
                 "that plant and those gains) in the step file's banner (e.g. --sampling-from\n"
                 "runs/main/a1_5/summary.json)");
  app.add_flag("--jacobian", a.jacobian,
               "also write jacobian(in, par, jac) into the header (C: NAME_jacobian): d out[k] / d in[i]\n"
               "at jac[k * N_IN + i], and its sparsity pattern into the manifest (e.g. --jacobian)");
  app.add_flag("--forward-jacobian", a.forward_jacobian,
               "jacobian(in, par, jac) as --jacobian, computed at run time by forward-mode\n"
               "differentiation of eval (eval's body on dual numbers) instead of emitted\n"
               "derivative code: compiles several times faster at n = rho >= 4; C++ in double,\n"
               "ideal design (e.g. --forward-jacobian)");
  app.add_flag("--stats", a.stats, "print generation statistics as one JSON line on stdout, including the\noperation count of u and the update laws alone (e.g. --stats); not with --sensitivity");
  CLI::Option* sensitivity = app.add_option("--sensitivity", a.sensitivity,
                 "analyse the control law's sensitivity to one input (spec section 6): eta1 or\n"
                 "eta[1], y, lambda2, theta_hat3, rho_hat, or all; prints the degrees of (5.20)\n"
                 "and nu_{1,J}, writes NAME_sens_<input>.hpp evaluating every nu_ij (e.g.\n"
                 "--sensitivity eta1 --k 3,3,1); ideal design only");
  app.add_option("--k", a.k_text,
                 "--sensitivity: filter gains k1,...,kn, K(s) = s^n + k1 s^(n-1) + ... + kn\n"
                 "Hurwitz (default: K(s) = (s+4)^n)")
      ->needs(sensitivity);
  app.add_option("--format", a.format, "--sensitivity output: text (default) or json")->needs(sensitivity);
  app.add_flag("--degrees-only", a.degrees_only, "--sensitivity: degrees and ranges only, no nu_{1,J} and no code")
      ->needs(sensitivity);
  app.add_flag("--no-leading", a.no_leading,
               "--sensitivity: degrees and the code for every nu_ij, without the closed form of nu_{1,J}\n"
               "(which GiNaC does not reach for n = rho = 4); not with --degrees-only")
      ->needs(sensitivity);
  app.add_flag("--version", a.version, "print the version and exit (no other option)");
  app.footer(fmt::format("Largest supported sizes: n <= {}, rho <= {}. Exit status 2 on bad input.",
                         tfgen::kMaxN, tfgen::kMaxRho));
}

// ---- Option checks: each throws SpecError naming the option(s) -------------

bool given(const CLI::App& app, const char* option) { return app.count(option) > 0; }

// --version prints the version and nothing else: any other option is ignored.
void check_version_alone(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options())
    if (o->count() > 0 && o->get_name() != "--version" && o->get_name() != "--help")
      throw SpecError("--version takes no other option (got " + o->get_name() + ")");
}

// ρ from --rho or --m = n − ρ (both if they agree).
int relative_degree(const CLI::App& app, const Args& a) {
  if (!given(app, "--n")) throw SpecError("--n is required (plant order)");
  if (!given(app, "--rho") && !given(app, "--m")) throw SpecError("give --rho or --m");
  if (!given(app, "--m")) return a.rho;
  if (a.m < 0 || a.m >= a.n) throw SpecError(fmt::format("--m {} must satisfy 0 <= m < n = {}", a.m, a.n));
  if (given(app, "--rho") && a.rho != a.n - a.m)
    throw SpecError(fmt::format("--rho {} contradicts --n {} --m {}", a.rho, a.n, a.m));
  return a.n - a.m;
}

tfgen::DesignKind design_kind(const std::string& design) {
  if (design == "ideal") return tfgen::DesignKind::Ideal;
  if (design == "robust") return tfgen::DesignKind::Robust;
  throw SpecError("--design '" + design + "' is not 'ideal' or 'robust'");
}

tfgen::OutputOptions output_options(const CLI::App& app, const Args& a) {
  tfgen::OutputOptions output;
  if (a.lang == "c") output.lang = tfgen::Lang::C;
  else if (a.lang == "mex") output.lang = tfgen::Lang::C, output.mex = true;  // NAME.h and its gateway
  else if (a.lang != "cpp") throw SpecError("--lang '" + a.lang + "' is not 'cpp', 'c' or 'mex'");
  if (a.scalar == "float") output.scalar = tfgen::Scalar::Float;
  else if (a.scalar != "double") throw SpecError("--scalar '" + a.scalar + "' is not 'double' or 'float'");
  if (output.mex && output.scalar == tfgen::Scalar::Float)
    throw SpecError("--lang mex and --scalar float contradict: MATLAB and Octave pass doubles to a MEX function");
  if (a.step == "euler") output.step = tfgen::StepMethod::Euler;
  else if (a.step == "rk4") output.step = tfgen::StepMethod::RK4;
  else if (given(app, "--step")) throw SpecError("--step '" + a.step + "' is not 'euler' or 'rk4'");
  if (a.jacobian && a.forward_jacobian)
    throw SpecError("--jacobian and --forward-jacobian contradict: give one (both write jacobian())");
  output.jacobian = a.jacobian || a.forward_jacobian;
  if (a.forward_jacobian) output.jacobian_mode = tfgen::JacobianMode::Forward;
  if (a.forward_jacobian && (output.lang != tfgen::Lang::Cpp || output.scalar != tfgen::Scalar::Double || a.design != "ideal"))
    throw SpecError("--forward-jacobian is available for the C++ double variant of the ideal design only "
                    "(--jacobian for the others)");
  return output;
}

// With --sensitivity no controller is generated: the controller's options
// have no effect, and the analysis is of the ideal design only.
void check_sensitivity_combination(const CLI::App& app, const Args& a, tfgen::DesignKind kind) {
  if (!given(app, "--sensitivity")) return;
  for (const char* o : {"--lang", "--scalar", "--step", "--jacobian", "--forward-jacobian", "--sampling-from"})
    if (given(app, o)) throw SpecError(std::string(o) + " applies to the controller, not to --sensitivity");
  if (given(app, "--stats"))
    throw SpecError("--stats and --sensitivity: --stats reports a controller's generation, which --sensitivity does not run");
  if (kind != tfgen::DesignKind::Ideal)
    throw SpecError("--sensitivity analyses the ideal design only, not --design robust");
  if (a.format != "text" && a.format != "json") throw SpecError("--format '" + a.format + "' is not 'text' or 'json'");
  if (a.degrees_only && a.no_leading)
    throw SpecError("--degrees-only and --no-leading contradict (--degrees-only writes no code, --no-leading "
                    "writes the code without nu_{1,J}): give one");
  if (a.degrees_only && given(app, "--name"))
    throw SpecError("--name has no effect with --degrees-only, which writes no file");
}

// The robust design is printed in double only (tfgen::generate).
void check_robust_variant(tfgen::DesignKind kind, const Args& a) {
  if (kind == tfgen::DesignKind::Robust && a.scalar == "float")
    throw SpecError("--scalar float is not available for --design robust yet");
}

// An explicit --name or --out must say something; --name "" is not the default.
void check_not_empty(const CLI::App& app, const Args& a) {
  if (given(app, "--name") && a.name.empty())
    throw SpecError("--name is empty (give a C identifier, or leave --name out for tf_n<n>_m<m>)");
  if (a.out.empty()) throw SpecError("--out is empty (give a directory, e.g. --out .)");
}

// The output directory can be created (or written) before anything is
// generated: its nearest existing ancestor is a writable directory.
void check_out_dir(const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(out, ec);
  while (!p.empty() && !fs::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
  const bool is_out = fs::equivalent(p, fs::absolute(out, ec), ec);
  if (!fs::is_directory(p, ec))
    throw SpecError("cannot create output directory '" + out + "': '" + p.string() + "' is not a directory");
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    throw SpecError((is_out ? "cannot write to output directory '" : "cannot create output directory '") + out +
                    "': '" + p.string() + "' is not writable");
}

// With --scalar float every known value is written as a float literal.
void check_known_in_float(const tfgen::Spec& spec, const tfgen::OutputOptions& output) {
  if (output.scalar != tfgen::Scalar::Float) return;
  for (const auto& [i, v] : spec.known)
    tfgen::check_representable(v, "--known " + spec.theta_name(i) + "=" + spec.known_text.at(i),
                               tfgen::Precision::Float);
}

// ---- Filter gains -----------------------------------------------------------

// K(s) = s^n + k_1 s^{n−1} + ... + k_n is Hurwitz: the exact Routh test, every
// entry of the first column of the Routh array positive.
bool hurwitz(const std::vector<cln::cl_RA>& k) {
  std::vector<cln::cl_RA> c{1};
  c.insert(c.end(), k.begin(), k.end());
  const std::size_t n = k.size(), width = n / 2 + 1;
  std::vector<std::vector<cln::cl_RA>> row(n + 1, std::vector<cln::cl_RA>(width + 1, 0));
  for (std::size_t j = 0; j <= n; ++j) row[j % 2][j / 2] = c[j];
  for (std::size_t i = 0; i <= n; ++i) {
    if (i >= 2)
      for (std::size_t j = 0; j < width; ++j)
        row[i][j] = (row[i - 1][0] * row[i - 2][j + 1] - row[i - 2][0] * row[i - 1][j + 1]) / row[i - 1][0];
    if (!cln::plusp(row[i][0])) return false;
  }
  return true;
}

// --k as exact rationals (default K(s) = (s + 4)^n, the runtime's default).
std::vector<cln::cl_RA> filter_gains(const std::string& text, int n) {
  std::vector<cln::cl_RA> k;
  if (text.empty()) {
    cln::cl_RA binom = 1;
    for (int i = 1; i <= n; ++i) {
      binom = binom * (n - i + 1) / i;
      k.push_back(binom * cln::expt(cln::cl_RA(4), i));
    }
    return k;
  }
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    try {
      k.push_back(tfgen::parse_rational(text.substr(start, comma - start)));
    } catch (const SpecError& e) {
      throw SpecError(std::string("--k: ") + e.what());
    }
    start = comma + 1;
  }
  if (static_cast<int>(k.size()) != n) throw SpecError(fmt::format("--k: expected {} comma-separated gains", n));
  if (!hurwitz(k))
    throw SpecError("--k: K(s) = s^n + k1 s^(n-1) + ... + kn is not Hurwitz (the K-filters need A0 stable)");
  return k;
}

// ---- The two commands -------------------------------------------------------

// "eta1" → "eta[1]", "theta_hat2" → "theta_hat[2]"; other names unchanged.
std::string slot_name(const std::string& s) {
  std::size_t d = s.size();
  while (d > 0 && std::isdigit(static_cast<unsigned char>(s[d - 1]))) --d;
  if (d == 0 || d == s.size() || s.find('[') != std::string::npos) return s;
  return s.substr(0, d) + "[" + s.substr(d) + "]";
}

std::vector<std::string> sensitivity_inputs(const tfgen::Spec& spec, const std::string& which) {
  if (which == "all") return tfgen::sensitivity_inputs(spec);
  const std::string x = slot_name(which);
  const std::vector<std::string>& in = tfgen::Layout(spec).in;
  if (std::find(in.begin(), in.end(), x) == in.end())
    throw SpecError("--sensitivity: '" + x + "' is not an input of the control law");
  return {x};
}

void print_sensitivity_text(const tfgen::Sensitivity& s, const Args& a) {
  std::printf("%s: I = %d (degree in eps), J = %d (degree in kappa)\n", s.input.c_str(), s.I, s.J);
  for (std::size_t i = 0; i < s.j_range.size(); ++i)
    std::printf("  eps^%zu: kappa^%d .. kappa^%d\n", i + 1, s.j_range[i].first, s.j_range[i].second);
  if (s.has_leading) std::printf("  nu_{1,%d} = %s\n", s.J, s.leading_text.c_str());
  else if (s.I == 0) std::printf("  no nu_ij: u does not depend on %s for these k\n", s.input.c_str());
  else if (a.no_leading) std::printf("  nu_{1,%d}: not derived (--no-leading)\n", s.J);
}

int run_sensitivity(const tfgen::Spec& spec, const std::vector<cln::cl_RA>& k, const Args& a) {
  tfgen::SensitivityOptions opt;
  opt.k = k;
  opt.leading = !a.degrees_only && !a.no_leading;
  std::vector<tfgen::Sensitivity> results;
  for (const auto& x : sensitivity_inputs(spec, a.sensitivity))
    results.push_back(tfgen::analyze_sensitivity(spec, x, opt));
  // The code for every ν_ij, one header per input.
  for (const auto& s : results) {
    if (a.degrees_only) break;
    const tfgen::SensitivityCode code = tfgen::sensitivity_code(spec, s.input, "", tfgen::k_argument(opt.k));
    tfgen::Generated g;
    g.header_file = code.name + ".hpp";
    g.header = code.header;
    g.manifest_file = code.name + ".json";
    g.manifest = tfgen::sensitivity_json(s) + "\n";
    tfgen::write_atomically(a.out, g);
  }
  // JSON: one document, the input's object, or {"inputs": [...]} for all.
  if (a.format == "json") {
    std::printf("%s\n", (a.sensitivity == "all" ? tfgen::sensitivity_json(results)
                                                : tfgen::sensitivity_json(results[0])).c_str());
    return 0;
  }
  for (const auto& s : results) print_sensitivity_text(s, a);
  return 0;
}

// --stats with --jacobian: its operation count and nonzero entries.
std::string jacobian_stats(const tfgen::Generated& g, const tfgen::OutputOptions& output) {
  if (!output.jacobian) return "";
  return fmt::format(", \"jacobian_ops\": {}, \"jacobian_nonzeros\": {}", g.jacobian_ops.total(), g.jacobian_nonzeros);
}

int run_generate(const tfgen::Spec& spec, const tfgen::OutputOptions& output, const Args& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const tfgen::Generated g = tfgen::generate(spec, output);
  tfgen::write_atomically(a.out, g);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (a.stats) {
    const tfgen::OpCount control = tfgen::control_op_count(spec);
    std::printf(
        "{\"name\": \"%s\", \"n\": %d, \"rho\": %d, \"seconds\": %.4f, \"dag_nodes\": %zu, "
        "\"temporaries\": %zu, \"ops\": %ld, \"adds\": %ld, \"muls\": %ld, \"ops_u_update\": %ld, "
        "\"header_bytes\": %zu%s}\n",
        spec.name.c_str(), spec.n, spec.rho(), secs, g.reachable_nodes, g.temps, g.ops.total(), g.ops.adds,
        g.ops.muls, control.total(), g.header.size(), jacobian_stats(g, output).c_str());
  }
  return 0;
}

// Every check, then the one command the options ask for.
int run(const CLI::App& app, const Args& a) {
  const int rho = relative_degree(app, a);
  const tfgen::DesignKind kind = design_kind(a.design);
  tfgen::OutputOptions output = output_options(app, a);
  check_sensitivity_combination(app, a, kind);
  if (given(app, "--sampling-from") && output.step == tfgen::StepMethod::None)
    throw SpecError("--sampling-from needs --step (it quotes the run's limits in the step file)");
  check_robust_variant(kind, a);
  check_not_empty(app, a);
  const tfgen::Spec spec = tfgen::make_spec(a.n, rho, a.known, kind, a.name);
  if (output.mex) tfgen::check_name("--name", spec.name, tfgen::NameRole::Controller, true);  // a MATLAB function too
  check_known_in_float(spec, output);
  if (given(app, "--sampling-from")) output.sampling = tfgen::read_sampling_limits(a.sampling_from, spec);
  if (given(app, "--sensitivity")) {
    const std::vector<cln::cl_RA> k = filter_gains(a.k_text, spec.n);
    sensitivity_inputs(spec, a.sensitivity);  // a bad input name, before any derivation
    if (!a.degrees_only) check_out_dir(a.out);
    return run_sensitivity(spec, k, a);
  }
  check_out_dir(a.out);
  return run_generate(spec, output, a);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "strict") return tfgen::strict::main(argc, argv);
  if (argc > 1 && std::string(argv[1]) == "roa") return tfgen::roa::main(argc, argv);
  if (argc > 1 && (std::string(argv[1]) == "lmi" || std::string(argv[1]) == "sos" || std::string(argv[1]) == "analyze"))
    return tfgen::convex::main(argc, argv);
  CLI::App app{kDescription, "tfgen"};
  Args a;
  add_options(app, a);
  try {
    if (const auto rc = tfgen::cli::parse_options(app, argc, argv)) return *rc;  // the one rule for options
  } catch (const tfgen::cli::OptionError& e) {
    return fail(e.what());
  }
  try {
    if (a.version) {
      check_version_alone(app);
      std::printf("tfgen %s\n", TFGEN_VERSION);
      return 0;
    }
    return run(app, a);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}

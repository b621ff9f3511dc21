// tfgen lmi FILE ... | tfgen sos FILE ...: the command line of convex synthesis.
#include "convex/convex.hpp"
#include "convex/emit.hpp"
#include "convex/lmi.hpp"
#include "convex/problem.hpp"
#include "convex/sos_cli.hpp"
#include "convex/analyze.hpp"
#include "convex/variant_cli.hpp"
#include "emit/numbers.hpp"

#include <CLI/CLI.hpp>
#include <cln/real.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>

namespace tfgen::convex {
namespace {

std::string row_text(const Eigen::MatrixXd& M, int i) {
  std::string s;
  for (int j = 0; j < M.cols(); ++j) s += fmt::format("{}{:12.6g}", j ? " " : "", M(i, j));
  return s;
}

void print_matrix(const char* name, const Eigen::MatrixXd& M) {
  for (int i = 0; i < M.rows(); ++i) std::printf("%-4s [%s ]\n", i ? "" : name, row_text(M, i).c_str());
}

Eigen::MatrixXd eig_of(const RatMatrix& M) {
  Eigen::MatrixXd E(M.size(), M.empty() ? 0 : M[0].size());
  for (std::size_t i = 0; i < M.size(); ++i)
    for (std::size_t j = 0; j < M[i].size(); ++j) E(i, j) = cln::double_approx(M[i][j]);
  return E;
}

ControllerCode lmi_code(const Problem& pr, const LmiResult& r, const std::string& command) {
  ControllerCode c{pr.name, "lmi", pr.x, {}, pr.states, {}, pr.inputs, {}, command, "", {}, {}};
  nlohmann::ordered_json K = nlohmann::ordered_json::array(), Kexact = K;
  for (int k = 0; k < r.K.rows(); ++k) {
    GiNaC::ex u = 0;
    K.push_back(nlohmann::ordered_json::array());
    Kexact.push_back(nlohmann::ordered_json::array());
    for (int l = 0; l < r.K.cols(); ++l) {
      const Rational kk = exact(r.K(k, l));
      u += GiNaC::numeric(kk) * pr.x[static_cast<std::size_t>(l)];
      K.back().push_back(r.K(k, l));
      Kexact.back().push_back(rat_str(kk));
    }
    c.u.push_back(u);
  }
  c.certified = r.check.ok ? "exact (P > 0 and the Lyapunov inequality by exact LDL^T)" : "numerical";
  c.manifest["problem"] = pr.raw;
  c.manifest["controller"] = {{"K", K}, {"K_exact", Kexact}};
  nlohmann::ordered_json P = nlohmann::ordered_json::array();
  for (int i = 0; i < r.P.rows(); ++i) {
    P.push_back(nlohmann::ordered_json::array());
    for (int j = 0; j < r.P.cols(); ++j) P.back().push_back(r.P(i, j));
  }
  c.manifest["lyapunov"] = {{"P", P}, {"decay", rat_str(r.decay)}};
  c.manifest["gain_bound"] = r.gain_bound > 0 ? nlohmann::json(r.gain_bound) : nlohmann::json(nullptr);
  c.manifest["norm_K"] = r.check.norm_K;
  c.manifest["certificate"] = {{"certified", r.check.ok ? "exact" : "numerical"},
                               {"max_real_eig_closed_loop", r.check.max_real_eig},
                               {"min_eig_P", r.check.min_eig_P},
                               {"max_eig_lyapunov", r.check.max_eig_lyap}};
  c.manifest["solver"] = {{"name", "CSDP"}, {"status", status_text(r.sdp.status)}, {"size", r.sizes},
                          {"margin", r.margin}};
  return c;
}

int run_lmi(int argc, char** argv) {
  CLI::App app{"tfgen lmi: LMI synthesis of u = K x (spec convex-synthesis.md section 2)", "tfgen lmi"};
  std::string file, out = ".", decay_text;
  double gain_bound = 0;
  app.add_option("FILE", file, "problem file (JSON, spec section 7)")->required();
  app.add_option("--out", out, "output directory (default .)");
  app.add_option("--decay", decay_text, "decay rate lambda >= 0: every closed-loop eigenvalue left of -lambda\n"
                                        "(default: lmi.decay of the file, else 0)");
  auto* gb = app.add_option("--gain-bound", gain_bound,
                            "bound on ||K|| (largest singular value), through Q >= I and ||L|| <= bound");
  double solver_s = kDefaultSolverSeconds;
  app.add_option("--solver-seconds", solver_s, fmt::format("wall-clock limit of the SDP solves (default {})", kDefaultSolverSeconds));
  VariantArgs va;
  add_variant_options(app, va);
  if (const auto rc = parse_subcommand(app, argc, argv)) return *rc;
  const Variant variant = variant_of(app, va);
  set_solver_seconds(solver_s);
  const Problem pr = read_problem(file);
  check_variant_name(va, file, pr.name);
  if (pr.m() == 0) throw InputError("inputs: missing (tfgen lmi synthesises u = K x)");
  const Rational decay = decay_text.empty() ? pr.lmi.decay : rational_of(decay_text, "--decay");
  if (cln::minusp(decay)) throw InputError("--decay: must be >= 0");
  if (gb->count() && !(gain_bound > 0 && std::isfinite(gain_bound)))
    throw InputError("--gain-bound: must be a finite number > 0");
  const LmiResult r = synthesize_lmi(pr, decay, gain_bound);
  if (!r.lin.from_file) std::printf("linearised at x = 0 (p at the centre of its box):\n");
  print_matrix("A =", eig_of(r.lin.A));
  print_matrix("B =", eig_of(r.lin.B));
  print_matrix("K =", r.K);
  print_matrix("P =", r.P);
  const Eigen::VectorXcd ev = (eig_of(r.lin.A) + eig_of(r.lin.B) * r.K).eigenvalues();
  std::string evs;
  for (int i = 0; i < ev.size(); ++i) evs += fmt::format("{}{:.6g}{:+.6g}i", i ? ", " : "", ev(i).real(), ev(i).imag());
  std::printf("eig(A+BK) = %s\n", evs.c_str());
  std::printf("check: max Re eig(A+BK) = %.6g (must be < %s), min eig P = %.6g, "
              "max eig(P(A+BK) + (A+BK)'P + 2 lambda P) = %.6g; exact LDL^T: %s; ||K|| = %.6g%s\n",
              r.check.max_real_eig, rat_str(-decay).c_str(), r.check.min_eig_P, r.check.max_eig_lyap,
              r.check.exact ? "holds" : ("fails, " + r.check.why).c_str(), r.check.norm_K,
              gain_bound > 0 ? fmt::format(" (bound {})", gain_bound).c_str() : "");
  std::string command = "tfgen lmi " + file;
  if (!decay_text.empty()) command += " --decay " + decay_text;
  if (gb->count()) command += fmt::format(" --gain-bound {}", gain_bound);
  ControllerCode code = lmi_code(pr, r, command);
  code.variant = variant;
  code.jacobian = va.jacobian;
  code.mex = va.mex();
  const EmittedFiles f = emit_controller(code);
  write_files(out, f);
  for (const auto& [name, text] : f.files) std::printf("wrote %s/%s\n", out.c_str(), name.c_str());
  if (!r.check.ok)  // certified only when P > 0 and the Lyapunov inequality hold exactly for K and P as emitted
    throw NotEstablished("the synthesised K has no exact certificate (numerical only: " +
                         (r.check.why.empty() ? std::string("the eigenvalue checks fail") : r.check.why) +
                         "); its files are written, marked numerical");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string sub = argc > 1 ? argv[1] : "";
  try {
    if (sub == "lmi") return run_lmi(argc, argv);
    if (sub == "analyze") return run_analyze(argc, argv);
    return run_sos(argc, argv);
  } catch (const VerdictError& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "tfgen: %s: %s\n", verdict_word(e.verdict), e.what());
    return exit_code(e.verdict);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "tfgen: error: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace tfgen::convex

// tfgen lmi FILE ... | tfgen sos FILE ...: the command line of convex synthesis.
#include "convex/convex.hpp"
#include "convex/emit.hpp"
#include "convex/lmi.hpp"
#include "convex/lmi_design.hpp"
#include "convex/problem.hpp"
#include "convex/sos_cli.hpp"
#include "convex/analyze.hpp"
#include "convex/variant_cli.hpp"
#include "emit/numbers.hpp"
#include "linalg/linalg.hpp"

#include <CLI/CLI.hpp>
#include <cln/real.h>
#include <fmt/format.h>

#include <cmath>
#include <algorithm>
#include <complex>
#include <cstdio>
#include <sstream>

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

std::string poles_text(const Eigen::VectorXcd& ev) {
  std::vector<std::complex<double>> v(ev.data(), ev.data() + ev.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) { return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag(); });
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:.6g}{:+.6g}i", i ? ", " : "", v[i].real(), v[i].imag());
  return s;
}

nlohmann::ordered_json poles_json(const Eigen::VectorXcd& ev) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (int i = 0; i < ev.size(); ++i) a.push_back({ev(i).real(), ev(i).imag()});
  return a;
}

struct LmiArgs {
  std::string file, out = ".", decay_text, objective_text = "min-gain", region_text, x0_text;
  double gain_bound = 0, umax = 0;
  bool robust = false;
};

DesignOptions design_options(const Problem& pr, const LmiArgs& a, const Rational& decay, bool objective_given) {
  DesignOptions o;
  o.objective = objective_of(a.objective_text);
  if (a.gain_bound > 0 && !objective_given) o.objective = Objective::Feasibility;  // the knob of the feasibility solve
  if (a.gain_bound > 0 && o.objective != Objective::Feasibility)
    throw InputError("--gain-bound: only with --objective feasibility (min-gain minimises ||K|| itself)");
  o.decay = decay;
  if (!a.region_text.empty()) o.regions = regions_of(a.region_text);
  if ((o.objective == Objective::H2 || o.objective == Objective::Hinf) && !pr.performance)
    throw InputError(fmt::format("--objective {}: the problem file has no \"performance\" section (Bw, C, D)", a.objective_text));
  o.robust = a.robust;
  if (o.robust && pr.q() == 0) throw InputError("--robust: the problem has no parameters (no box to design over)");
  if (o.robust && pr.lmi.A) throw InputError("--robust: lmi.A and lmi.B of the file do not depend on the parameters");
  if ((a.umax > 0) != !a.x0_text.empty()) throw InputError("--umax and --x0: give both or neither");
  if (!a.x0_text.empty()) {
    if (!(a.umax > 0 && std::isfinite(a.umax))) throw InputError("--umax: must be a finite number > 0");
    o.umax = a.umax;
    std::stringstream ss(a.x0_text);
    std::string item;
    while (std::getline(ss, item, ',')) o.x0.push_back(cln::double_approx(rational_of(item, "--x0")));
    if (o.x0.size() != pr.n()) throw InputError(fmt::format("--x0: must be {} numbers separated by commas (one per state)", pr.n()));
  }
  return o;
}

void print_design(const Problem& pr, const DesignOptions& o, const DesignResult& d) {
  std::printf("objective %s: ", objective_name(o.objective));
  if (o.objective == Objective::MinGain)
    std::printf(d.gain_kqk ? "||K|| <= %.6g (K Q K' <= kappa I with Q >= I, the LMI's bound on ||K||)\n"
                : o.umax > 0 ? "||L|| <= %.6g\n" : "||L|| <= %.6g (with Q >= I, the LMI's bound on ||K||)\n", d.bound);
  else if (o.objective == Objective::H2) std::printf("||T_zw||_2 <= %.8g (LMI); %.8g (Gramian, independent)\n", d.bound, d.h2);
  else if (o.objective == Objective::Hinf) std::printf("||T_zw||_inf < %.8g (LMI); %.8g (Hamiltonian bisection, independent)\n", d.bound, d.hinf);
  else std::printf("margin %.3g\n", d.base.margin);
  for (const auto& g : o.regions) std::printf("region %s\n", g.text.c_str());
  if (o.umax > 0) std::printf("input bound: max |u| on {x'Px <= 1} = %.6g (must be <= %.6g), x0'P x0 = %.6g (must be <= 1)\n",
                              d.u_peak, o.umax, d.x0_level);
  for (std::size_t k = 0; k < d.vertices.size(); ++k) {
    std::string p;
    for (std::size_t i = 0; i < pr.q(); ++i) p += fmt::format("{}{}={:.6g}", i ? " " : "", pr.parameters[i].name, d.vertices[k].p[i]);
    std::printf("vertex %s: eig(A+BK) = %s; %s\n", p.c_str(), poles_text(d.vertices[k].poles).c_str(),
                d.vertices[k].in_regions && d.vertices[k].lyap.ok ? "holds" : "fails");
  }
  if (!d.grid.empty()) {
    std::size_t bad = 0;
    for (const auto& v : d.grid) bad += !v.in_regions;
    std::printf("grid of the box (%zu points, A(p), B(p) %s): %zu with a pole outside the region%s\n", d.grid.size(),
                d.affine ? "affine in p: the vertices decide" : "not affine in p: the vertices are a heuristic", bad,
                o.robust ? "" : " (designed at the centre; --robust designs for the box)");
  }
}

nlohmann::ordered_json design_json(const Problem& pr, const DesignOptions& o, const DesignResult* d) {
  nlohmann::ordered_json j = {{"objective", objective_name(o.objective)}};
  nlohmann::ordered_json regions = nlohmann::ordered_json::array();
  for (const auto& g : o.regions) regions.push_back(g.text);
  j["region"] = regions;
  j["robust"] = o.robust;
  if (o.umax > 0) j["umax"] = o.umax, j["x0"] = o.x0;
  if (!d) return j;
  if (o.objective != Objective::Feasibility) j["bound"] = d->bound;
  if (d->gain_kqk) j["gain_block"] = "K Q K' <= kappa I";
  if (o.objective == Objective::H2) j["h2"] = d->h2;
  if (o.objective == Objective::Hinf) j["hinf"] = d->hinf;
  if (o.umax > 0) j["u_peak"] = d->u_peak, j["x0_level"] = d->x0_level;
  j["poles"] = poles_json(d->centre.poles);
  nlohmann::ordered_json vs = nlohmann::ordered_json::array();
  for (const auto& v : d->vertices)
    vs.push_back({{"p", v.p}, {"poles", poles_json(v.poles)}, {"holds", v.in_regions && v.lyap.ok}});
  if (pr.q() > 0) {
    std::size_t bad = 0;
    for (const auto& v : d->grid) bad += !v.in_regions;
    j["vertices"] = vs;
    j["affine_in_p"] = d->affine;
    j["grid"] = {{"points", d->grid.size()}, {"outside", bad}};
  }
  j["checks_hold"] = d->ok;
  return j;
}

int run_lmi(int argc, char** argv) {
  CLI::App app{"tfgen lmi: LMI synthesis of u = K x (spec convex-synthesis.md section 2)", "tfgen lmi"};
  LmiArgs a;
  app.add_option("FILE", a.file, "problem file (JSON, spec section 7)")->required();
  app.add_option("--out", a.out, "output directory (default .)");
  app.add_option("--decay", a.decay_text, "decay rate lambda >= 0: every closed-loop eigenvalue left of -lambda\n"
                                          "(default: lmi.decay of the file, else 0)");
  auto* ob = app.add_option("--objective", a.objective_text,
                            "min-gain (default: smallest ||K||), feasibility (one point of the LMI), h2 or hinf\n"
                            "(the file's \"performance\" channel)");
  app.add_option("--region", a.region_text, "pole region: halfplane:a,disk:q:r,sector:degrees (their intersection)");
  app.add_flag("--robust", a.robust, "one P for every vertex of the parameter box (quadratic stability)");
  app.add_option("--umax", a.umax, "bound on |u_i| on the invariant ellipsoid through --x0");
  app.add_option("--x0", a.x0_text, "initial state x1,...,xn inside the ellipsoid (with --umax)");
  auto* gb = app.add_option("--gain-bound", a.gain_bound,
                            "with --objective feasibility: bound on ||K||, through Q >= I and ||L|| <= bound");
  double solver_s = kDefaultSolverSeconds;
  app.add_option("--solver-seconds", solver_s, fmt::format("wall-clock limit of the SDP solves (default {})", kDefaultSolverSeconds));
  VariantArgs va;
  add_variant_options(app, va);
  if (const auto rc = parse_subcommand(app, argc, argv)) return *rc;
  const Variant variant = variant_of(app, va);
  set_solver_seconds(solver_s);
  const Problem pr = read_problem(a.file);
  check_variant_name(va, a.file, pr.name);
  if (pr.m() == 0) throw InputError("inputs: missing (tfgen lmi synthesises u = K x)");
  const Rational decay = a.decay_text.empty() ? pr.lmi.decay : rational_of(a.decay_text, "--decay");
  if (cln::minusp(decay)) throw InputError("--decay: must be >= 0");
  if (gb->count() && !(a.gain_bound > 0 && std::isfinite(a.gain_bound)))
    throw InputError("--gain-bound: must be a finite number > 0");
  if (!ob->count() && !pr.lmi.objective.empty()) a.objective_text = pr.lmi.objective;  // the file's lmi.objective
  const DesignOptions o = design_options(pr, a, decay, ob->count() > 0 || !pr.lmi.objective.empty());
  // Today's feasibility solve (re-centred, with --gain-bound) unless a design of spec 2.1 is asked.
  const bool plain = o.objective == Objective::Feasibility && o.regions.empty() && !o.robust && o.umax == 0;
  DesignResult d;
  if (plain) d.base = synthesize_lmi(pr, decay, a.gain_bound), d.ok = d.base.check.ok, d.why = d.base.check.why;
  else d = design_lmi(pr, o);
  const LmiResult& r = d.base;
  if (!r.lin.from_file) std::printf("linearised at x = 0 (p at the centre of its box):\n");
  print_matrix("A =", eig_of(r.lin.A));
  print_matrix("B =", eig_of(r.lin.B));
  print_matrix("K =", r.K);
  print_matrix("P =", r.P);
  const Eigen::VectorXcd ev = linalg::eigenvalues(eig_of(r.lin.A) + eig_of(r.lin.B) * r.K);
  std::printf("eig(A+BK) = %s\n", poles_text(ev).c_str());
  std::printf("check: max Re eig(A+BK) = %.6g (must be < %s), min eig P = %.6g, "
              "max eig(P(A+BK) + (A+BK)'P + 2 lambda P) = %.6g; exact LDL^T: %s; ||K|| = %.6g%s\n",
              r.check.max_real_eig, rat_str(-(plain ? decay : certified_decay(o))).c_str(), r.check.min_eig_P,
              r.check.max_eig_lyap, r.check.exact ? "holds" : ("fails, " + r.check.why).c_str(), r.check.norm_K,
              a.gain_bound > 0 ? fmt::format(" (bound {})", a.gain_bound).c_str() : "");
  if (!plain) print_design(pr, o, d);
  std::string command = "tfgen lmi " + a.file;
  if (!a.decay_text.empty()) command += " --decay " + a.decay_text;
  if (gb->count()) command += fmt::format(" --gain-bound {}", a.gain_bound);
  if (ob->count()) command += " --objective " + a.objective_text;
  if (!a.region_text.empty()) command += " --region \"" + a.region_text + "\"";
  if (a.robust) command += " --robust";
  if (o.umax > 0) command += fmt::format(" --umax {} --x0 {}", a.umax, a.x0_text);
  ControllerCode code = lmi_code(pr, r, command);
  code.manifest["design"] = design_json(pr, o, plain ? nullptr : &d);
  if (!d.ok) code.certified = "numerical", code.manifest["certificate"]["certified"] = "numerical";
  code.variant = variant;
  code.jacobian = va.jacobian;
  code.mex = va.mex();
  const EmittedFiles f = emit_controller(code);
  write_files(a.out, f);
  for (const auto& [name, text] : f.files) std::printf("wrote %s/%s\n", a.out.c_str(), name.c_str());
  if (!d.ok)  // certified only when every check after the solve holds (exactly, where it is the Lyapunov inequality)
    throw NotEstablished("the synthesised K has no exact certificate (numerical only: " +
                         (d.why.empty() ? std::string("the eigenvalue checks fail") : d.why) +
                         "); its files are written, marked numerical");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string sub = argc > 1 ? argv[1] : "";
  return run_with_verdict([&] {
    if (sub == "lmi") return run_lmi(argc, argv);
    if (sub == "analyze") return run_analyze(argc, argv);
    return run_sos(argc, argv);
  });
}

}  // namespace tfgen::convex

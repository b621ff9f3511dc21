// tfgen sos: density synthesis (spec 3.3-3.4) and --check (spec 3.5).
#include "convex/sos_cli.hpp"

#include "cli/option_rules.hpp"

#include "convex/certificate.hpp"
#include "convex/convex.hpp"
#include "convex/emit.hpp"
#include "convex/variant_cli.hpp"
#include "emit/numbers.hpp"

#include <CLI/CLI.hpp>
#include <cln/integer.h>
#include <cln/real.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <optional>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace tfgen::convex {
namespace {

struct SosArgs {
  std::string file, out = ".", check, certificate;
  int digits = 5;
  Variant variant;
  bool jacobian = false, mex = false;
  bool stats = false;
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
const Clock::time_point start = Clock::now();  // tfgen's start: set-up includes parsing the file

// v rounded to `digits` significant decimal digits, exactly.
Rational round_sig(double v, int digits) {
  if (v == 0) return 0;
  const int k = digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(v))));
  const cln::cl_I ten = 10;
  if (k >= 0) return cln::round1(exact(v) * cln::expt_pos(ten, k)) / cln::expt_pos(ten, k);
  return cln::round1(exact(v) / cln::expt_pos(ten, -k)) * cln::expt_pos(ten, -k);
}

std::string poly_text(const std::vector<Unknown>& u, const std::vector<double>& c, std::size_t input,
                      const std::vector<std::string>& names, double drop = 0) {
  std::string s;
  for (std::size_t j = 0; j < u.size(); ++j) {
    if (u[j].input != input || std::abs(c[j]) <= drop) continue;
    const std::string mag = fmt::format("{:.6g}", std::abs(c[j]));
    s += s.empty() ? (c[j] < 0 ? "-" : "") : (c[j] < 0 ? " - " : " + ");
    s += mag + "*" + mono_str(u[j].mono, names);
  }
  return s.empty() ? "0" : s;
}

std::string basis_text(const Basis& B, const std::vector<std::string>& names) {
  std::string s;
  for (const auto& z : B.z) s += (s.empty() ? "" : ", ") + mono_str(z, names);
  std::string p;
  for (const auto& q : B.pruned) p += (p.empty() ? "" : ", ") + mono_str(q.mono, names) + " (" + q.why + ")";
  return fmt::format("[{}]{}", s, p.empty() ? "" : "; pruned " + p);
}

// Why a solve gives nothing: CSDP's status alone is no proof of
// infeasibility (no dual certificate is checked), so never "does not exist".
std::string unsolved_text(const SosSolve& s, const std::string& what) {
  if (s.sol.status == 1)
    return fmt::format("CSDP reported the SOS program of the {} infeasible (no exact infeasibility certificate; {})",
                       what, size_text(s.sdp));
  return fmt::format("the SDP solver stopped on the {}: {} ({})", what, status_text(s.sol.status), size_text(s.sdp));
}

void require_solved(const SosSolve& s, const std::string& what) {
  if (!solved(s.sol.status)) throw NotEstablished(unsolved_text(s, what));
}

struct Synthesis {
  std::vector<Unknown> unknowns;  // every coefficient of c
  std::vector<double> c_l1, c_interior;
  double l1 = 0, margin = 0, margin_fixed = 0;
  std::vector<Unknown> support;
  std::vector<Rational> c_exact;  // on `support`, as printed
  std::vector<GiNaC::ex> c;       // per input
  Basis basis;
  std::vector<Multiplier> mult;  // (7.7), none without parameters
  ExactCert gram;
  bool gram_solved = false;  // the Gram search for the rounded c was solved
  std::string how;           // which candidate c is (the interior re-solve, ...)
  std::string sizes;
  double solve_s = 0, certificate_s = 0;  // wall times: the SDP solves, the exact certificate
  double basis_s = 0;                     // of set-up: the three Newton-polytope bases
  nlohmann::ordered_json first_sdp;       // the l1 program's size, for --stats
};

nlohmann::ordered_json sdp_size(const Basis& B, const Sdp& sdp) {
  return {{"gram", B.z.size()}, {"constraints", sdp.A.size()}, {"order", sdp.order()}};
}

}  // namespace

namespace {

std::vector<GiNaC::ex> c_of(const Problem& pr, const std::vector<Unknown>& u, const std::vector<Rational>& v) {
  std::vector<GiNaC::ex> c(pr.m(), 0);
  for (std::size_t j = 0; j < u.size(); ++j) c[u[j].input] += GiNaC::numeric(v[j]) * mono_ex(u[j].mono, pr.xp());
  return c;
}

// A controller to round and certify: c on `support`, and how it was found.
struct Candidate {
  std::string how;  // "the interior re-solve (l1 <= 1.01 l1*)", ...
  std::vector<Unknown> support;
  std::vector<double> c;
  double margin = 0;
};

// The interior re-solve of spec 3.4 on `support`: max t with Q = Q' + tI and
// l1 <= growth * l1*. nullopt (and `tried` told why) when it is not solved.
std::optional<Candidate> interior(const Problem& pr, const Terms& ms, const std::vector<Multiplier>& mult,
                                  const std::vector<Unknown>& support, double growth, double l1, Synthesis& s,
                                  std::vector<std::string>& tried) {
  const std::string how = fmt::format("interior re-solve (l1 <= {} l1*, {} of {} coefficients)", growth,
                                      support.size(), s.unknowns.size());
  const AffinePoly GS = density_G(pr, support);
  const Clock::time_point tb = Clock::now();
  const Basis B2 = sos_basis(support_with(GS.support_union(), ms), pr.n());
  s.basis_s += seconds_since(tb);
  const SosSolve in = solve_sos(GS, B2, SosMode::Interior, growth * l1, mult);
  s.solve_s += in.sol.seconds;
  if (!solved(in.sol.status)) {
    tried.push_back(unsolved_text(in, how));
    return std::nullopt;
  }
  return Candidate{"the " + how, support, in.c, in.t};
}

// The rounded controller of a candidate, its Gram search and exact Gram.
// True when the exact certificate holds; else `tried` says why.
bool certify(const Problem& pr, const Terms& ms, const Candidate& cand, int digits, Synthesis& s,
             std::vector<std::string>& tried) {
  s.how = cand.how;
  s.support = cand.support;
  s.margin = cand.margin;
  s.c_interior = cand.c;
  s.c_exact.clear();
  // a coefficient below the coefficient rule's 1e-100 (poly.hpp) is printed as 0
  for (double v : cand.c) s.c_exact.push_back(std::abs(v) < 1e-100 ? Rational(0) : round_sig(v, digits));
  s.c = c_of(pr, s.support, s.c_exact);
  AffinePoly GF;
  GF.g0 = density_G_fixed(pr, s.c);
  Clock::time_point tb = Clock::now();
  s.basis = sos_basis(support_with(GF.g0, ms), pr.n());
  s.basis_s += seconds_since(tb);
  const SosSolve fx = solve_sos(GF, s.basis, SosMode::Fixed, 0, s.mult);
  s.solve_s += fx.sol.seconds;
  if (!solved(fx.sol.status)) {
    tried.push_back(unsolved_text(fx, "Gram search for the rounded controller of " + cand.how));
    return false;
  }
  s.gram_solved = true;
  s.margin_fixed = fx.t;
  s.sizes = size_text(fx.sdp);
  tb = Clock::now();
  s.gram = exact_certificate(GF.g0, s.basis, s.mult, fx);
  s.certificate_s += seconds_since(tb);
  if (!s.gram.ok) tried.push_back("the rounded controller of " + cand.how + ": " + s.gram.why);
  return s.gram.ok;
}

// What was tried before the controller kept (nothing when the first try held).
Synthesis reported(const Synthesis& s, const std::vector<std::string>& tried) {
  for (const auto& t : tried) std::printf("retried after: %s\n", t.c_str());
  if (!tried.empty()) std::printf("controller: from %s\n", s.how.c_str());
  return s;
}

// The l1 optimum (spec 3.4), printed; its support (sparse for "l1").
SosSolve l1_optimum(const Problem& pr, const AffinePoly& G, const Basis& B1, Synthesis& s) {
  const auto names = pr.xp_names();
  const SosSolve l1 = solve_sos(G, B1, SosMode::L1, 0, s.mult);
  require_solved(l1, "l1 synthesis");
  s.solve_s += l1.sol.seconds;
  s.first_sdp = sdp_size(B1, l1.sdp);
  s.c_l1 = l1.c;
  s.unknowns = G.unknowns;
  for (double v : l1.c) s.l1 += std::abs(v);
  for (std::size_t i = 0; i < pr.m(); ++i)
    std::printf("l1 optimum: %s = %s  (l1 = %.6g; %s)\n", pr.inputs[i].c_str(),
                poly_text(G.unknowns, l1.c, i, names).c_str(), s.l1, size_text(l1.sdp).c_str());
  return l1;
}

// Spec 3.4 for one form of c: l1 optimum; interior re-solve on its support
// with l1 <= 1.01 l1* (objective "feasibility": on every coefficient,
// l1 <= 2 l1*); c rounded to the printed digits; Grams for that c; exact
// Gram. When a step fails, the next of: the interior re-solve with
// l1 <= 1.1 l1*, on every coefficient with l1 <= 2 l1*, and the rounded l1
// optimum itself. The synthesis when one is certified exactly.
std::optional<Synthesis> synthesize_form(const Problem& pr, int digits, Synthesis& s, std::vector<std::string>& tried) {
  const AffinePoly G = density_G(pr, all_unknowns(pr));
  s.mult = putinar_multipliers(pr);
  const Terms ms = multiplier_support(s.mult);
  Clock::time_point tb = Clock::now();
  const Basis B1 = sos_basis(support_with(G.support_union(), ms), pr.n());
  s.basis_s += seconds_since(tb);
  std::printf("G (%s): %zu monomials, affine in %zu coefficients of c; basis z = %s\n",
              pr.q() ? "(6.18) - sum s_j c_j of (7.7)" : "6.18", G.support_union().size(), G.unknowns.size(),
              basis_text(B1, pr.xp_names()).c_str());
  s.l1 = 0;
  const SosSolve l1 = l1_optimum(pr, G, B1, s);
  double cmax = 0;
  for (double v : l1.c) cmax = std::max(cmax, std::abs(v));
  // l1: the interior point keeps the sparse support of the optimum; feasibility:
  // every coefficient of c is free, in an l1 ball twice the optimum's (which
  // only sets the scale), so the margin is as large as that ball allows.
  const bool sparse = pr.density->objective == "l1";
  std::vector<Unknown> support;
  std::vector<double> c_sparse;
  for (std::size_t j = 0; j < G.unknowns.size(); ++j)
    if (!sparse || std::abs(l1.c[j]) > 1e-6 * std::max(1.0, cmax)) support.push_back(G.unknowns[j]), c_sparse.push_back(l1.c[j]);
  using Resolve = std::pair<const std::vector<Unknown>*, double>;  // support, l1 growth
  const std::vector<Resolve> resolves = sparse ? std::vector<Resolve>{{&support, 1.01}, {&support, 1.1}, {&G.unknowns, 2.0}}
                                               : std::vector<Resolve>{{&G.unknowns, 2.0}, {&G.unknowns, 4.0}};
  for (const auto& [sup, growth] : resolves)
    if (const auto cand = interior(pr, ms, s.mult, *sup, growth, s.l1, s, tried);
        cand && certify(pr, ms, *cand, digits, s, tried))
      return s;
  if (certify(pr, ms, Candidate{"the l1 optimum itself", support, c_sparse, 0}, digits, s, tried)) return s;
  return std::nullopt;
}

// The problem with c of the given degrees only (a controller of the asked form, its other coefficients zero).
Problem with_degrees_up_to(const Problem& pr, int cap) {
  Problem q = pr;
  for (auto& ms : q.density->c_monomials)
    ms.erase(std::remove_if(ms.begin(), ms.end(), [&](const Mono& m) { return degree(m) > cap; }), ms.end());
  return q;
}

// The first failure (the asked form's), and how many others there were.
std::string tried_text(const std::vector<std::string>& tried) {
  for (const auto& t : tried) std::printf("retried after: %s\n", t.c_str());
  return fmt::format("no exactly certified controller found: {}{}", tried.front(),
                     tried.size() > 1 ? fmt::format("; and {} other attempt(s) (listed above)", tried.size() - 1) : "");
}

// The asked form of c (synthesize_form), then the same with c of lower
// degrees, highest first: the first controller certified exactly; else not
// established, saying what was tried. The asked form's l1 program unsolved
// (every lower form is a restriction of it) or a time limit ends it at once.
Synthesis synthesize(const Problem& pr, int digits) {
  Synthesis s;
  std::vector<std::string> tried;
  std::set<int> degrees;
  for (const auto& ms : pr.density->c_monomials)
    for (const auto& m : ms) degrees.insert(degree(m));
  const std::vector<int> caps(degrees.rbegin(), degrees.rend());
  if (synthesize_form(pr, digits, s, tried)) return reported(s, tried);
  for (std::size_t k = 1; k < caps.size(); ++k) {
    std::printf("retry: c of degree at most %d\n", caps[k]);
    try {
      if (synthesize_form(with_degrees_up_to(pr, caps[k]), digits, s, tried)) {
        s.how += fmt::format(", c of degree at most {}", caps[k]);
        return reported(s, tried);
      }
    } catch (const SolverTimeLimit&) {
      throw;
    } catch (const NotEstablished& e) {
      tried.push_back(e.what());
    }
  }
  if (tried.empty()) tried.push_back("nothing to try");
  throw NotEstablished(tried_text(tried));
}

}  // namespace
}  // namespace tfgen::convex

namespace tfgen::convex {
namespace {

ControllerCode density_code(const Problem& pr, const Synthesis& s, const nlohmann::ordered_json& cert,
                            const std::string& command, bool exact, const std::string& proved) {
  ControllerCode c{pr.name, "density", pr.x, {}, pr.states, {}, pr.inputs, {}, command, "", {}, {}};
  c.u = s.c;  // u = c / a with a = 1
  c.certified = exact ? "exact (NAME.certificate.json: G of (6.18) = z'Qz, Q >= 0 by exact LDL^T)" : "numerical";
  nlohmann::ordered_json coef = nlohmann::ordered_json::array();
  const auto names = pr.xp_names();
  for (std::size_t j = 0; j < s.support.size(); ++j)
    coef.push_back({{"input", pr.inputs[s.support[j].input]}, {"monomial", mono_str(s.support[j].mono, names)},
                    {"printed", cln::double_approx(s.c_exact[j])}, {"exact", rat_str(s.c_exact[j])}});
  nlohmann::ordered_json l1 = nlohmann::ordered_json::array();
  for (std::size_t j = 0; j < s.unknowns.size(); ++j)
    l1.push_back({{"input", pr.inputs[s.unknowns[j].input]}, {"monomial", mono_str(s.unknowns[j].mono, names)},
                  {"value", s.c_l1[j]}});
  c.manifest["problem"] = pr.raw;
  c.manifest["controller"] = {{"a", "1"}, {"c", cert.at("c")}, {"coefficients", coef}, {"l1_optimum", l1}};
  c.manifest["certificate"] = {{"certified", exact ? "exact" : "numerical"}, {"file", pr.name + ".certificate.json"},
                               {"margin_interior", s.margin}, {"margin_rounded", s.margin_fixed},
                               {"l1_optimum", s.l1}};
  if (exact) c.manifest["certificate"]["proved"] = proved;  // the checker's claim, with the parameter box
  c.manifest["certificate"]["problem_hash"] = cert.at("problem_hash");
  if (!s.mult.empty()) c.manifest["certificate"]["multipliers"] = {{"degree", pr.density->multiplier_degree}, {"count", s.mult.size()}};
  c.manifest["solver"] = {{"name", "CSDP"}, {"size", s.sizes}};
  return c;
}

// --stats: one JSON line of wall times; set-up is everything but the solves,
// the certificate and the emission (parsing, expansion, bases, coefficient matching);
// setup_basis_s is the part of it spent on the bases.
void print_stats(const Synthesis& s, double certificate_s, double emit_s) {
  const double total = seconds_since(start);
  nlohmann::ordered_json j;
  j["total_s"] = total;
  j["setup_s"] = total - s.solve_s - certificate_s - emit_s;
  j["setup_basis_s"] = s.basis_s;
  j["solve_s"] = s.solve_s;
  j["certificate_s"] = certificate_s;
  j["emit_s"] = emit_s;
  j["unknowns"] = s.unknowns.size();
  j["sdp"] = s.first_sdp;
  std::printf("stats: %s\n", nlohmann::ordered_json{{"stats", j}}.dump().c_str());
}

int run_synthesis(const Problem& pr, const SosArgs& a) {
  const Synthesis s = synthesize(pr, a.digits);
  std::vector<double> printed;
  for (const auto& v : s.c_exact) printed.push_back(cln::double_approx(v));
  for (std::size_t k = 0; k < pr.m(); ++k)
    std::printf("%s = %s  (emitted: %s rounded to %d digits)\n", pr.inputs[k].c_str(),
                poly_text(s.support, printed, k, pr.xp_names()).c_str(),
                s.how.rfind("the interior", 0) == 0 ? "the interior point" : s.how.c_str(), a.digits);
  const Clock::time_point t_cert = Clock::now();
  const nlohmann::ordered_json cert = certificate_json(pr, s.c, s.basis, s.gram.Q, s.mult, s.gram.S);
  const CheckResult chk = check_certificate(cert);  // every hypothesis, the parameter box, the problem's hash
  const double certificate_s = s.certificate_s + seconds_since(t_cert);
  const Clock::time_point t_emit = Clock::now();
  const bool exact = s.gram.ok && chk.ok;
  std::printf("margin (smallest Gram eigenvalue): interior %.4g, rounded controller %.4g\n", s.margin, s.margin_fixed);
  const std::string why = s.gram.ok ? chk.why : s.gram.why;
  std::printf("certificate: %s\n", exact ? "exact (rational Gram matrices, identity, LDL^T and every hypothesis checked exactly)"
                                         : ("numerical only: " + why).c_str());
  if (exact) std::printf("proved: %s\n", chk.claim.c_str());
  ControllerCode code = density_code(pr, s, cert, "tfgen sos " + a.file, exact, chk.claim);
  code.variant = a.variant;
  code.jacobian = a.jacobian;
  code.mex = a.mex;
  EmittedFiles f = emit_controller(code);
  f.files.emplace_back(pr.name + ".certificate.json", cert.dump(2) + "\n");
  write_files(a.out, f);
  for (const auto& [name, text] : f.files) std::printf("wrote %s/%s\n", a.out.c_str(), name.c_str());
  if (a.stats) print_stats(s, certificate_s, seconds_since(t_emit));
  if (!exact)  // spec 3.4: certified only with an exact certificate
    throw NotEstablished("no exact certificate for the emitted controller (numerical only: " + why +
                         "); its files are written, marked numerical");
  return 0;
}

}  // namespace

int run_check(const Problem& pr, const SosArgs& a);

namespace {
nlohmann::ordered_json read_certificate(const std::string& path) {
  std::ifstream is(path);
  if (!is) throw InputError("--certificate: cannot read '" + path + "'");
  try {
    return nlohmann::ordered_json::parse(is);
  } catch (const std::exception&) {
    throw InputError("--certificate: '" + path + "' is not valid JSON");
  }
}

// --certificate C [FILE]: certified (exit 0) only when every hypothesis and
// the identity hold exactly; with FILE, the certificate must be FILE's problem.
int verify_certificate_file(const std::string& path, const std::string& problem_file) {
  const nlohmann::ordered_json j = read_certificate(path);
  CheckResult r;
  try {
    r = check_certificate(j);
  } catch (const InputError& e) {
    throw InputError("--certificate: '" + path + "': " + e.what());
  }
  if (!problem_file.empty()) {
    const Problem pr = read_problem(problem_file);
    if (!pr.density) throw InputError(problem_file + ": density: missing (a certificate proves a density)");
    const std::string d = first_difference(canonical_problem(pr), r.problem);
    if (!d.empty())
      throw InputError(fmt::format("--certificate: '{}' is a certificate of another problem: its {} differs from {}", path, d, problem_file));
  }
  if (!r.ok) throw NotEstablished("certificate rejected: " + r.why);
  std::printf("certificate holds: every hypothesis of Theorem 6 checked exactly, G = sum weight z'Qz exactly, "
              "every Q >= 0 by exact LDL^T; %s\n", r.claim.c_str());
  return 0;
}
}  // namespace

int run_sos(int argc, char** argv) {
  CLI::App app{"tfgen sos: density synthesis of u = c(x)/a(x) (spec convex-synthesis.md section 3)", "tfgen sos"};
  SosArgs a;
  app.add_option("FILE", a.file, "problem file (JSON, spec section 7)");
  app.add_option("--out", a.out, "output directory (default .)");
  app.add_option("--digits", a.digits, "significant digits of the printed coefficients of c (default 5)")
      ->check(CLI::Range(2, 15));
  app.add_option("--certificate", a.certificate,
                                  "re-check a NAME.certificate.json without the solver (with FILE: and that it is FILE's problem)");
  app.add_option("--check", a.check, "decide whether a given controller satisfies (6.18): \"u=EXPR\"");
  double solver_s = kDefaultSolverSeconds;
  auto* solver_opt = app.add_option("--solver-seconds", solver_s,
                 fmt::format("wall-clock limit of the SDP solves, synthesis or --check (default {})", kDefaultSolverSeconds));
  app.add_flag("--stats", a.stats, "print one line 'stats: {...}' of wall times (set-up, solve, certificate, emission)");
  VariantArgs va;
  add_variant_options(app, va);
  if (const auto rc = parse_subcommand(app, argc, argv)) return *rc;
  a.variant = variant_of(app, va);
  if (app.count("--check") && a.check.empty()) throw InputError("--check is empty (give the controller, e.g. --check \"u=-x1\")");
  if (app.count("--certificate") && a.certificate.empty()) throw InputError("--certificate is empty (give a certificate file)");
  a.jacobian = va.jacobian;
  a.mex = va.mex();
  if (!a.certificate.empty() && !a.check.empty()) throw InputError("--check: re-checks a controller, --certificate a certificate: give one");
  set_solver_seconds(solver_s);
  if (solver_opt->count() && !a.certificate.empty())
    throw InputError("--solver-seconds: has no effect with --certificate (the check runs no solver)");
  if (!a.certificate.empty()) refuse_variant(app, "--certificate");
  if (!a.check.empty()) refuse_variant(app, "--check");
  for (const char* o : {"--out", "--digits"})  // the one rule for options (cli/option_rules.hpp)
    cli::needs(app, o, a.check.empty() && a.certificate.empty(), "a synthesis, not --check or --certificate");
  if (a.stats && (!a.check.empty() || !a.certificate.empty()))
    throw InputError("--stats times a synthesis and needs neither --check nor --certificate (it has no effect there)");
  if (!a.certificate.empty()) return verify_certificate_file(a.certificate, a.file);
  if (a.file.empty()) throw InputError("FILE: a problem file is required");
  const Problem pr = read_problem(a.file);
  check_variant_name(va, a.file, pr.name);
  check_density(pr);
  if (!a.check.empty()) return run_check(pr, a);
  return run_synthesis(pr, a);
}

}  // namespace tfgen::convex

namespace tfgen::convex {
int run_check_with(const Problem& pr, const std::string& text);
int run_check(const Problem& pr, const SosArgs& a) { return run_check_with(pr, a.check); }
}  // namespace tfgen::convex

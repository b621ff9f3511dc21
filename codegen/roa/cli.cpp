// tfgen roa FILE ... | tfgen roa --certificate CERT [FILE]: the command line.
#include "roa/roa.hpp"

#include "cli/option_rules.hpp"
#include "convex/sdp.hpp"
#include "convex/variant_cli.hpp"
#include "emit/numbers.hpp"
#include "emit/problem_file.hpp"
#include "emit/verdict.hpp"
#include "emit/write.hpp"
#include "roa/area.hpp"
#include "roa/certificate.hpp"
#include "roa/iterate.hpp"
#include "roa/monitor.hpp"

#include <CLI/CLI.hpp>
#include <cln/real.h>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>

namespace tfgen::roa {
namespace {

struct Args {
  std::string file, out = ".", V, u, controller, certificate, shape;
  int d = 0, degree = 0, iterations = 10;  // degree 0: V fixed
  convex::VariantArgs variant;
};

// The "roa" section of the problem file: defaults for the options not given.
void apply_section(const convex::Problem& pr, const CLI::App& app, Args& a) {
  if (!pr.raw.contains("roa")) return;
  const auto& r = pr.raw.at("roa");
  if (!r.is_object()) throw InputError("roa: must be an object");
  for (const auto& [k, v] : r.items()) {
    if (k != "V" && k != "shape" && k != "d" && k != "degree" && k != "iterations")
      throw InputError("roa." + k + ": unknown key (V, degree, d, shape, iterations)");
    const bool given = app.count("--" + k) > 0;
    if (k == "V" || k == "shape") {
      if (!v.is_string()) throw InputError("roa." + k + ": must be a string");
      if (!given) (k == "V" ? a.V : a.shape) = v.get<std::string>();
    } else {
      if (!v.is_number_integer()) throw InputError("roa." + k + ": must be an integer");
      if (!given) (k == "d" ? a.d : k == "degree" ? a.degree : a.iterations) = v.get<int>();
    }
  }
}

void check_numbers(const Args& a) {
  if (a.d < 0 || a.d > 10) throw InputError("--d: must be 1..10");
  if (a.degree != 0 && a.degree != 2 && a.degree != 4 && a.degree != 6) throw InputError("--degree: must be 2, 4 or 6");
  if (a.iterations < 1 || a.iterations > 100) throw InputError("--iterations: must be 1..100");
  if (a.degree && !a.V.empty()) throw InputError("--V and --degree: a given V is fixed, --degree searches one (give one)");
}

std::string semi_axes_text(const SetSize& s) {
  std::string t;
  for (double v : s.semi_axes) t += fmt::format("{}{:.6g}", t.empty() ? "" : ", ", v);
  return t;
}

nlohmann::ordered_json summary_json(const SetSize& s, const Level& L, const std::string& how) {
  nlohmann::ordered_json j;
  j["gamma_solver"] = L.gamma_opt;
  j["how"] = how;
  if (s.area > 0) j["area"] = s.area, j["area_method"] = s.how;
  if (!s.semi_axes.empty()) j["semi_axes"] = s.semi_axes;
  return j;
}

// The first of the candidates (the V-s iterates, best first) certified by
// (R1). key "" (an iterate): a hypothesis that fails is not established,
// and the next candidate is tried; else it is bad input naming the key.
Level certify_best(const ClosedLoop& cl, const std::vector<GiNaC::ex>& candidates, int d, const std::string& key) {
  Level L;
  std::vector<std::string> tried;
  for (const auto& V : candidates) {
    try {
      L = certify_level(cl, V, d, key.empty() ? "the V-s iterate" : key);
    } catch (const InputError& e) {
      if (!key.empty()) throw;
      L = Level{};
      L.cert.V = V;
      L.tried.push_back(e.what());
    }
    tried.insert(tried.end(), L.tried.begin(), L.tried.end());
    if (L.ok) break;
  }
  L.tried = tried;
  return L;
}

int run(const convex::Problem& pr, Args& a, const std::string& command) {
  const ClosedLoop cl = closed_loop(pr, a.u, a.controller);
  std::printf("closed loop (%s):\n", cl.source.c_str());
  for (std::size_t i = 0; i < pr.n(); ++i)
    std::printf("  %s' = %s\n", pr.states[i].c_str(), convex::poly_string(convex::terms_of(cl.F[i], cl.xp()), cl.names()).c_str());
  const std::string key = a.V.empty() ? "f" : "--V";
  GiNaC::ex V = a.V.empty() ? default_V(cl) : parse_V(cl, a.V, "--V");
  std::string how = a.V.empty() ? "V = x'Px with A'P + PA = -I (the linearisation)" : "V given";
  int d = a.d;
  std::vector<GiNaC::ex> candidates{V};
  if (a.degree) {
    const Search s = search_V(cl, V, a.degree, a.iterations, a.d, a.shape);
    candidates = s.candidates;
    how = s.how;
    d = s.d;
  }
  if (!d) d = default_d(cl, V);
  const Level L = certify_best(cl, candidates, d, a.degree ? "" : key);
  V = L.cert.V;
  for (const auto& t : L.tried) std::printf("tried: %s\n", t.c_str());
  if (!L.ok)
    throw NotEstablished(fmt::format("no exact certificate of a level of V = {} with d = {} ({} attempt(s), listed above; "
                                     "a larger --d may help)", convex::poly_string(convex::terms_of(V, cl.xp()), cl.names()),
                                     d, L.tried.size()));
  if (candidates.size() > 1 && !(L.cert.V - candidates.front()).is_zero()) how += "; certified: a previous iterate";
  const SetSize size = set_size(cl, V, L.cert.gamma);
  const nlohmann::ordered_json cert = certificate_json(cl, L.cert, summary_json(size, L, how));
  const RoaCheck chk = check_certificate(cert);  // the file's own checker, before anything is written
  if (!chk.ok) throw NotEstablished("the certificate does not pass its own check: " + chk.why);
  std::vector<std::pair<std::string, std::string>> owned{{pr.name + ".roa.json", cert.dump(2) + "\n"}};
  for (auto& f : monitor_files(cl, L.cert, command, a.variant)) owned.push_back(std::move(f));
  std::vector<OutputFile> files;
  for (const auto& [name, text] : owned) files.push_back({name, text});
  write_atomically(a.out, files);
  std::printf("V = %s  (%s, d = %d)\n", convex::poly_string(convex::terms_of(V, cl.xp()), cl.names()).c_str(), how.c_str(), d);
  std::printf("certified: V < gamma with gamma = %s (%.8g; solver optimum %.8g)\n", convex::rat_str(L.cert.gamma).c_str(),
              cln::double_approx(L.cert.gamma), L.gamma_opt);
  if (size.area > 0) std::printf("area of {V < gamma}: %.6g (%s)\n", size.area, size.how.c_str());
  if (!size.semi_axes.empty()) std::printf("semi-axes: %s\n", semi_axes_text(size).c_str());
  std::printf("proved: %s\n", chk.claim.c_str());
  for (const auto& f : files) std::printf("wrote %s/%s\n", a.out.c_str(), f.name.c_str());
  return 0;
}

int verify(const std::string& path, const std::string& problem_file) {
  const nlohmann::ordered_json j = read_json_file(path);
  RoaCheck r;
  try {
    r = check_certificate(j);
    if (!problem_file.empty()) check_against_problem(j, convex::read_problem(problem_file), problem_file);
  } catch (const InputError& e) {
    throw InputError("--certificate: " + path + ": " + e.what());
  } catch (const nlohmann::json::exception&) {
    throw InputError("--certificate: " + path + ": a value has the wrong JSON type");
  }
  if (!r.ok) throw NotEstablished("certificate rejected: " + r.why);
  std::printf("certificate holds: V positive definite, V' negative definite near 0 and (R1) exactly, every Gram "
              "matrix by exact LDL^T%s; %s\n", problem_file.empty() ? "" : (", F the closed loop of " + problem_file).c_str(),
              r.claim.c_str());
  return 0;
}

int run_roa(int argc, char** argv) {
  CLI::App app{"tfgen roa: certified region of attraction {V < gamma} (spec region-of-attraction.md)", "tfgen roa"};
  Args a;
  app.add_option("FILE", a.file, "problem file (JSON, convex-synthesis.md section 7)");
  app.add_option("--out", a.out, "output directory (default .)");
  app.add_option("--V", a.V, "the Lyapunov function, a polynomial in the states (default x'Px, A'P + PA = -I)");
  app.add_option("--d", a.d, "the power of x'x in (R1) (default: the smallest that matches the degrees)");
  app.add_option("--u", a.u, "the controller as expressions \"u=EXPR[;u2=EXPR]\" (a problem with inputs)");
  app.add_option("--controller", a.controller, "a tfgen lmi|sos header: u from its manifest NAME.json (exact coefficients)");
  app.add_option("--degree", a.degree, "search V of degree 2, 4 or 6 by the V-s iteration (default: V fixed)");
  app.add_option("--iterations", a.iterations, "at most this many V-s iterations (default 10)");
  app.add_option("--shape", a.shape, "the shape function q of the V-s iteration (default: the quadratic V of the linearisation)");
  app.add_option("--certificate", a.certificate, "re-check a NAME.roa.json without the solver (with FILE: and that F is its closed loop)");
  double solver_s = convex::kDefaultSolverSeconds;
  auto* so = app.add_option("--solver-seconds", solver_s, fmt::format("wall-clock limit of the SDP solves (default {})", convex::kDefaultSolverSeconds));
  convex::add_variant_options(app, a.variant);
  if (const auto rc = convex::parse_subcommand(app, argc, argv)) return *rc;
  (void)convex::variant_of(app, a.variant);  // --lang, --scalar checked; --step refused
  if (a.variant.jacobian && a.certificate.empty())
    throw InputError("--jacobian: the monitor V(x), inside(x) has no jacobian() (leave --jacobian out)");
  if (!a.certificate.empty()) {
  for (const char* o : {"--out", "--V", "--d", "--u", "--controller", "--degree", "--iterations", "--shape"})
      cli::needs(app, o, false, "a synthesis, not --certificate");
    if (so->count()) throw InputError("--solver-seconds: has no effect with --certificate (the check runs no solver)");
    convex::refuse_variant(app, "--certificate");
    return verify(a.certificate, a.file);
  }
  if (a.file.empty()) throw InputError("FILE: a problem file is required");
  convex::set_solver_seconds(solver_s);
  const convex::Problem pr = convex::read_problem(a.file);
  convex::check_variant_name(a.variant, a.file, pr.name + "_roa");
  try {
    apply_section(pr, app, a);
  } catch (const InputError& e) {
    throw InputError(a.file + ": " + e.what());
  }
  for (const char* o : {"--iterations", "--shape"}) cli::needs(app, o, a.degree > 0, "--degree");
  if (app.count("--d") && a.d < 1) throw InputError("--d: must be 1..10");
  check_numbers(a);
  std::string command = "tfgen roa";
  for (int i = 2; i < argc; ++i) command += std::string(" ") + argv[i];
  return run(pr, a, command);
}

}  // namespace

int main(int argc, char** argv) {
  return run_with_verdict([&] { return run_roa(argc, argv); });
}

}  // namespace tfgen::roa

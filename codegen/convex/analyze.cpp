// tfgen analyze (spec section 4): for a closed system x' = f(x) and a given
// density rho = a / b^alpha, the closed form
//   div(rho f) = P / b^(alpha+1),   P = b div(a f) - alpha grad b . (a f)   ((6.18) with F = a f),
// factored, reduced by the powers of b that divide P, and P >= 0 certified by SOS.
#include "convex/analyze.hpp"
#include "convex/variant_cli.hpp"

#include "convex/certificate.hpp"
#include "convex/hypotheses.hpp"
#include "emit/verdict.hpp"
#include "emit/numbers.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>

namespace tfgen::convex {
namespace {

void check_closed(const Problem& pr) {
  if (pr.m() > 0) throw InputError("inputs: tfgen analyze takes a closed system x' = f(x) (no inputs, no g)");
  if (pr.q() > 0) throw InputError("parameters: tfgen analyze takes no parameters");
  if (!pr.density || !pr.density->a) throw InputError("density.a: tfgen analyze needs the density rho = a / b^alpha with a given");
  for (std::size_t i = 0; i < pr.n(); ++i)
    if (!is_rational_polynomial(pr.f[i], pr.x)) throw InputError(fmt::format("f[{}]: must be a polynomial in the states", i));
  if (!(GiNaC::expand(pr.h) - 1).is_zero()) throw InputError("h: tfgen analyze takes polynomial f (h = 1)");
  check_b(pr);
  // rho = a / b^alpha >= 0: a proved positive (hypotheses.hpp), never assumed
  if (const std::string why = positive_by_even_terms(*pr.density->a, pr.x, "a"); !why.empty())
    throw InputError("density.a: " + why);
}

std::string poly(const Problem& pr, const GiNaC::ex& e) { return poly_string(terms_of(e, pr.x), pr.states); }

// The rational content times GiNaC's factor() of the primitive part, printed
// factor by factor in our fixed term order.
std::string factored(const Problem& pr, const GiNaC::ex& P) {
  if (P.is_zero()) return "0";
  GiNaC::numeric num = P.integer_content();
  const GiNaC::ex f = GiNaC::factor(GiNaC::expand(P / num));
  std::vector<GiNaC::ex> factors;
  if (GiNaC::is_a<GiNaC::mul>(f))
    for (std::size_t i = 0; i < f.nops(); ++i) factors.push_back(f.op(i));
  else
    factors.push_back(f);
  std::string s;
  for (const GiNaC::ex& t : factors) {
    if (GiNaC::is_a<GiNaC::numeric>(t)) {
      num *= GiNaC::ex_to<GiNaC::numeric>(t);
      continue;
    }
    const bool power = GiNaC::is_a<GiNaC::power>(t);
    const GiNaC::ex base = power ? t.op(0) : t;
    const std::string b = poly(pr, base);
    s += (s.empty() ? "" : "*") + (terms_of(base, pr.x).size() == 1 ? b : "(" + b + ")");
    if (power) s += "^" + fmt::format("{}", GiNaC::ex_to<GiNaC::numeric>(t.op(1)).to_int());
  }
  const std::string n = rat_str(cln::the<cln::cl_RA>(num.to_cl_N()));
  if (s.empty()) return n;
  return n == "1" ? s : n == "-1" ? "-" + s : n + "*" + s;
}

struct Analysis {
  GiNaC::ex P, reduced;  // P = reduced * b^k
  int k = 0;
  std::string P_text, P_factored, divergence, reduced_text;
  bool certified = false;
  std::string why;
  nlohmann::ordered_json certificate;
};

// P >= 0 by SOS: a Gram matrix on the Newton-pruned basis, exact (spec 3.4).
void certify(const Problem& pr, Analysis& an) {
  AffinePoly A;
  A.g0 = terms_of(an.P, pr.x);
  const Basis B = sos_basis(A.g0, pr.n());
  const SosSolve fx = solve_sos(A, B, SosMode::Fixed);
  if (fx.sol.status != 0 && fx.sol.status != 3) {
    an.why = "the Gram search failed: " + status_text(fx.sol.status);
    return;
  }
  const ExactGram g = exact_gram(A.g0, B, fx.gram);
  an.certificate = certificate_json(pr, {}, B, g.Q);  // with the given a
  const CheckResult r = check_certificate(an.certificate);
  an.certified = g.ok && r.ok;
  an.why = g.ok ? r.why : g.why;
}

Analysis analyze(const Problem& pr) {
  Analysis an;
  const GiNaC::ex a = *pr.density->a, b = pr.density->b;
  std::vector<GiNaC::ex> F;
  for (const auto& fi : pr.f) F.push_back(a * fi);
  an.P = density_G_of(pr, F);
  an.reduced = an.P;
  for (GiNaC::ex q; !an.reduced.is_zero() && GiNaC::divide(an.reduced, b, q);) an.reduced = q, ++an.k;
  const Rational e = pr.density->alpha + 1 - an.k;
  an.P_text = poly(pr, an.P);
  an.P_factored = factored(pr, an.P);
  const std::string bt = "(" + poly(pr, b) + ")";
  an.divergence = "(" + an.P_factored + ")/" + bt + "^(" + rat_str(pr.density->alpha + 1) + ")";
  an.reduced_text = "(" + factored(pr, an.reduced) + ")" + (cln::zerop(e) ? "" : "/" + bt + "^(" + rat_str(e) + ")");
  certify(pr, an);
  return an;
}

}  // namespace
}  // namespace tfgen::convex

namespace tfgen::convex {
namespace {

// Spec 3.3: rho f / |x| integrable on |x| >= 1 when alpha d_b > D - 1 + n (d_b = 2), D the degree of a f.
std::string integrability_text(const Problem& pr, bool& holds) {
  int D = 0;
  for (const auto& fi : pr.f) D = std::max(D, x_degree(*pr.density->a * fi, pr.x));
  const Integrability in = integrability(D, pr.h, pr.density->alpha, pr.x);
  holds = in.holds;
  return in.text;
}

void print_text(const Problem& pr, const Analysis& an, const std::string& integ, bool holds) {
  std::printf("rho = a / b^alpha, a = %s, b = %s, alpha = %s\n", poly(pr, *pr.density->a).c_str(),
              poly(pr, pr.density->b).c_str(), rat_str(pr.density->alpha).c_str());
  std::printf("div(rho f) = P / b^(alpha+1), P = %s\n", an.P_text.c_str());
  std::printf("P factored = %s\n", an.P_factored.c_str());
  std::printf("div(rho f) = %s\n", an.reduced_text.c_str());
  std::printf("integrability: %s: %s\n", integ.c_str(), holds ? "holds" : "fails");
  std::printf("P >= 0: %s\n", an.certified ? "certified (P = z'Qz, Q >= 0 by exact LDL^T, re-checked)"
                                           : ("not certified: " + an.why).c_str());
}

void print_json(const Problem& pr, const Analysis& an, const std::string& integ, bool holds) {
  nlohmann::ordered_json j;
  j["name"] = pr.name;
  j["a"] = poly(pr, *pr.density->a);
  j["b"] = poly(pr, pr.density->b);
  j["alpha"] = rat_str(pr.density->alpha);
  j["P"] = an.P_text;
  j["P_factored"] = an.P_factored;
  j["divergence"] = an.divergence;
  j["divergence_reduced"] = an.reduced_text;
  j["integrability"] = {{"holds", holds}, {"condition", integ}};
  j["P_nonnegative"] = an.certified ? "exact" : "none";
  if (!an.certified) j["why"] = an.why;
  j["certificate"] = an.certificate;
  std::printf("%s\n", j.dump(2).c_str());
}

}  // namespace

int run_analyze(int argc, char** argv) {
  CLI::App app{"tfgen analyze: div(rho f) for a closed system and a given density (spec convex-synthesis.md section 4)",
               "tfgen analyze"};
  std::string file, format = "text";
  app.add_option("FILE", file, "problem file (JSON, spec section 7) with f, no inputs, density {b, alpha, a}")->required();
  app.add_option("--format", format, "text (default) or json")->check(CLI::IsMember({"text", "json"}));
  if (const auto rc = parse_subcommand(app, argc, argv)) return *rc;
  const Problem pr = read_problem(file);
  check_closed(pr);
  const Analysis an = analyze(pr);
  bool holds = false;
  const std::string integ = integrability_text(pr, holds);
  if (format == "json") print_json(pr, an, integ, holds);
  else print_text(pr, an, integ, holds);
  if (!holds) throw NotEstablished("the integrability condition of spec 3.3 fails: " + integ);
  if (!an.certified) refute_or_not_established(pr, terms_of(an.P, pr.x), "P", "P >= 0: " + an.why, format != "json");
  return 0;
}

}  // namespace tfgen::convex

// tfgen sos FILE --check "u=EXPR" (spec 3.5): certificate, counterexample or neither.
#include "convex/certificate.hpp"
#include "convex/convex.hpp"
#include "emit/verdict.hpp"
#include "emit/numbers.hpp"

#include <cln/real.h>
#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <random>

namespace tfgen::convex {

struct SosArgs;

namespace {

// "-1.22*x1" -> "-(122/100)*x1": decimals are exact, as printed.
std::string exact_decimals(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const bool starts = std::isdigit(static_cast<unsigned char>(text[i])) &&
                        (i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '_'));
    if (!starts) {
      out += text[i++];
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '.')) ++j;
    if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
      std::size_t k = j + 1;
      if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
      if (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) {
        j = k;
        while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
      }
    }
    out += "(" + rat_str(rational_of(text.substr(i, j - i), "--check")) + ")";
    i = j;
  }
  return out;
}

std::vector<GiNaC::ex> parse_controller(const Problem& pr, const std::string& text) {
  GiNaC::symtab t;
  for (std::size_t i = 0; i < pr.n(); ++i) t[pr.states[i]] = pr.x[i];
  std::vector<GiNaC::ex> c(pr.m());
  std::vector<bool> seen(pr.m(), false);
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    const std::string part = text.substr(start, end - start);
    const std::size_t eq = part.find('=');
    std::string lhs = eq == std::string::npos ? "" : part.substr(0, eq);
    lhs.erase(0, lhs.find_first_not_of(' '));
    lhs.erase(lhs.find_last_not_of(' ') + 1);
    std::size_t k = 0;
    while (k < pr.m() && pr.inputs[k] != lhs) ++k;
    if (k == pr.m() || seen[k]) throw InputError("--check: expected INPUT=EXPR for each input once, got '" + part + "'");
    c[k] = parse_expr(exact_decimals(part.substr(eq + 1)), t, "--check");
    if (!is_rational_polynomial(c[k], pr.x)) throw InputError("--check: " + lhs + " must be a polynomial in the states");
    seen[k] = true;
    start = end + 1;
  }
  for (std::size_t k = 0; k < pr.m(); ++k)
    if (!seen[k]) throw InputError("--check: no expression for input " + pr.inputs[k]);
  return c;
}

double eval_terms(const Terms& G, const std::vector<double>& x) {
  double s = 0;
  for (const auto& [m, c] : G) {
    double t = cln::double_approx(c);
    for (std::size_t k = 0; k < m.size(); ++k) t *= std::pow(x[k], m[k]);
    s += t;
  }
  return s;
}

Rational eval_exact(const Terms& G, const std::vector<Rational>& at) {
  Rational value = 0;
  for (const auto& [m, c] : G) {
    Rational t = c;
    for (std::size_t k = 0; k < at.size(); ++k) t *= cln::expt(at[k], m[k]);
    value += t;
  }
  return value;
}

// v rounded to 5 significant digits, exactly.
Rational round5(double v) {
  const double scale = std::pow(10.0, 4 - std::floor(std::log10(std::abs(v) + 1e-300)));
  return cln::rational(cln::cl_I(static_cast<long>(std::llround(v * scale)))) / exact(scale);
}

// A parameter point in the box: a vertex (G is often affine in p) or uniform.
double sample_parameter(const Parameter& p, std::mt19937& rng) {
  const double lo = cln::double_approx(p.lo), hi = cln::double_approx(p.hi);
  const int pick = static_cast<int>(rng() % 3);
  return pick == 0 ? lo : pick == 1 ? hi : std::uniform_real_distribution<double>(lo, hi)(rng);
}

// The rational point (x, p) rounded to 5 digits (p kept in its box) and G there, exactly.
Rational at_point(const Problem& pr, const Terms& G, const std::vector<double>& xp, std::vector<Rational>& at) {
  at.clear();
  for (std::size_t k = 0; k < pr.n(); ++k) at.push_back(xp[k] == 0 ? Rational(0) : round5(xp[k]));
  for (std::size_t i = 0; i < pr.q(); ++i) {
    const Parameter& p = pr.parameters[i];
    at.push_back(std::min(p.hi, std::max(p.lo, round5(xp[pr.n() + i]))));
  }
  return eval_exact(G, at);
}

// The part of G of the lowest degree L in x.
Terms lowest_part(const Terms& G, std::size_t n, int& L) {
  const auto xdeg = [&](const Mono& m) { int d = 0; for (std::size_t k = 0; k < n; ++k) d += m[k]; return d; };
  L = 1000;
  for (const auto& [m, c] : G) L = std::min(L, xdeg(m));
  Terms low;
  for (const auto& [m, c] : G)
    if (xdeg(m) == L) low[m] = c;
  return low;
}

// Next to the origin: G(t x, p) = t^L G_L(x, p) + O(t^(L+1)), so a direction
// with G_L < 0 gives G < 0 for every small enough t. Directions: the axes,
// their +-1 pairs, seeded samples; t = 10^-1 .. 10^-8 until G < 0 exactly.
bool near_origin(const Problem& pr, const Terms& G, std::vector<Rational>& at, Rational& value, int& L) {
  const Terms low = lowest_part(G, pr.n(), L);
  std::vector<std::vector<double>> dirs;
  for (std::size_t i = 0; i < pr.n(); ++i)
    for (std::size_t j = i; j < pr.n(); ++j)
      for (double s : {1.0, -1.0}) {
        std::vector<double> d(pr.n(), 0);
        d[i] = 1, d[j] += i == j ? 0 : s;
        dirs.push_back(d);
      }
  std::mt19937 rng(21);
  std::normal_distribution<double> N(0, 1);
  for (int s = 0; s < 4000; ++s) {
    std::vector<double> d(pr.n());
    for (auto& v : d) v = N(rng);
    dirs.push_back(d);
  }
  const std::size_t structured = dirs.size();  // the first negative of these, else the most negative sample
  double best = 0;
  std::vector<double> bx;
  for (std::size_t s = 0; s < dirs.size(); ++s) {
    std::vector<double> d = dirs[s];
    double nn = 0;
    for (double v : d) nn += v * v;
    for (auto& v : d) v /= std::sqrt(nn);
    for (const auto& p : pr.parameters) d.push_back(sample_parameter(p, rng));
    const double g = eval_terms(low, d);
    if (g < best) best = g, bx = d;
    if (s < structured && !bx.empty()) break;
  }
  if (bx.empty()) return false;
  for (int k = 1; k <= 8; ++k) {
    std::vector<double> x = bx;
    for (std::size_t i = 0; i < pr.n(); ++i) x[i] = bx[i] * std::pow(10.0, -k);
    value = at_point(pr, G, x, at);
    if (cln::minusp(value)) return true;
  }
  return false;
}

// Seeded sampling of G / |x|^2d_lo on spheres of radius 1e-3 .. 10, p in its box.
bool counterexample(const Problem& pr, const Terms& G, std::vector<Rational>& at, Rational& value) {
  int dlo = 100;
  for (const auto& [m, c] : G) dlo = std::min(dlo, degree(m) / 2);
  std::mt19937 rng(12);
  std::normal_distribution<double> N(0, 1);
  double best = 0;
  std::vector<double> bx;
  for (double r : {1e-3, 1e-2, 1e-1, 1.0, 10.0})
    for (int s = 0; s < 4000; ++s) {
      std::vector<double> x(pr.n());
      double nn = 0;
      for (auto& v : x) v = N(rng), nn += v * v;
      for (auto& v : x) v *= r / std::sqrt(nn);
      for (const auto& p : pr.parameters) x.push_back(sample_parameter(p, rng));
      const double g = eval_terms(G, x) / std::pow(r, 2 * dlo);
      if (g < best) best = g, bx = x;
    }
  if (bx.empty()) return false;
  value = at_point(pr, G, bx, at);
  return cln::minusp(value);
}

// An exact certificate for this c (spec 3.5), or why there is none.
bool certified(const Problem& pr, const std::vector<GiNaC::ex>& c, const Terms& G, double& margin, std::string& why) {
  const std::vector<Multiplier> mult = putinar_multipliers(pr);
  AffinePoly A;
  A.g0 = G;
  const Basis B = sos_basis(support_with(G, multiplier_support(mult)), pr.n());
  const SosSolve fx = solve_sos(A, B, SosMode::Fixed, 0, mult);
  if (fx.sol.status != 0 && fx.sol.status != 3) {
    why = "the Gram search stopped: " + status_text(fx.sol.status);
    return false;
  }
  margin = fx.t;
  const ExactCert e = exact_certificate(G, B, mult, fx);
  if (!e.ok) {
    why = fmt::format("the Gram search (margin {:.3g}) gave no exact certificate: {}", margin, e.why);
    return false;
  }
  const CheckResult r = check_certificate(certificate_json(pr, c, B, e.Q, mult, e.S));
  why = r.why;
  return r.ok;
}

}  // namespace

// certified (exit 0), refuted by a rational point with G < 0 exactly (exit 1),
// else not established (exit 3) saying what was tried.
int run_check_with(const Problem& pr, const std::string& text) {
  const std::vector<GiNaC::ex> c = parse_controller(pr, text);
  const Terms G = density_G_fixed(pr, c);
  double margin = 0;
  std::string why;
  if (certified(pr, c, G, margin, why)) {
    std::printf("certified: G of (%s) = z'Qz%s with every Gram matrix >= 0 exactly (margin %.4g); every hypothesis checked\n",
                pr.q() ? "7.7" : "6.18", pr.q() ? " + sum s_j c_j" : "", margin);
    return 0;
  }
  refute_or_not_established(pr, G, "G", why);
}

void refute_or_not_established(const Problem& pr, const Terms& G, const std::string& name, const std::string& why,
                               bool print_point) {
  std::vector<Rational> at;
  Rational value;
  int L = 0;
  const bool near = near_origin(pr, G, at, value, L);
  if (near || counterexample(pr, G, at, value)) {
    const auto names = pr.xp_names();
    std::string s;
    for (std::size_t k = 0; k < at.size(); ++k) s += fmt::format("{}={:.6g}, ", names[k], cln::double_approx(at[k]));
    if (print_point)
      std::printf("counterexample: %s%s=%.6g (exactly %s)%s\n", s.c_str(), name.c_str(), cln::double_approx(value),
                rat_str(value).c_str(),
                near ? fmt::format("; the degree-{} part of {} is negative in this direction, so {} < 0 arbitrarily close to 0",
                                   L, name, name).c_str() : "");
    throw Refuted(fmt::format("{} < 0 at {}exactly {} (a rational point, {} evaluated in rationals)", name, s, rat_str(value), name));
  }
  throw NotEstablished(fmt::format("no certificate ({}) and no counterexample: the degree-{} part of {} sampled in 4000 seeded "
                                   "directions and the axes next to 0, {}/|x|^(2 d_lo) at 20000 points on spheres of radius "
                                   "1e-3 .. 10, {} >= 0 at each",
                                   why, L, name, name, name));
}

}  // namespace tfgen::convex

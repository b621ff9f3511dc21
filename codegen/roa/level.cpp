#include "roa/level.hpp"

#include "emit/numbers.hpp"

#include <cln/integer.h>
#include <cln/real.h>
#include <fmt/format.h>

#include <cmath>

namespace tfgen::roa {
namespace {

Terms terms(const GiNaC::ex& e, const ClosedLoop& cl) { return convex::terms_of(e, cl.xp()); }

std::string box_text(const std::string& p, const Rational& r, bool lower) {
  if (lower) return cln::zerop(r) ? p : p + (cln::minusp(r) ? " + " + convex::rat_str(-r) : " - " + convex::rat_str(r));
  return cln::zerop(r) ? "-" + p : convex::rat_str(r) + " - " + p;
}

// The exact certificate of a margin solve of one constraint (no variables).
std::optional<std::vector<Block>> exact_blocks(const SosCon& con, const Solution& s, std::string& why) {
  const convex::ExactCert e = exact_con(con, {}, s, 0);
  if (!e.ok) {
    why = con.what + ": " + e.why;
    return std::nullopt;
  }
  std::vector<Block> out{{"1", con.basis.z, e.Q}};
  for (std::size_t j = 0; j < con.mult.size(); ++j) out.push_back({con.mult[j].weight_text, con.mult[j].basis, e.S[j]});
  return out;
}

// p - sum s_j c_j = z'Gz with G > 0 on a basis holding every x_i^(k/2).
std::optional<std::vector<Block>> definite_blocks(const ClosedLoop& cl, const GiNaC::ex& p, int k,
                                                  const std::vector<Multiplier>& mult, const std::string& what,
                                                  std::string& why) {
  Program prog;
  prog.margin = true;
  SosCon con{what, {terms(p, cl), {}}, {}, mult};
  con.basis = basis_for(con.p, mult, cl.pr.n());
  prog.cons.push_back(con);
  const Solution s = solve(prog);
  if (!s.ok()) return why = unsolved_text(s, what), std::nullopt;
  if (s.t <= 0) return why = fmt::format("{}: no positive-definite Gram matrix (margin {:.3g})", what, s.t), std::nullopt;
  auto blocks = exact_blocks(con, s, why);
  if (!blocks) return std::nullopt;
  if (!convex::ldl_definiteness(blocks->front().gram).pd)
    return why = what + ": the rounded Gram matrix is not positive definite", std::nullopt;
  for (std::size_t i = 0; i < cl.pr.n(); ++i) {
    Mono m(cl.pr.n() + cl.pr.q(), 0);
    m[i] = k / 2;
    if (std::find(con.basis.z.begin(), con.basis.z.end(), m) == con.basis.z.end())
      return why = what + ": the basis lacks " + convex::mono_str(m, cl.names()), std::nullopt;
  }
  return blocks;
}

// x1, ..., xn as monomials over (x, p).
std::vector<Mono> state_basis(const ClosedLoop& cl) {
  std::vector<Mono> z;
  for (std::size_t i = 0; i < cl.pr.n(); ++i) z.push_back(Mono(cl.pr.n() + cl.pr.q(), 0)), z.back()[i] = 1;
  return z;
}

}  // namespace

Rational floor_sig(double v, int digits) {
  if (v == 0) return 0;
  const int k = digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(v))));
  const cln::cl_I ten = 10;
  const Rational s = k >= 0 ? Rational(cln::expt_pos(ten, k)) : Rational(1) / cln::expt_pos(ten, -k);
  return cln::floor1(convex::exact(v) * s) / s;
}

Rational round_sig(double v, int digits) {
  if (v == 0) return 0;
  const int k = digits - 1 - static_cast<int>(std::floor(std::log10(std::abs(v))));
  const cln::cl_I ten = 10;
  const Rational s = k >= 0 ? Rational(cln::expt_pos(ten, k)) : Rational(1) / cln::expt_pos(ten, -k);
  return cln::round1(convex::exact(v) * s) / s;
}

GiNaC::ex norm_power(const Symbols& x, int d) {
  GiNaC::ex s = 0;
  for (const auto& v : x) s += v * v;
  return GiNaC::expand(GiNaC::pow(s, d));
}

std::vector<Multiplier> box_multipliers(const convex::Problem& pr, int top) {
  std::vector<Multiplier> out;
  const std::size_t n = pr.n(), dims = n + pr.q();
  std::vector<Mono> w;
  for (Mono m : convex::monomials(static_cast<int>(n), 1, std::max(1, (top - 1) / 2))) m.resize(dims), w.push_back(m);
  const Mono one(dims, 0);
  for (std::size_t i = 0; i < pr.q(); ++i) {
    const convex::Parameter& p = pr.parameters[i];
    Mono pi(dims, 0);
    pi[n + i] = 1;
    Multiplier lo{{{pi, 1}}, box_text(p.name, p.lo, true), w}, hi{{{pi, -1}}, box_text(p.name, p.hi, false), w};
    if (!cln::zerop(p.lo)) lo.weight[one] = -p.lo;
    if (!cln::zerop(p.hi)) hi.weight[one] = p.hi;
    out.push_back(lo);
    out.push_back(hi);
  }
  return out;
}

int default_d(const ClosedLoop& cl, const GiNaC::ex& V) {
  const int D = high_degree(vdot(V, cl.F, cl.x()), cl.xp()), degV = high_degree(V, cl.x());
  return std::max(1, (D - degV + 1) / 2);
}

bool certify_hypotheses(const ClosedLoop& cl, const GiNaC::ex& V, const std::string& key, RoaCertificate& c,
                        std::string& why) {
  const Symbols x = cl.x();
  const RatMatrix P = quadratic_matrix(V, x, cl.pr.p);
  if (!P.empty()) {
    const convex::Definiteness d = convex::ldl_definiteness(P);
    if (!d.pd) throw InputError(key + ": V is not positive definite (its matrix: " + (d.why.empty() ? "a zero pivot" : d.why) + ")");
    c.v_positive = {{"1", state_basis(cl), P}};
  } else {
    const int kv = low_degree(V, x);
    if (kv % 2) throw InputError(fmt::format("{}: V's lowest terms have odd degree {}: V is not positive definite", key, kv));
    auto b = definite_blocks(cl, V, kv, {}, "V positive definite", why);
    if (!b) return false;
    c.v_positive = *b;
  }
  const GiNaC::ex Vd = vdot(V, cl.F, x);
  c.local_degree = low_degree(Vd, x);
  if (Vd.is_zero() || c.local_degree % 2)
    throw InputError(fmt::format("{}: V' = grad V . F has lowest terms of odd degree {}: not negative definite near 0", key, c.local_degree));
  const GiNaC::ex local = -homogeneous_part(Vd, x, c.local_degree);
  const RatMatrix L = quadratic_matrix(local, x, cl.pr.p);
  if (!L.empty()) {
    if (!convex::ldl_definiteness(L).pd)
      throw InputError(key + ": V' is not negative definite near 0 (the Hessian of V' at 0 is not negative definite)");
    c.vdot_local = {{"1", state_basis(cl), L}};
    return true;
  }
  const auto mult = box_multipliers(cl.pr, high_degree(local, cl.xp()));
  auto b = definite_blocks(cl, local, c.local_degree, mult, "V' negative definite near 0", why);
  if (!b) return false;
  c.vdot_local = *b;
  return true;
}

}  // namespace tfgen::roa

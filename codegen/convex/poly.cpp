#include "convex/poly.hpp"

#include "emit/expression.hpp"
#include "emit/numbers.hpp"

#include <cln/dfloat.h>
#include <cln/io.h>
#include <cln/real.h>
#include <cln/rational_io.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tfgen::convex {

namespace {

const GiNaC::numeric kHuge = GiNaC::numeric(10).power(100);  // the coefficient rule's bound

// "about 3e200" for a number too long to print.
std::string magnitude_text(const GiNaC::numeric& v) {
  const double lg = GiNaC::log(GiNaC::abs(v)).to_double() / std::log(10.0), e = std::floor(lg + 1e-9);
  return fmt::format("about {}{:.2g}e{}", v.is_negative() ? "-" : "", std::pow(10.0, lg - e), static_cast<long>(e));
}

void check_number(const GiNaC::numeric& v, const std::string& key) {
  for (const GiNaC::numeric& part : {v.real(), v.imag()}) {
    const GiNaC::numeric a = GiNaC::abs(part);
    if (a.is_zero() || (a <= kHuge && a * kHuge >= 1)) continue;
    throw InputError(fmt::format("{}: the number {} is outside the coefficient range (0, or 1e-100 <= |v| <= 1e100)",
                                 key, magnitude_text(part)));
  }
}

void check_numbers(const GiNaC::ex& e, const std::string& key) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return check_number(GiNaC::ex_to<GiNaC::numeric>(e), key);
  for (std::size_t i = 0; i < e.nops(); ++i) check_numbers(e.op(i), key);
}

}  // namespace

void check_magnitudes(const GiNaC::ex& e, const std::string& key) {
  check_numbers(e, key);
  const GiNaC::ex x = GiNaC::expand(e);
  check_numbers(x, key);
  GiNaC::numeric lo = 0, hi = 0;
  const auto see = [&](const GiNaC::ex& t) {
    GiNaC::ex c = 1;
    if (GiNaC::is_a<GiNaC::numeric>(t)) c = t;
    else if (GiNaC::is_a<GiNaC::mul>(t))
      for (std::size_t i = 0; i < t.nops(); ++i)
        if (GiNaC::is_a<GiNaC::numeric>(t.op(i))) c = t.op(i);
    const GiNaC::numeric a = GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(c));
    if (a.is_zero()) return;
    if (lo.is_zero() || a < lo) lo = a;
    if (a > hi) hi = a;
  };
  if (GiNaC::is_a<GiNaC::add>(x))
    for (std::size_t i = 0; i < x.nops(); ++i) see(x.op(i));
  else
    see(x);
  if (!lo.is_zero() && hi > lo * kHuge)
    throw InputError(fmt::format("{}: its coefficients span more than 100 decades ({} to {}), beyond the coefficient rule",
                                 key, magnitude_text(lo), magnitude_text(hi)));
}

GiNaC::ex parse_expr(const std::string& text, const GiNaC::symtab& table, const std::string& key) {
  const GiNaC::ex e = read_expression(text, table, key, "");  // decimals exactly (emit/expression.hpp); tables vary (--check: states)
  check_magnitudes(e, key);
  return e;
}

bool is_rational_polynomial(const GiNaC::ex& e, const std::vector<GiNaC::symbol>& vars) {
  GiNaC::lst l;
  for (const auto& v : vars) l.append(v);
  const GiNaC::ex x = GiNaC::expand(e);
  if (!x.is_polynomial(l)) return false;
  GiNaC::exmap zero;
  for (const auto& v : vars) zero[v] = 1;
  // every coefficient must be a rational number (no other symbols, no sin(1))
  const GiNaC::ex terms = GiNaC::is_a<GiNaC::add>(x) ? x : GiNaC::ex(GiNaC::lst{x});
  for (std::size_t i = 0; i < terms.nops(); ++i) {
    const GiNaC::ex c = terms.op(i).subs(zero);
    if (!GiNaC::is_a<GiNaC::numeric>(c) || !GiNaC::ex_to<GiNaC::numeric>(c).is_rational()) return false;
  }
  return true;
}

Terms terms_of(const GiNaC::ex& e, const std::vector<GiNaC::symbol>& vars) {
  Terms out;
  const GiNaC::ex x = GiNaC::expand(e);
  if (x.is_zero()) return out;
  GiNaC::exmap one;
  for (const auto& v : vars) one[v] = 1;
  const auto add_term = [&](const GiNaC::ex& t) {
    Mono m(vars.size());
    for (std::size_t k = 0; k < vars.size(); ++k) m[k] = t.degree(vars[k]);
    const GiNaC::ex c = t.subs(one);
    out[m] += GiNaC::ex_to<GiNaC::numeric>(c).to_cl_N() == 0 ? Rational(0)
              : cln::the<cln::cl_RA>(GiNaC::ex_to<GiNaC::numeric>(c).to_cl_N());
  };
  if (GiNaC::is_a<GiNaC::add>(x))
    for (std::size_t i = 0; i < x.nops(); ++i) add_term(x.op(i));
  else
    add_term(x);
  for (auto it = out.begin(); it != out.end();) it = cln::zerop(it->second) ? out.erase(it) : std::next(it);
  return out;
}

GiNaC::ex mono_ex(const Mono& m, const std::vector<GiNaC::symbol>& vars) {
  GiNaC::ex e = 1;
  for (std::size_t k = 0; k < m.size(); ++k)
    if (m[k]) e *= GiNaC::pow(vars[k], m[k]);
  return e;
}

std::string mono_str(const Mono& m, const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (!m[k]) continue;
    if (!s.empty()) s += "*";
    s += names[k];
    if (m[k] > 1) s += "^" + std::to_string(m[k]);
  }
  return s.empty() ? "1" : s;
}

int degree(const Mono& m) {
  int d = 0;
  for (int e : m) d += e;
  return d;
}

Mono add(const Mono& a, const Mono& b) {
  Mono c(a);
  for (std::size_t k = 0; k < c.size(); ++k) c[k] += b[k];
  return c;
}

namespace {
void grow(std::vector<Mono>& out, Mono& cur, std::size_t k, int left) {
  if (k + 1 == cur.size()) {
    cur[k] = left;
    out.push_back(cur);
    return;
  }
  for (int e = left; e >= 0; --e) {
    cur[k] = e;
    grow(out, cur, k + 1, left - e);
  }
}
}  // namespace

std::vector<Mono> monomials(int dims, int lo, int hi) {
  std::vector<Mono> out;
  for (int d = lo; d <= hi; ++d) {
    Mono cur(static_cast<std::size_t>(dims));
    grow(out, cur, 0, d);
  }
  return out;
}

Rational rational_of(const std::string& text, const std::string& key) {
  Rational r;
  try {
    r = parse_rational(text);
  } catch (const InputError&) {
    throw InputError(key + ": '" + text + "' is not a number");
  }
  check_number(GiNaC::numeric(r), key);
  return r;
}

std::string rat_str(const Rational& r) {
  std::ostringstream os;
  os << r;
  return os.str();
}

std::string poly_string(const Terms& t, const std::vector<std::string>& names) {
  std::vector<std::pair<Mono, Rational>> v(t.begin(), t.end());
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return degree(a.first) < degree(b.first); });
  std::string s;
  for (const auto& [m, c] : v) {
    const bool neg = cln::minusp(c);
    const Rational mag = neg ? Rational(-c) : c;
    s += s.empty() ? (neg ? "-" : "") : (neg ? " - " : " + ");
    const bool one = degree(m) == 0;
    s += mag == 1 && !one ? mono_str(m, names) : rat_str(mag) + (one ? "" : "*" + mono_str(m, names));
  }
  return s.empty() ? "0" : s;
}

Rational exact(double d) { return cln::rational(cln::cl_DF(d)); }

}  // namespace tfgen::convex

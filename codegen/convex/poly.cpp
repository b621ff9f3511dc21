#include "convex/poly.hpp"

#include "emit/expression.hpp"
#include "emit/numbers.hpp"

#include <cln/dfloat.h>
#include <cln/io.h>
#include <cln/real.h>
#include <cln/rational_io.h>

#include <algorithm>
#include <sstream>

namespace tfgen::convex {

GiNaC::ex parse_expr(const std::string& text, const GiNaC::symtab& table, const std::string& key) {
  return read_expression(text, table, key, "");  // decimals exactly (emit/expression.hpp); tables vary (--check: states)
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
  try {
    return parse_rational(text);
  } catch (const InputError&) {
    throw InputError(key + ": '" + text + "' is not a number");
  }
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

// The independent checker of NAME.certificate.json (spec 6, certificate.hpp):
// the certificate's own text, parsed against its declared names, every
// hypothesis of Theorem 6 decided exactly, then the SOS identity.
#include "convex/certificate.hpp"
#include "convex/hypotheses.hpp"
#include "emit/numbers.hpp"

#include <fmt/format.h>

#include <sstream>

namespace tfgen::convex {
namespace {

using J = nlohmann::ordered_json;

const J& at(const J& j, const std::string& key, const std::string& path) {
  if (!j.is_object() || !j.contains(key)) throw InputError(path + key + ": missing");
  return j.at(key);
}

const J& array_at(const J& j, const std::string& key, std::size_t size, const std::string& path = "") {
  const J& v = at(j, key, path);
  if (!v.is_array() || (size != std::string::npos && v.size() != size))
    throw InputError(path + key + (size == std::string::npos ? ": must be a list" : fmt::format(": must be a list of {}", size)));
  return v;
}

Rational rational_ex(const GiNaC::ex& q, const std::string& what) {
  if (!GiNaC::is_a<GiNaC::numeric>(q) || !GiNaC::ex_to<GiNaC::numeric>(q).is_rational())
    throw InputError(what + ": is not a rational number");
  return cln::the<cln::cl_RA>(GiNaC::ex_to<GiNaC::numeric>(q).to_cl_N());
}

// The certificate's data, parsed against its states and parameters only.
struct Parsed {
  GiNaC::symtab table;
  Symbols x, p;
  ProblemFields d;
  std::vector<GiNaC::ex> c;
  GiNaC::ex expr(const J& j, const std::string& key) const {
    if (!j.is_string()) throw InputError(key + ": must be a string");
    return parse_expr(j.get<std::string>(), table, key);
  }
};

std::vector<std::string> names_at(const J& cert, const std::string& key) {
  std::vector<std::string> out;
  for (const auto& s : array_at(cert, key, std::string::npos)) {
    if (!s.is_string()) throw InputError(key + ": must be a list of names");
    out.push_back(s.get<std::string>());
  }
  return out;
}

void parse_boxes(const J& cert, Parsed& c) {
  const J& boxes = at(cert, "parameter_boxes", "");
  if (!boxes.is_object() || boxes.size() != c.p.size()) throw InputError("parameter_boxes: must give [lo, hi] for every parameter");
  for (const auto& s : c.p) {
    const std::string key = "parameter_boxes." + s.get_name();
    const J& b = array_at(boxes, s.get_name(), 2, "parameter_boxes.");
    c.d.parameters.push_back({s.get_name(), rational_ex(c.expr(b[0], key), key), rational_ex(c.expr(b[1], key), key)});
  }
}

Parsed parse(const J& cert) {
  Parsed c;
  c.d.states = names_at(cert, "states");
  c.d.inputs = names_at(cert, "inputs");
  for (const auto& s : c.d.states) c.x.emplace_back(s), c.table[s] = c.x.back();
  for (const auto& s : names_at(cert, "parameters")) c.p.emplace_back(s), c.table[s] = c.p.back();
  if (c.table.size() != c.x.size() + c.p.size()) throw InputError("parameters: a name is used twice in states and parameters");
  c.d.xp = c.x;
  c.d.xp.insert(c.d.xp.end(), c.p.begin(), c.p.end());
  parse_boxes(cert, c);
  const std::size_t n = c.x.size(), m = c.d.inputs.size();
  const J& f = array_at(cert, "f", n);
  const J& g = array_at(cert, "g", n);
  for (std::size_t i = 0; i < n; ++i) {
    c.d.f.push_back(c.expr(f[i], fmt::format("f[{}]", i)));
    c.d.g.emplace_back();
    const J& gi = g[i];
    if (!gi.is_array() || gi.size() != m) throw InputError(fmt::format("g[{}]: must be a list of {}", i, m));
    for (std::size_t k = 0; k < m; ++k) c.d.g[i].push_back(c.expr(gi[k], fmt::format("g[{}][{}]", i, k)));
  }
  c.d.h = c.expr(at(cert, "h", ""), "h");
  c.d.b = c.expr(at(cert, "b", ""), "b");
  c.d.a = c.expr(at(cert, "a", ""), "a");
  c.d.alpha = rational_ex(c.expr(at(cert, "alpha", ""), "alpha"), "alpha");
  const J& cs = array_at(cert, "c", m);
  for (std::size_t k = 0; k < m; ++k) c.c.push_back(c.expr(cs[k], fmt::format("c[{}]", k)));
  return c;
}

// F~ = f a + g c (the closed loop's vector field times h).
std::vector<GiNaC::ex> closed_loop(const Parsed& c) {
  std::vector<GiNaC::ex> F;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    GiNaC::ex Fi = c.d.f[i] * c.d.a;
    for (std::size_t k = 0; k < c.c.size(); ++k) Fi += c.d.g[i][k] * c.c[k];
    F.push_back(GiNaC::expand(Fi));
  }
  return F;
}

// Every hypothesis of Theorem 6 besides G >= 0 (spec 3.1-3.3): "" or the first that fails.
std::string hypotheses(const Parsed& c) {
  for (std::size_t k = 0; k < c.c.size(); ++k)
    if (!is_rational_polynomial(c.c[k], c.x)) return fmt::format("c[{}]: must be a polynomial in the states", k);
  if (auto why = b_positive_definite(c.d.b, c.x, c.p); !why.empty()) return "b: " + why;
  if (!cln::plusp(c.d.alpha)) return "alpha: must be positive";
  if (auto why = positive_by_even_terms(c.d.a, c.x, "a"); !why.empty()) return "a: " + why + " (rho = a / b^alpha >= 0)";
  if (auto why = positive_by_even_terms(c.d.h, c.x, "h"); !why.empty()) return "h: " + why + " ((6.31) needs h > 0)";
  if (auto why = vanishes_at_origin(c.d.f, c.x, "f"); !why.empty()) return why;
  const std::vector<GiNaC::ex> F = closed_loop(c);
  if (auto why = vanishes_at_origin(F, c.x, "F = f a + g c"); !why.empty()) return why;
  int D = 0;
  for (const auto& Fi : F) D = std::max(D, x_degree(Fi, c.x));
  const Integrability in = integrability(D, c.d.h, c.d.alpha, c.x);
  if (!in.holds) return "integrability (spec 3.3) fails for rho F / |x| on |x| >= 1: " + in.text;
  return "";
}

// A weight is a positive constant, p_i - r (p_i >= r) or r - p_i (p_i <= r);
// anything else (a state, a product, p^2) is rejected: its sign is not known.
std::string weight_bounds(const GiNaC::ex& w, const Symbols& p, CheckResult& r) {
  const GiNaC::ex e = GiNaC::expand(w);
  if (GiNaC::is_a<GiNaC::numeric>(e))
    return GiNaC::ex_to<GiNaC::numeric>(e).is_rational() && GiNaC::ex_to<GiNaC::numeric>(e).is_positive()
               ? "" : "a constant weight is not positive";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const GiNaC::ex k = e.coeff(p[i], 1), rest = GiNaC::expand(e - k * p[i]);
    if (!(k == 1 || k == -1) || !GiNaC::is_a<GiNaC::numeric>(rest) || !GiNaC::ex_to<GiNaC::numeric>(rest).is_rational()) continue;
    const Rational v = rational_ex(rest, "a weight");
    Bound& b = k == 1 ? r.lo[i] : r.hi[i];  // p - r >= 0: p >= r; r - p >= 0: p <= r
    const Rational bound = k == 1 ? Rational(-v) : v;
    if (!b.set || (k == 1 ? bound > b.v : bound < b.v)) b = {true, bound};
    return "";
  }
  std::ostringstream os;
  os << w;
  return "weight '" + os.str() + "' is neither a positive constant nor p - lo, hi - p";
}

std::string claim_text(const CheckResult& r) {
  std::string s = "G >= 0 for all x";
  for (std::size_t i = 0; i < r.parameters.size(); ++i) {
    const std::string lo = r.lo[i].set ? "[" + rat_str(r.lo[i].v) : "(-inf", hi = r.hi[i].set ? rat_str(r.hi[i].v) + "]" : "inf)";
    s += (i ? ", " : " and ") + r.parameters[i] + " in " + lo + ", " + hi;
  }
  return s;
}

// G of (6.31) for the certificate's F~ = f~ a + g~ c.
GiNaC::ex certificate_G(const Parsed& c) {
  const std::vector<GiNaC::ex> F = closed_loop(c);
  const GiNaC::ex &b = c.d.b, &h = c.d.h, alpha = GiNaC::numeric(c.d.alpha);
  GiNaC::ex div = 0, dot = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    div += F[i].diff(c.x[i]);
    dot += (alpha * h * b.diff(c.x[i]) + b * h.diff(c.x[i])) * F[i];
  }
  return b * h * div - dot;
}

// G - sum_k weight_k z_k' Q_k z_k, every Q_k PSD and every weight's sign known.
std::string blocks(const J& cert, const Parsed& c, GiNaC::ex& diff, CheckResult& r) {
  const J& bl = array_at(cert, "blocks", std::string::npos);
  for (std::size_t k = 0; k < bl.size(); ++k) {
    const std::string key = fmt::format("blocks[{}].", k);
    const J& bs = array_at(bl[k], "basis", std::string::npos, key);
    const J& gr = array_at(bl[k], "gram", bs.size(), key);
    RatMatrix Q(bs.size(), std::vector<Rational>(bs.size()));
    GiNaC::ex sq = 0;
    for (std::size_t i = 0; i < bs.size(); ++i) {
      if (!gr[i].is_array() || gr[i].size() != bs.size()) throw InputError(key + fmt::format("gram[{}]: must be a list of {}", i, bs.size()));
      for (std::size_t j = 0; j < bs.size(); ++j) {
        Q[i][j] = rational_ex(c.expr(gr[i][j], key + "gram"), key + "gram");
        sq += c.expr(bs[i], key + "basis") * GiNaC::numeric(Q[i][j]) * c.expr(bs[j], key + "basis");
      }
    }
    const Definiteness d = ldl_definiteness(Q);
    if (!d.psd) return "a Gram matrix is not positive semidefinite: " + d.why;
    const GiNaC::ex w = c.expr(at(bl[k], "weight", key), key + "weight");
    if (auto why = weight_bounds(w, c.p, r); !why.empty()) return why;
    diff -= w * sq;
  }
  return "";
}

// The box the weights prove contains the certificate's parameter_boxes.
std::string box_covers(const CheckResult& r, const Parsed& c) {
  for (std::size_t i = 0; i < c.p.size(); ++i) {
    const Parameter& p = c.d.parameters[i];
    if (r.lo[i].set && r.hi[i].set && r.lo[i].v > r.hi[i].v) return "the weights describe an empty box for " + p.name;
    if ((r.lo[i].set && r.lo[i].v > p.lo) || (r.hi[i].set && r.hi[i].v < p.hi))
      return "the box the weights prove (" + claim_text(r) + ") misses parameter_boxes." + p.name + " [" + rat_str(p.lo) +
             ", " + rat_str(p.hi) + "]";
  }
  return "";
}

std::string identity(GiNaC::ex diff) {
  diff = GiNaC::expand(diff);
  if (diff.is_zero()) return "";
  std::ostringstream os;  // GiNaC's printing: the checker knows no Problem
  os << diff;
  std::string why = "the identity G = sum weight basis' gram basis does not hold (difference " + os.str() + ")";
  return why.size() > 300 ? why.substr(0, 300) + "...)" : why;
}

std::string checked(const J& cert, const Parsed& c, CheckResult& r) {
  if (auto why = hypotheses(c); !why.empty()) return why;
  GiNaC::ex diff = certificate_G(c);
  // G >= 0 and G not the zero polynomial: G > 0 off its zero set, of measure 0 (Theorem 6: almost everywhere)
  if (GiNaC::expand(diff).is_zero()) return "G is identically 0: Theorem 6 needs div(rho F) > 0 almost everywhere";
  if (auto why = blocks(cert, c, diff, r); !why.empty()) return why;
  if (auto why = identity(diff); !why.empty()) return why;
  if (auto why = box_covers(r, c); !why.empty()) return why;
  const J& h = at(cert, "problem_hash", "");
  if (!h.is_string() || h.get<std::string>() != problem_hash(r.problem))
    return "problem_hash is not the hash of the certificate's problem (" + problem_hash(r.problem) + ")";
  return "";
}

}  // namespace

CheckResult check_certificate(const J& cert) {
  CheckResult r;
  if (!cert.is_object()) throw InputError("must be a JSON object");
  const Parsed c = parse(cert);
  for (const auto& s : c.p) r.parameters.push_back(s.get_name());
  r.lo.resize(c.p.size());
  r.hi.resize(c.p.size());
  for (std::size_t i = 0; i < c.x.size(); ++i)
    for (std::size_t k = 0; k < c.c.size(); ++k)
      if (!is_rational_polynomial(c.d.g[i][k], c.d.xp)) throw InputError(fmt::format("g[{}][{}]: must be a polynomial", i, k));
  for (std::size_t i = 0; i < c.x.size(); ++i)
    if (!is_rational_polynomial(c.d.f[i], c.d.xp)) throw InputError(fmt::format("f[{}]: must be a polynomial", i));
  for (const auto& [key, e] : {std::pair<const char*, GiNaC::ex>{"h", c.d.h}, {"b", c.d.b}, {"a", c.d.a}})
    if (!is_rational_polynomial(e, c.d.xp)) throw InputError(std::string(key) + ": must be a polynomial");
  r.problem = canonical_form(c.d);
  r.why = checked(cert, c, r);
  r.ok = r.why.empty();
  if (r.ok) r.claim = claim_text(r);
  return r;
}

}  // namespace tfgen::convex

// The checker of NAME.roa.json (spec section 4): exact, no solver.
#include "roa/certificate.hpp"

#include "convex/ldl.hpp"
#include "emit/numbers.hpp"

#include <fmt/format.h>

namespace tfgen::roa {
namespace {

using J = nlohmann::ordered_json;

struct Ctx {  // the certificate's variables
  Symbols x, p, xp;
  std::vector<std::string> names;
  GiNaC::symtab table;
  std::vector<std::pair<Rational, Rational>> box;
};

const J& at(const J& j, const std::string& key) {
  if (!j.is_object() || !j.contains(key)) throw InputError(key + ": missing");
  return j.at(key);
}

std::string text(const J& j, const std::string& key) {
  if (!j.is_string()) throw InputError(key + ": must be a string");
  return j.get<std::string>();
}

GiNaC::ex poly(const Ctx& c, const J& j, const std::string& key) {
  const GiNaC::ex e = convex::parse_expr(text(j, key), c.table, key);
  if (!convex::is_rational_polynomial(e, c.xp)) throw InputError(key + ": not a polynomial with rational coefficients");
  return GiNaC::expand(e);
}

Ctx context(const J& cert) {
  Ctx c;
  for (const auto& s : at(cert, "states")) c.names.push_back(text(s, "states")), c.x.emplace_back(c.names.back());
  const J& boxes = at(cert, "parameter_boxes");
  for (const auto& s : at(cert, "parameters")) {
    const std::string n = text(s, "parameters");
    c.names.push_back(n), c.p.emplace_back(n);
    const J& b = at(boxes, n);
    if (!b.is_array() || b.size() != 2) throw InputError("parameter_boxes." + n + ": must be [lo, hi]");
    c.box.emplace_back(parse_rational(text(b[0], "parameter_boxes")), parse_rational(text(b[1], "parameter_boxes")));
  }
  c.xp = c.x;
  c.xp.insert(c.xp.end(), c.p.begin(), c.p.end());
  for (std::size_t i = 0; i < c.xp.size(); ++i) c.table[c.names[i]] = c.xp[i];
  return c;
}

Mono monomial(const Ctx& c, const J& j, const std::string& key) {
  const Terms t = convex::terms_of(poly(c, j, key), c.xp);
  if (t.size() != 1 || t.begin()->second != 1) throw InputError(key + ": '" + text(j, key) + "' is not a monomial");
  return t.begin()->first;
}

struct Gram {
  std::vector<Mono> z;
  RatMatrix G;
};

Gram gram(const Ctx& c, const J& b, const std::string& key) {
  Gram g;
  for (const auto& m : at(b, "basis")) g.z.push_back(monomial(c, m, key + ".basis"));
  const J& rows = at(b, "gram");
  if (!rows.is_array() || rows.size() != g.z.size()) throw InputError(key + ".gram: must be a square matrix of the basis' size");
  for (const auto& r : rows) {
    if (!r.is_array() || r.size() != g.z.size()) throw InputError(key + ".gram: must be a square matrix of the basis' size");
    g.G.emplace_back();
    for (const auto& v : r) g.G.back().push_back(parse_rational(text(v, key + ".gram")));
  }
  return g;
}

Terms quadratic(const Gram& g) {  // z'Gz
  Terms t;
  for (std::size_t a = 0; a < g.z.size(); ++a)
    for (std::size_t b = 0; b < g.z.size(); ++b) t[convex::add(g.z[a], g.z[b])] += g.G[a][b];
  return t;
}

void add_to(Terms& t, const Terms& u, const Terms& w) {  // t += u * w
  for (const auto& [m, a] : u)
    for (const auto& [n, b] : w) t[convex::add(m, n)] += a * b;
}

bool equal(Terms a, const Terms& b) {
  for (const auto& [m, v] : b) a[m] -= v;
  for (const auto& [m, v] : a)
    if (!cln::zerop(v)) return false;
  return true;
}

// A weight >= 0 on the box: a positive constant, p_i - r with r <= lo_i, or r - p_i with r >= hi_i.
bool weight_ok(const Ctx& c, const Terms& w) {
  const Mono one(c.xp.size(), 0);
  Rational k = w.count(one) ? w.at(one) : Rational(0);
  if (w.size() == 1 && w.count(one)) return cln::plusp(k);
  if (w.size() > 2 || (w.size() == 2 && !w.count(one))) return false;
  for (const auto& [m, v] : w) {
    if (m == one) continue;
    for (std::size_t i = 0; i < c.p.size(); ++i) {
      Mono pi(c.xp.size(), 0);
      pi[c.x.size() + i] = 1;
      if (m != pi) continue;
      if (v == 1) return -k <= c.box[i].first;
      if (v == -1) return k >= c.box[i].second;
    }
  }
  return false;
}

// sum_k weight_k z_k' G_k z_k, every G_k PSD and weight ok; "" or why not.
std::string weighted_sum(const Ctx& c, const J& blocks, const std::string& key, Terms& sum) {
  if (!blocks.is_array()) throw InputError(key + ": must be a list of blocks");
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const std::string bk = fmt::format("{}[{}]", key, k);
    const Terms w = convex::terms_of(poly(c, at(blocks[k], "weight"), bk + ".weight"), c.xp);
    const Gram g = gram(c, blocks[k], bk);
    if (!weight_ok(c, w)) return bk + ".weight: not a positive constant or a constraint of the parameter box";
    const convex::Definiteness d = convex::ldl_definiteness(g.G);
    if (!d.psd) return bk + ".gram: not positive semidefinite (" + d.why + ")";
    add_to(sum, w, quadratic(g));
  }
  return "";
}

// p - sum multipliers = z'Gz with G > 0 and z holding every x_i^(k/2).
std::string definite(const Ctx& c, const GiNaC::ex& p, const J& b, const std::string& key, int k) {
  const Gram g = gram(c, b, key);
  if (!convex::ldl_definiteness(g.G).pd) return key + ".gram: not positive definite (exact LDL^T)";
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    Mono m(c.xp.size(), 0);
    m[i] = k / 2;
    if (std::find(g.z.begin(), g.z.end(), m) == g.z.end()) return key + ".basis: lacks " + convex::mono_str(m, c.names);
  }
  Terms sum = quadratic(g);
  if (b.contains("multipliers")) {
    const std::string why = weighted_sum(c, b.at("multipliers"), key + ".multipliers", sum);
    if (!why.empty()) return why;
  }
  if (!equal(convex::terms_of(p, c.xp), sum)) return key + ": the identity does not hold exactly";
  return "";
}

std::string check_claims(const Ctx& c, const J& cert) {
  std::vector<GiNaC::ex> F;
  const J& Fj = at(cert, "F");
  if (!Fj.is_array() || Fj.size() != c.x.size()) throw InputError("F: must have one expression per state");
  GiNaC::exmap zero;
  for (const auto& s : c.x) zero[s] = 0;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    F.push_back(poly(c, Fj[i], fmt::format("F[{}]", i)));
    if (!F.back().subs(zero).is_zero()) return fmt::format("F[{}]: F(0, p) is not 0", i);
  }
  const GiNaC::ex V = poly(c, at(cert, "V"), "V");
  for (const auto& q : c.p)
    if (V.has(q)) return "V: depends on a parameter";
  if (!V.subs(zero).is_zero()) return "V: V(0) is not 0";
  const Rational gamma = parse_rational(text(at(cert, "gamma"), "gamma"));
  if (!cln::plusp(gamma)) return "gamma: not positive";
  const J& dj = at(cert, "d");
  if (!dj.is_number_integer() || dj.get<int>() < 0 || dj.get<int>() > 20) throw InputError("d: must be an integer 0..20");
  const GiNaC::ex Vd = vdot(V, F, c.x);  // recomputed, never read
  const int kv = low_degree(V, c.x), k = low_degree(Vd, c.x);
  if (kv % 2 || V.is_zero()) return "V: its lowest terms have odd degree: not positive definite";
  std::string why = definite(c, V, at(cert, "V_positive"), "V_positive", kv);
  if (!why.empty()) return why;
  const J& local = at(cert, "Vdot_local");
  if (Vd.is_zero() || k % 2 || !at(local, "degree").is_number_integer() || at(local, "degree").get<int>() != k)
    return fmt::format("Vdot_local.degree: V''s lowest terms have degree {}", k);
  why = definite(c, -homogeneous_part(Vd, c.x, k), local, "Vdot_local", k);
  if (!why.empty()) return why;
  const GiNaC::ex s = norm_power(c.x, dj.get<int>());
  const GiNaC::ex lhs = s * (V - GiNaC::numeric(gamma)) + poly(c, at(cert, "lambda"), "lambda") * Vd;  // (R1)
  Terms sum;
  why = weighted_sum(c, at(cert, "blocks"), "blocks", sum);
  if (!why.empty()) return why;
  if (!equal(convex::terms_of(lhs, c.xp), sum)) return "blocks: (R1) (x'x)^d (V - gamma) + lambda V' = sum weight z'Gz does not hold exactly";
  return "";
}

}  // namespace

RoaCheck check_certificate(const J& cert) {
  RoaCheck r;
  if (text(at(cert, "kind"), "kind") != "region_of_attraction") throw InputError("kind: not a region_of_attraction certificate");
  const Ctx c = context(cert);
  r.why = check_claims(c, cert);
  r.ok = r.why.empty();
  std::string box;
  for (std::size_t i = 0; i < c.p.size(); ++i)
    box += fmt::format("{}{} in [{}, {}]", box.empty() ? ", for every " : " and ", c.names[c.x.size() + i],
                       convex::rat_str(c.box[i].first), convex::rat_str(c.box[i].second));
  r.claim = "every trajectory that starts in the connected component of {V < " + text(cert.at("gamma"), "gamma") +
            "} containing 0 stays in it and converges to 0" + box;
  return r;
}

void check_against_problem(const J& cert, const convex::Problem& pr, const std::string& file) {
  const auto other = [&](const std::string& what) {
    throw InputError("a certificate of another problem: its " + what + " differs from " + file);
  };
  if (cert.at("states") != J(pr.states)) other("states");
  J ps = J::array(), boxes = J::object();
  for (const auto& p : pr.parameters) ps.push_back(p.name), boxes[p.name] = {convex::rat_str(p.lo), convex::rat_str(p.hi)};
  if (cert.at("parameters") != ps || cert.at("parameter_boxes") != boxes) other("parameters");
  if (at(cert, "inputs") != J(pr.inputs)) other("inputs");
  GiNaC::symtab t;
  for (std::size_t i = 0; i < pr.n(); ++i) t[pr.states[i]] = pr.x[i];
  for (std::size_t k = 0; k < pr.q(); ++k) t[pr.parameters[k].name] = pr.p[k];
  const J& uj = at(cert, "u");
  if (!uj.is_array() || uj.size() != pr.m()) other("u");
  std::vector<GiNaC::ex> u;
  for (std::size_t k = 0; k < pr.m(); ++k) u.push_back(convex::parse_expr(text(uj[k], "u"), t, "u"));
  std::vector<GiNaC::ex> F;
  for (std::size_t i = 0; i < pr.n(); ++i) {
    GiNaC::ex e = pr.f[i];
    for (std::size_t k = 0; k < pr.m(); ++k) e += pr.g[i][k] * u[k];
    const GiNaC::ex Fi = convex::parse_expr(text(cert.at("F").at(i), "F"), t, "F");
    if (!GiNaC::expand(e - Fi).is_zero()) other(fmt::format("F[{}] (the closed loop f + g u)", i));
  }
}

}  // namespace tfgen::roa

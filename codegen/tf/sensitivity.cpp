// Sensitivity of the control law to one input (spec section 6): degrees and
// ranges of (5.20), the dominant coefficient ν_{1,J}, and code for all ν_ij.
#include "tf/sensitivity.hpp"

#include "emit/printer.hpp"
#include "emit/render.hpp"
#include "tf/bipoly.hpp"
#include "tf/design.hpp"
#include "tf/generate.hpp"
#include "tf/templates.hpp"
#include "version.hpp"

#include <fmt/format.h>
#include <cln/integer_io.h>
#include <ginac/ginac.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <random>
#include <sstream>
#include <unordered_map>

namespace tfgen {

namespace {

// Variables of the substituted law u'(ε, κ): the inputs keep their indices;
// ε and κ take two indices above every input (Layout keeps inputs < 64).
constexpr std::uint32_t kEps = 62, kKappa = 63;

std::vector<std::string> inputs_of(const Layout& L) {
  std::vector<std::string> v{"y"};
  for (int i = 1; i <= L.n; ++i) v.push_back(fmt::format("eta[{}]", i));
  for (int i = 1; i <= L.n; ++i) v.push_back(fmt::format("lambda[{}]", i));
  for (int i = 1; i <= L.q; ++i) v.push_back(fmt::format("theta_hat[{}]", i));
  v.push_back("rho_hat");
  return v;
}

std::uint32_t input_var(const Layout& L, const std::string& input) {
  for (std::size_t i = 0; i < L.in.size(); ++i)
    if (L.in[i] == input) return static_cast<std::uint32_t>(i);
  throw SpecError("--sensitivity: '" + input + "' is not an input of the control law");
}

// u with c_i = d_i = γ = κ, Γ = κI, x → x + ε and sgn(b_m) fixed; k numeric
// (k given) or left as parameters (k empty). Memoised rebuild in the same DAG.
NodeId substitute(Design& d, std::uint32_t x, const std::vector<Rational>& k, int sgn_b /* 0: keep a parameter */) {
  Dag& g = *d.dag;
  const Layout& L = d.layout;
  std::unordered_map<std::uint32_t, NodeId> leaf;
  const NodeId kappa = g.var(kKappa), eps = g.var(kEps);
  for (int i = 1; i <= L.rho; ++i) leaf[L.c(i)] = leaf[L.d(i)] = kappa;
  leaf[L.gamma()] = kappa;
  for (int i = 1; i <= L.q; ++i)
    for (int j = 1; j <= L.q; ++j) leaf[L.Gamma(i, j)] = i == j ? kappa : g.zero();
  if (sgn_b != 0) leaf[L.sgn_b()] = g.constant(sgn_b);
  for (std::size_t i = 0; i < k.size(); ++i) leaf[L.k(static_cast<int>(i) + 1)] = g.constant(k[i]);
  leaf[x] = g.add(g.var(x), eps);

  std::unordered_map<NodeId, NodeId> memo;
  const NodeId root = d.u.id();
  for (NodeId id : g.reachable({root})) {
    const Node n = g.node(id);  // copy: interning may grow the node vector
    NodeId r = id;
    switch (n.kind) {
      case Kind::Func: throw std::logic_error("sensitivity: the linear design has no elementary functions");
      case Kind::Const: break;
      case Kind::Var:
        if (auto it = leaf.find(n.var); it != leaf.end()) r = it->second;
        break;
      case Kind::Add: {
        std::vector<std::pair<NodeId, Rational>> t;
        for (const auto& [c, a] : n.terms) t.push_back({memo.at(c), a});
        r = g.sum(t, n.coef);
        break;
      }
      case Kind::Mul: {
        std::vector<std::pair<NodeId, int>> f;
        for (const auto& [b, e] : n.factors) f.push_back({memo.at(b), e});
        r = g.product(f, n.coef);
        break;
      }
    }
    memo[id] = r;
  }
  return memo.at(root);
}

// Exact degrees: u' evaluated at a random point as bivariate polynomials in
// (ε, κ) over Z_p, p = 2^61 − 1. A coefficient that is a nonzero polynomial
// vanishes there with probability below 1e-15 for these degrees.
struct Probe {
  std::vector<NodeId> order;
  std::unordered_map<NodeId, BiPolyP> value;
};

Probe probe(const Dag& g, NodeId root, std::uint64_t seed) {
  Probe p;
  p.order = g.reachable({root});
  std::mt19937_64 rng(seed);
  std::unordered_map<std::uint32_t, std::uint64_t> point;
  auto leaf = [&](std::uint32_t v) {
    if (v == kEps) return BiPolyP::monomial(1, 0);
    if (v == kKappa) return BiPolyP::monomial(0, 1);
    auto it = point.find(v);
    if (it == point.end()) it = point.emplace(v, rng() % Zp::kP).first;
    return BiPolyP::constant(it->second);
  };
  for (NodeId id : p.order) {
    const Node& n = g.node(id);
    BiPolyP r;
    switch (n.kind) {
      case Kind::Func: throw std::logic_error("sensitivity: the linear design has no elementary functions");
      case Kind::Const: r = BiPolyP::constant(Zp::from(n.coef)); break;
      case Kind::Var: r = leaf(n.var); break;
      case Kind::Add:
        r = BiPolyP::constant(Zp::from(n.coef));
        for (const auto& [c, a] : n.terms) r.add_scaled(p.value.at(c), Zp::from(a));
        break;
      case Kind::Mul:
        r = BiPolyP::constant(Zp::from(n.coef));
        for (const auto& [b, e] : n.factors)
          for (int i = 0; i < e; ++i) r = r * p.value.at(b);
        break;
    }
    r.trim();
    p.value.emplace(id, std::move(r));
  }
  return p;
}

// [ε^i κ^j] of DAG nodes as GiNaC polynomials in the inputs, i ∈ {0, 1},
// memoised, pruned by the probe's κ-ranges so that only coefficients near
// the top in κ are ever formed.
class Coefficients {
 public:
  Coefficients(const Dag& g, const Probe& p, const Layout& L) : g_(g), p_(p) {
    for (std::size_t v = 0; v < L.in.size(); ++v) sym_.emplace(static_cast<std::uint32_t>(v), GiNaC::symbol(L.in[v]));
  }

  GiNaC::ex operator()(NodeId id, int i, int j) {
    const auto [lo, hi] = p_.value.at(id).kappa_range(i);
    if (lo < 0 || j < lo || j > hi) return 0;
    const std::uint64_t key = (static_cast<std::uint64_t>(id) << 24) | (static_cast<std::uint64_t>(i) << 16) |
                              static_cast<std::uint64_t>(j);
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    const Node& n = g_.node(id);
    GiNaC::ex r = 0;
    switch (n.kind) {
      case Kind::Func: throw std::logic_error("sensitivity: the linear design has no elementary functions");
      case Kind::Const: r = (i == 0 && j == 0) ? GiNaC::ex(GiNaC::numeric(n.coef)) : GiNaC::ex(0); break;
      case Kind::Var:
        if (n.var == kEps) r = (i == 1 && j == 0) ? 1 : 0;
        else if (n.var == kKappa) r = (i == 0 && j == 1) ? 1 : 0;
        else r = (i == 0 && j == 0) ? GiNaC::ex(sym_.at(n.var)) : GiNaC::ex(0);
        break;
      case Kind::Add:
        if (i == 0 && j == 0) r = GiNaC::numeric(n.coef);
        for (const auto& [c, a] : n.terms) r += GiNaC::numeric(a) * (*this)(c, i, j);
        r = r.expand();
        break;
      case Kind::Mul: {
        std::vector<NodeId> f;
        for (const auto& [b, e] : n.factors)
          for (int k = 0; k < e; ++k) f.push_back(b);
        r = (GiNaC::numeric(n.coef) * product(f, f.size(), i, j)).expand();
        break;
      }
    }
    memo_.emplace(key, r);
    return r;
  }

 private:
  // [ε^i κ^j] of f[0]·...·f[len−1]; the κ-range of a prefix is bounded by
  // the sums of its factors' ranges.
  std::pair<int, int> prefix_range(const std::vector<NodeId>& f, std::size_t len, int i) const {
    if (i == 0) {
      int lo = 0, hi = 0;
      for (std::size_t l = 0; l < len; ++l) {
        const auto [a, b] = p_.value.at(f[l]).kappa_range(0);
        if (a < 0) return {-1, -1};
        lo += a, hi += b;
      }
      return {lo, hi};
    }
    // i = 1: one factor contributes its ε^1 part, the others their ε^0 part.
    int lo = 1 << 20, hi = -1;
    for (std::size_t s = 0; s < len; ++s) {
      int l = 0, h = 0;
      bool ok = true;
      for (std::size_t t = 0; t < len && ok; ++t) {
        const auto [a, b] = p_.value.at(f[t]).kappa_range(t == s ? 1 : 0);
        if (a < 0) ok = false;
        l += a, h += b;
      }
      if (ok) lo = std::min(lo, l), hi = std::max(hi, h);
    }
    return hi < 0 ? std::pair{-1, -1} : std::pair{lo, hi};
  }

  GiNaC::ex product(const std::vector<NodeId>& f, std::size_t len, int i, int j) {
    if (len == 1) return (*this)(f[0], i, j);
    const auto [lo, hi] = prefix_range(f, len, i);
    if (lo < 0 || j < lo || j > hi) return 0;
    // Prefix products are memoised by (last node, length, i, j) within this
    // factor list: key on the list's address is unsafe, so key on content.
    std::string key = fmt::format("{}:{}:{}:", len, i, j);
    for (std::size_t l = 0; l < len; ++l) key += fmt::format("{},", f[l]);
    if (auto it = prefix_memo_.find(key); it != prefix_memo_.end()) return it->second;
    GiNaC::ex r = 0;
    const NodeId last = f[len - 1];
    for (int il = 0; il <= i; ++il) {  // ε-power taken by the last factor
      const auto [llo, lhi] = p_.value.at(last).kappa_range(il);
      if (llo < 0) continue;
      for (int q = llo; q <= std::min(lhi, j); ++q) {
        const GiNaC::ex a = (*this)(last, il, q);
        if (a.is_zero()) continue;
        const GiNaC::ex b = product(f, len - 1, i - il, j - q);
        if (!b.is_zero()) r += a * b;
      }
    }
    r = r.expand();
    prefix_memo_.emplace(std::move(key), r);
    return r;
  }

  const Dag& g_;
  const Probe& p_;
  std::map<std::uint32_t, GiNaC::symbol> sym_;
  std::unordered_map<std::uint64_t, GiNaC::ex> memo_;
  std::unordered_map<std::string, GiNaC::ex> prefix_memo_;
};

// ν_{1,J} as sorted monomials (slot order of the variables, then exponents).
std::vector<Monomial> monomials(const GiNaC::ex& e, const Layout& L) {
  std::map<std::string, std::size_t> slot;
  for (std::size_t v = 0; v < L.in.size(); ++v) slot[L.in[v]] = v;
  std::vector<Monomial> out;
  const GiNaC::ex ex = e.expand();
  auto add_term = [&](const GiNaC::ex& t) {
    Monomial m;
    GiNaC::numeric c = 1;
    auto factor = [&](const GiNaC::ex& f) {
      if (GiNaC::is_a<GiNaC::numeric>(f)) c *= GiNaC::ex_to<GiNaC::numeric>(f);
      else if (GiNaC::is_a<GiNaC::symbol>(f)) m.powers.push_back({GiNaC::ex_to<GiNaC::symbol>(f).get_name(), 1});
      else if (GiNaC::is_a<GiNaC::power>(f))
        m.powers.push_back({GiNaC::ex_to<GiNaC::symbol>(f.op(0)).get_name(), GiNaC::ex_to<GiNaC::numeric>(f.op(1)).to_int()});
      else throw std::logic_error("sensitivity: unexpected factor in nu");
    };
    if (GiNaC::is_a<GiNaC::mul>(t))
      for (std::size_t i = 0; i < t.nops(); ++i) factor(t.op(i));
    else factor(t);
    m.coeff = c.to_double();
    std::sort(m.powers.begin(), m.powers.end(),
              [&](const auto& a, const auto& b) { return slot.at(a.first) < slot.at(b.first); });
    out.push_back(std::move(m));
  };
  if (ex.is_zero()) return out;
  if (GiNaC::is_a<GiNaC::add>(ex))
    for (std::size_t i = 0; i < ex.nops(); ++i) add_term(ex.op(i));
  else add_term(ex);
  // Deterministic order: by total degree, then by the exponent vector in slot order.
  auto vec = [&](const Monomial& m) {
    std::vector<int> v(L.in.size(), 0);
    for (const auto& [s, e] : m.powers) v[slot.at(s)] = e;
    return v;
  };
  std::sort(out.begin(), out.end(), [&](const Monomial& a, const Monomial& b) {
    int da = 0, db = 0;
    for (const auto& p : a.powers) da += p.second;
    for (const auto& p : b.powers) db += p.second;
    if (da != db) return da < db;
    return vec(a) > vec(b);
  });
  return out;
}

// (5.21) style: the largest power of ρ̂ common to all terms factored out,
// coefficients with three significant digits, y − y_r not regrouped.
std::string leading_text(const std::vector<Monomial>& ms) {
  if (ms.empty()) return "0";
  int common = 1 << 20;
  for (const auto& m : ms) {
    int e = 0;
    for (const auto& [s, k] : m.powers)
      if (s == "rho_hat") e = k;
    common = std::min(common, e);
  }
  std::string body;
  for (const auto& m : ms) {
    std::string t = fmt::format("{:.3g}", std::fabs(m.coeff));
    for (const auto& [s, k] : m.powers) {
      const int e = s == "rho_hat" ? k - common : k;
      if (e == 0) continue;
      t += " " + s + (e > 1 ? fmt::format("^{}", e) : "");
    }
    body += (body.empty() ? (m.coeff < 0 ? "-" : "") : (m.coeff < 0 ? " - " : " + ")) + t;
  }
  if (common == 0) return body;
  return fmt::format("rho_hat^{} ({})", common, body);
}

std::unique_ptr<Design> design_for(const Spec& spec) {
  if (spec.design != DesignKind::Ideal) throw SpecError("--sensitivity: only the ideal design is supported");
  return derive(spec);
}

}  // namespace

std::vector<std::string> sensitivity_inputs(const Spec& spec) { return inputs_of(Layout(spec)); }

Sensitivity analyze_sensitivity(const Spec& spec, const std::string& input, const SensitivityOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (static_cast<int>(opt.k.size()) != spec.n)
    throw SpecError(fmt::format("--k: expected {} filter gains", spec.n));
  auto d = design_for(spec);
  const std::uint32_t x = input_var(d->layout, input);
  const NodeId root = substitute(*d, x, opt.k, opt.sgn_b);
  const Probe p = probe(*d->dag, root, 0x5eed);

  Sensitivity s;
  s.input = input;
  s.k = opt.k;
  s.sgn_b = opt.sgn_b;
  const BiPolyP& u = p.value.at(root);
  s.I = u.eps_degree();
  for (int i = 1; i <= s.I; ++i) {
    const auto r = u.kappa_range(i);
    s.j_range.push_back(r);
    s.J = std::max(s.J, r.second);
  }
  if (s.I >= 1 && opt.leading) {
    Coefficients C(*d->dag, p, d->layout);
    const GiNaC::ex nu = -C(root, 1, s.J);  // (5.20) is u − ũ: ν_{1,J} = −[ε κ^J] u(x + ε)
    s.leading = monomials(nu, d->layout);
    s.has_leading = true;
    s.leading_text = leading_text(s.leading);
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

namespace {

nlohmann::ordered_json to_json(const Sensitivity& s) {
  nlohmann::ordered_json j;
  j["input"] = s.input;
  nlohmann::ordered_json k = nlohmann::ordered_json::array();
  for (const cln::cl_RA& v : s.k) k.push_back(cln::double_approx(v));
  j["k"] = k;
  j["sgn_b"] = s.sgn_b;
  j["degrees"] = {{"eps", s.I}, {"kappa", s.J}};
  nlohmann::ordered_json ranges = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.j_range.size(); ++i)
    ranges.push_back({{"i", i + 1}, {"j_min", s.j_range[i].first}, {"j_max", s.j_range[i].second}});
  j["j_range"] = ranges;
  nlohmann::ordered_json terms = nlohmann::ordered_json::array();
  for (const auto& m : s.leading) {
    nlohmann::ordered_json pw = nlohmann::ordered_json::object();
    for (const auto& [name, e] : m.powers) pw[name] = e;
    terms.push_back({{"coeff", m.coeff}, {"powers", pw}});
  }
  if (s.has_leading) {
    j["leading"] = {{"i", 1}, {"j", s.J}, {"terms", terms}};
    j["leading_text"] = s.leading_text;
  } else {
    j["leading"] = nullptr;
    j["leading_text"] = nullptr;
  }
  return j;
}

// An exact decimal when the denominator is 2^a 5^b, else p/q.
std::string rational_text(const cln::cl_RA& r) {
  const cln::cl_I num = cln::numerator(r), den = cln::denominator(r);
  const auto str = [](const cln::cl_I& v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  if (den == 1) return str(num);
  cln::cl_I d = den;
  int twos = 0, fives = 0;
  while (cln::mod(d, 2) == 0) d = cln::exquo(d, 2), ++twos;
  while (cln::mod(d, 5) == 0) d = cln::exquo(d, 5), ++fives;
  if (d != 1) return str(num) + "/" + str(den);
  const int digits = std::max(twos, fives);
  cln::cl_I scale = 1;
  for (int i = 0; i < digits; ++i) scale = scale * 10;
  const cln::cl_I scaled = cln::exquo(num * scale, den);
  std::string t = str(cln::abs(scaled));
  if (static_cast<int>(t.size()) <= digits) t.insert(0, static_cast<std::size_t>(digits + 1) - t.size(), '0');
  t.insert(t.size() - static_cast<std::size_t>(digits), ".");
  return (cln::minusp(scaled) ? "-" : "") + t;
}

}  // namespace

std::string sensitivity_json(const Sensitivity& s) { return to_json(s).dump(); }

std::string sensitivity_json(const std::vector<Sensitivity>& all) {
  nlohmann::ordered_json v = nlohmann::ordered_json::array();
  for (const Sensitivity& s : all) v.push_back(to_json(s));
  nlohmann::ordered_json j;
  j["inputs"] = v;
  return j.dump();
}

std::string k_argument(const std::vector<cln::cl_RA>& k) {
  std::string t;
  for (std::size_t i = 0; i < k.size(); ++i) t += (i ? "," : "") + rational_text(k[i]);
  return t;
}

namespace {

// The ν code's workspace: each node's truncated size (degrees E ≤ I in ε,
// K ≤ J in κ) and its offset in w; scratch is the largest node.
struct Cell {
  std::size_t off;
  int E, K;
};
struct Workspace {
  std::unordered_map<NodeId, Cell> at;
  std::size_t words = 0, scratch = 1;
};

Workspace workspace(const Probe& p, int I, int J) {
  Workspace ws;
  for (NodeId id : p.order) {
    const BiPolyP& v = p.value.at(id);
    const int E = std::max(0, std::min(v.eps_degree(), I)), K = std::max(0, std::min(v.kappa_degree(), J));
    ws.at[id] = {ws.words, E, K};
    ws.words += static_cast<std::size_t>((E + 1) * (K + 1));
    ws.scratch = std::max(ws.scratch, static_cast<std::size_t>((E + 1) * (K + 1)));
  }
  return ws;
}

// The statements that compute each node of u(x + ε) in truncated bivariate
// arithmetic (scalar nodes as plain expressions), in topological order.
class NuBody {
 public:
  NuBody(const Dag& g, const Layout& L, const Workspace& ws, const std::map<std::uint32_t, std::size_t>& par_slot)
      : g_(g), L_(L), ws_(ws), par_slot_(par_slot) {}

  std::string operator()(const std::vector<NodeId>& order) const {
    std::string body;
    for (NodeId id : order) body += node(id);
    return body;
  }

 private:
  std::string ref(NodeId id) const { return fmt::format("w + {}", ws_.at.at(id).off); }
  std::string dims(NodeId id) const { return fmt::format("{}, {}", ws_.at.at(id).E, ws_.at.at(id).K); }
  bool scalar(NodeId id) const { return ws_.at.at(id).E == 0 && ws_.at.at(id).K == 0; }
  std::string lit(const Rational& r) const { return literal(r, style_); }

  std::string node(NodeId id) const {
    const Node& n = g_.node(id);
    const Cell& S = ws_.at.at(id);
    const std::string W = fmt::format("w[{}]", S.off);
    switch (n.kind) {
      case Kind::Func: throw std::logic_error("sensitivity: the linear design has no elementary functions");
      case Kind::Const: return fmt::format("  {} = {};\n", W, lit(n.coef));
      case Kind::Var:
        if (n.var == kEps || n.var == kKappa)  // ε: [0, 1]ᵀ; κ: [0, 1]
          return fmt::format("  {} = 0.0;\n  w[{}] = 1.0;\n", W, S.off + 1);
        if (L_.is_input(n.var)) return fmt::format("  {} = in[{}];  // {}\n", W, L_.slot(n.var), L_.name(n.var));
        return fmt::format("  {} = par[{}];  // {}\n", W, par_slot_.at(n.var), L_.name(n.var));
      case Kind::Add: return sum(id, n, W);
      case Kind::Mul: return product(id, n, W);
    }
    throw std::logic_error("unknown node kind");
  }

  std::string sum(NodeId id, const Node& n, const std::string& W) const {
    bool all_scalar = scalar(id);
    for (const auto& [t, a] : n.terms) all_scalar = all_scalar && scalar(t);
    if (all_scalar) {
      std::string e = n.coef == 0 ? "" : lit(n.coef);
      for (const auto& [t, a] : n.terms) {
        const std::string v = fmt::format("w[{}]", ws_.at.at(t).off);
        const Rational mag = a < 0 ? Rational(-a) : a;
        const std::string term = mag == 1 ? v : lit(mag) + " * " + v;
        e += e.empty() ? (a < 0 ? "-" : "") + term : (a < 0 ? " - " : " + ") + term;
      }
      return fmt::format("  {} = {};\n", W, e);
    }
    std::string s = fmt::format("  detail::zero({}, {});\n  {} += {};\n", ref(id), dims(id), W, lit(n.coef));
    for (const auto& [t, a] : n.terms)
      s += fmt::format("  detail::axpy({}, {}, {}, {}, {});\n", ref(id), dims(id), ref(t), dims(t), lit(a));
    return s;
  }

  std::string product(NodeId id, const Node& n, const std::string& W) const {
    std::vector<NodeId> f;
    for (const auto& [b, e] : n.factors)
      for (int k = 0; k < e; ++k) f.push_back(b);
    bool all_scalar = scalar(id);
    for (NodeId b : f) all_scalar = all_scalar && scalar(b);
    if (all_scalar) {
      std::string e = n.coef == 1 ? "" : n.coef == -1 ? "-" : lit(n.coef) + " * ";
      for (std::size_t l = 0; l < f.size(); ++l) e += fmt::format("{}w[{}]", l ? " * " : "", ws_.at.at(f[l]).off);
      return fmt::format("  {} = {};\n", W, e);
    }
    // w[id] = coef · f_0, then w[id] = w[id] · f_l through the scratch s.
    std::string s = fmt::format("  detail::zero({}, {});\n  detail::axpy({}, {}, {}, {}, {});\n", ref(id), dims(id),
                                ref(id), dims(id), ref(f[0]), dims(f[0]), lit(n.coef));
    for (std::size_t l = 1; l < f.size(); ++l)
      s += fmt::format("  detail::mul(s, {}, {}, {}, {}, {});\n  detail::zero({}, {});\n"
                       "  detail::axpy({}, {}, s, {}, 1.0);\n",
                       dims(id), ref(id), dims(id), ref(f[l]), dims(f[l]), ref(id), dims(id), ref(id), dims(id),
                       dims(id));
    return s;
  }

  const Dag& g_;
  const Layout& L_;
  const Workspace& ws_;
  const std::map<std::uint32_t, std::size_t>& par_slot_;
  const ScalarStyle style_ = ScalarStyle::cpp_double();
};

// (5.20) is u − ũ: ν_ij = −[ε^i κ^j] u(x + ε), out[(i−1)(J+1) + j].
std::string nu_outs(const Cell& R, int I, int J, std::vector<std::string>& out_names) {
  std::string outs;
  for (int i = 1; i <= I; ++i)
    for (int j = 0; j <= J; ++j) {
      out_names.push_back(fmt::format("nu[{}][{}]", i, j));
      const std::size_t o = static_cast<std::size_t>((i - 1) * (J + 1) + j);
      if (i <= R.E && j <= R.K)
        outs += fmt::format("  out[{}] = -w[{}];\n", o, R.off + static_cast<std::size_t>(i * (R.K + 1) + j));
      else
        outs += fmt::format("  out[{}] = 0.0;\n", o);
    }
  return outs;
}

std::string join_quoted(const std::vector<std::string>& xs) {
  std::string r;
  for (std::size_t i = 0; i < xs.size(); ++i) r += (i ? ", \"" : "\"") + xs[i] + "\"";
  return r;
}

}  // namespace

SensitivityCode sensitivity_code(const Spec& spec, const std::string& input, const std::string& name,
                                 const std::string& k_text) {
  auto d = design_for(spec);
  const Layout& L = d->layout;
  const Dag& g = *d->dag;
  const std::uint32_t x = input_var(L, input);
  const NodeId root = substitute(*d, x, {}, 0);  // k and sgn_b stay parameters
  const Probe p = probe(g, root, 0x5eed);
  const BiPolyP& u = p.value.at(root);
  SensitivityCode c;
  c.name = name.empty() ? spec.name + "_sens_" + local_name(input) : name;
  c.I = u.eps_degree();
  for (int i = 1; i <= c.I; ++i) c.J = std::max(c.J, u.kappa_range(i).second);

  // Parameters of the ν code: k[1..n], sgn_b.
  std::vector<std::string> par;
  std::map<std::uint32_t, std::size_t> par_slot;
  for (int i = 1; i <= L.n; ++i) par_slot[L.k(i)] = par.size(), par.push_back(fmt::format("k[{}]", i));
  par_slot[L.sgn_b()] = par.size(), par.push_back("sgn_b");

  const Workspace ws = workspace(p, c.I, c.J);
  const std::string body = NuBody(g, L, ws, par_slot)(p.order);
  std::vector<std::string> out_names;
  const std::string outs = nu_outs(ws.at.at(root), c.I, c.J, out_names);

  const std::string guard = include_guard(c.name, "_HPP");
  std::string known;
  for (const auto& [i, text] : spec.known_text) known += (known.empty() ? "" : ", ") + spec.theta_name(i) + "=" + text;
  const std::map<std::string, std::string> v = {
      {"name", c.name},
      {"input", input},
      {"version", TFGEN_VERSION},
      {"controller", spec.name},
      {"n", std::to_string(L.n)},
      {"m", std::to_string(L.m)},
      {"rho", std::to_string(L.rho)},
      {"q", std::to_string(L.q)},
      {"known", known.empty() ? "none" : known},
      {"command", canonical_command(spec) + " --sensitivity " + input + (k_text.empty() ? "" : " --k " + k_text)},
      {"guard", guard},
      {"I", std::to_string(c.I)},
      {"J", std::to_string(c.J)},
      {"n_in", std::to_string(L.in.size())},
      {"n_par", std::to_string(par.size())},
      {"n_out", std::to_string(out_names.size())},
      {"in_names", join_quoted(L.in)},
      {"par_names", join_quoted(par)},
      {"out_names", join_quoted(out_names)},
      {"nodes", std::to_string(p.order.size())},
      {"words", std::to_string(ws.words)},
      {"scratch", std::to_string(ws.scratch)},
      {"body", body},
      {"outs", outs}};
  c.header = render(template_text("sensitivity.hpp.in"), v);
  return c;
}

}  // namespace tfgen

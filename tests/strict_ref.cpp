// strict_ref: an independent derivation of the strict-feedback design of
// spec section 2 in GiNaC (no emission core, no DAG), printed as a header of
// the issue-15 slot contract; for the runtime's tests only.
//
//   strict_ref PROBLEM.json OUTDIR [--ce [--gradient]] [--name NAME]
//
// writes OUTDIR/NAME.hpp and NAME.json (the controller) and NAME_plant.hpp
// (the true plant of spec section 1). --ce: the certainty-equivalence
// controller of the textbook comparison (KKK95 Section 4.2's motivation):
// the same z_i, w_i, τ_i and θ̂̇ = Γ τ_n, but α_i without the tuning terms
// (∂α_{i−1}/∂θ̂) Γ τ_i and Σ_k (∂α_{k−1}/∂θ̂) Γ w_i z_k, as if θ̂ were θ.
// --gradient: with the gradient update of the first step, θ̂̇ = Γ w_1 z_1 = Γ τ_1.
#include <ginac/ginac.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using GiNaC::ex;
using GiNaC::symbol;
using Vec = std::vector<ex>;

std::string slot(const std::string& base, int i) { return base + "[" + std::to_string(i) + "]"; }

struct Design {
  int n = 0, p = 0;
  bool damping = false, ce = false, gradient = false;
  std::vector<symbol> x, yr, th, c, kappa, theta;  // theta: the plant's true θ
  std::vector<std::vector<symbol>> G;
  Vec f, beta_v;  // beta_v: {β}
  std::vector<Vec> phi;
};

ex dot(const Vec& a, const Vec& b) {
  ex s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
  return s;
}

// (∂α/∂θ̂) Γ v
ex dtheta_gamma(const Design& d, const ex& alpha, const Vec& v) {
  ex s = 0;
  for (int j = 0; j < d.p; ++j)
    for (int k = 0; k < d.p; ++k) s += alpha.diff(d.th[j]) * d.G[j][k] * v[k];
  return s;
}

// Spec section 2: u, θ̂̇ and z_1 … z_n.
Vec design(const Design& d) {
  ex alpha = 0, z_prev = 0;
  Vec tau(d.p, ex(0)), tau1, z;
  std::vector<Vec> w;
  std::vector<ex> alphas{ex(0)};
  for (int i = 0; i < d.n; ++i) {
    const ex zi = d.x[i] - d.yr[i] - alpha;
    Vec wi = d.phi[i];
    for (int k = 0; k < i; ++k)
      for (int j = 0; j < d.p; ++j) wi[j] -= alpha.diff(d.x[k]) * d.phi[k][j];
    for (int j = 0; j < d.p; ++j) tau[j] += wi[j] * zi;
    if (i == 0) tau1 = tau;
    ex ci = d.c[i];
    if (d.damping) ci += d.kappa[i] * dot(wi, wi);
    ex a = -z_prev - ci * zi - d.f[i] - dot(wi, Vec(d.th.begin(), d.th.end()));
    for (int k = 0; k < i; ++k)
      a += alpha.diff(d.x[k]) * (d.x[k + 1] + d.f[k]) + alpha.diff(d.yr[k]) * d.yr[k + 1];
    if (!d.ce) {
      a += dtheta_gamma(d, alpha, tau);
      for (int k = 1; k < i; ++k) {  // spec: k = 2 … i−1, 1-based; α_{k−1} is alphas[k]
        Vec wz(d.p);
        for (int j = 0; j < d.p; ++j) wz[j] = wi[j] * z[static_cast<std::size_t>(k)];
        a += dtheta_gamma(d, alphas[static_cast<std::size_t>(k)], wz);
      }
    }
    z.push_back(zi), w.push_back(wi);
    alphas.push_back(a);
    alpha = a, z_prev = zi;
  }
  Vec out{(alpha + d.yr[d.n]) / d.beta_v[0]};
  for (int j = 0; j < d.p; ++j) {
    ex s = 0;
    for (int k = 0; k < d.p; ++k) s += d.G[j][k] * (d.gradient ? tau1[k] : tau[k]);
    out.push_back(s);
  }
  out.insert(out.end(), z.begin(), z.end());
  return out;
}

std::string quoted(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", \"" : "\"") + v[k] + "\"";
  return s;
}

std::string header(const std::string& name, const std::vector<std::string>& in, const std::vector<std::string>& par,
                   const std::vector<std::string>& out, const Vec& values) {
  std::ostringstream h;
  h << "// " << name << ".hpp: written by tests/strict_ref (GiNaC, no CSE), for the runtime's tests.\n"
    << "#pragma once\n#include <cmath>\nnamespace " << name << " {\n"
    << "constexpr int N_IN = " << in.size() << ", N_PAR = " << par.size() << ", N_OUT = " << out.size() << ";\n"
    << "constexpr const char* IN_NAMES[N_IN] = {" << quoted(in) << "};\n"
    << "constexpr const char* PAR_NAMES[N_PAR] = {" << quoted(par) << "};\n"
    << "constexpr const char* OUT_NAMES[N_OUT] = {" << quoted(out) << "};\n"
    << "inline void eval(const double* in, const double* par, double* out) noexcept {\n"
    << "  using std::pow; using std::sin; using std::cos; using std::exp; using std::log; using std::tanh; using std::sqrt;\n";
  for (std::size_t k = 0; k < values.size(); ++k) {
    h << "  out[" << k << "] = ";
    values[k].print(GiNaC::print_csrc_double(h));
    h << ";\n";
  }
  h << "}\n}  // namespace " << name << "\n";
  return h.str();
}

// The symbols of one side: "in[k]" or "par[k]" as GiNaC names, so they print as slots.
std::vector<symbol> slots(const std::string& arr, int first, int count) {
  std::vector<symbol> s;
  for (int k = 0; k < count; ++k) s.emplace_back(arr + "[" + std::to_string(first + k) + "]");
  return s;
}

ex parse(const std::string& text, const GiNaC::symtab& table) {
  GiNaC::parser reader(table, true);
  return reader(text);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: strict_ref PROBLEM.json OUTDIR [--ce] [--name NAME]\n";
    return 2;
  }
  const nlohmann::json pb = nlohmann::json::parse(std::ifstream(argv[1]));
  const std::string dir = argv[2];
  Design d;
  std::string name = pb.at("name");
  for (int a = 3; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--ce") d.ce = true;
    else if (s == "--gradient") d.gradient = true;
    else if (s == "--name" && a + 1 < argc) name = argv[++a];
    else return std::cerr << "strict_ref: unknown option " << s << "\n", 2;
  }
  const auto states = pb.at("states").get<std::vector<std::string>>();
  const auto thetas = pb.at("theta").get<std::vector<std::string>>();
  d.n = static_cast<int>(states.size()), d.p = static_cast<int>(thetas.size());
  d.damping = pb.value("damping", false);
  // Controller slots: in x, yr, theta_hat; par c, kappa, Gamma.
  d.x = slots("in", 0, d.n), d.yr = slots("in", d.n, d.n + 1), d.th = slots("in", 2 * d.n + 1, d.p);
  d.c = slots("par", 0, d.n);
  if (d.damping) d.kappa = slots("par", d.n, d.n);
  const int g0 = d.damping ? 2 * d.n : d.n;
  for (int j = 0; j < d.p; ++j) d.G.push_back(slots("par", g0 + j * d.p, d.p));
  // The problem's expressions over the states (the plant's true θ only in the plant).
  GiNaC::symtab table;
  for (int i = 0; i < d.n; ++i) table[states[static_cast<std::size_t>(i)]] = d.x[static_cast<std::size_t>(i)];
  auto expr = [&](const nlohmann::json& j) { return parse(j.get<std::string>(), table); };
  for (int i = 0; i < d.n; ++i) {
    d.f.push_back(pb.contains("f") ? expr(pb["f"][static_cast<std::size_t>(i)]) : ex(0));
    Vec row;
    for (int j = 0; j < d.p; ++j) row.push_back(expr(pb.at("phi")[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]));
    d.phi.push_back(row);
  }
  d.beta_v = {pb.contains("beta") ? expr(pb["beta"]) : ex(1)};

  std::vector<std::string> in, par, out{"u"};
  for (int i = 1; i <= d.n; ++i) in.push_back(slot("x", i));
  for (int i = 0; i <= d.n; ++i) in.push_back(slot("yr", i));
  for (int j = 1; j <= d.p; ++j) in.push_back(slot("theta_hat", j));
  for (int i = 1; i <= d.n; ++i) par.push_back(slot("c", i));
  if (d.damping)
    for (int i = 1; i <= d.n; ++i) par.push_back(slot("kappa", i));
  for (int j = 1; j <= d.p; ++j)
    for (int k = 1; k <= d.p; ++k) par.push_back("Gamma[" + std::to_string(j) + "][" + std::to_string(k) + "]");
  for (int j = 1; j <= d.p; ++j) out.push_back(slot("theta_hat_dot", j));
  for (int i = 1; i <= d.n; ++i) out.push_back(slot("z", i));
  std::ofstream(dir + "/" + name + ".hpp") << header(name, in, par, out, design(d));
  nlohmann::ordered_json m;
  m["design"] = "strict-feedback", m["name"] = name, m["n"] = d.n, m["p"] = d.p, m["states"] = states;
  m["theta"] = thetas, m["problem"] = pb, m["damping"] = d.damping, m["in"] = in, m["par"] = par, m["out"] = out;
  m["law"] = d.ce ? (d.gradient ? "certainty-equivalence, gradient update" : "certainty-equivalence") : "tuning-functions";
  std::ofstream(dir + "/" + name + ".json") << m.dump(2) << "\n";

  // The plant (spec section 1): in x, u; par θ; out ẋ.
  const auto px = slots("in", 0, d.n);
  const symbol pu("in[" + std::to_string(d.n) + "]");
  const auto pth = slots("par", 0, d.p);
  GiNaC::exmap to_plant;
  for (int i = 0; i < d.n; ++i) to_plant[d.x[static_cast<std::size_t>(i)]] = px[static_cast<std::size_t>(i)];
  Vec xdot;
  for (int i = 0; i < d.n; ++i) {
    ex r = (i + 1 < d.n ? ex(px[static_cast<std::size_t>(i + 1)]) : d.beta_v[0].subs(to_plant) * pu) + d.f[static_cast<std::size_t>(i)].subs(to_plant);
    for (int j = 0; j < d.p; ++j) r += d.phi[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].subs(to_plant) * pth[static_cast<std::size_t>(j)];
    xdot.push_back(r);
  }
  std::vector<std::string> pin, ppar, pout;
  for (int i = 1; i <= d.n; ++i) pin.push_back(slot("x", i)), pout.push_back(slot("x_dot", i));
  pin.push_back("u");
  for (int j = 1; j <= d.p; ++j) ppar.push_back(slot("theta", j));
  std::ofstream(dir + "/" + name + "_plant.hpp") << header(name + "_plant", pin, ppar, pout, xdot);
  return 0;
}

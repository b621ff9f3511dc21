#include "tf/design.hpp"

#include <cln/real.h>

#include <functional>
#include <sstream>
#include <stdexcept>

namespace tfgen {
namespace {

// Σ of a list of expressions as one DAG node (avoids O(k²) partial sums).
Ex sum_of(Dag* g, const Vec& xs) {
  std::vector<std::pair<NodeId, Rational>> terms;
  terms.reserve(xs.size());
  for (const auto& x : xs) terms.emplace_back(x.id(), 1);
  return {g, g->sum(terms)};
}

Ex dot(Dag* g, const Vec& a, const Vec& b) {
  Vec prods;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!a[i].is_zero() && !b[i].is_zero()) prods.push_back(a[i] * b[i]);
  return sum_of(g, prods);
}

// The smoothstep S_r(t) = t^{r+1} Σ_{j=0}^{r} C(r+j, j) C(2r+1, r−j) (−t)^j
// (C^r on [0, 1], 0 and 1 at the ends): coefficients of t^0..t^{2r+1}.
// r = 1 is the seed's cubic 3t² − 2t³ with t = s/M − 1.
std::vector<Rational> smoothstep(int r) {
  std::vector<Rational> c(2 * r + 2, 0);
  auto binom = [](int a, int b) {
    Rational x = 1;
    for (int i = 1; i <= b; ++i) x = x * (a - b + i) / i;
    return x;
  };
  for (int j = 0; j <= r; ++j) c[r + 1 + j] = binom(r + j, j) * binom(2 * r + 1, r - j) * (j % 2 ? -1 : 1);
  return c;
}

std::string rational_literal(const Rational& r) {
  std::ostringstream os;
  os << cln::double_approx(r);
  std::string s = os.str();
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// Declares the function variables of the robust design in the DAG and the
// Layout, and writes the code that computes them (Design::aux_code):
//   aux 0..ρ       σ_θ^{(k)}(‖θ̂‖),   aux ρ+1   1/‖θ̂‖ (0 at θ̂ = 0),
//   aux ρ+2..2ρ+2  σ_ρ^{(k)}(|ρ̂|),   aux 2ρ+3  sgn ρ̂.
// σ(s) = 0 for s ≤ M, σ_s for s ≥ 2M, σ_s S_r(s/M − 1) in between.
void setup_sigma(Design& d, std::uint32_t& top_theta, std::uint32_t& top_rho) {
  Layout& L = d.layout;
  Dag* g = d.dag.get();
  const int rho = L.rho, q = L.q;
  for (int k = 0; k <= rho; ++k) L.aux.push_back("sigma_theta_d" + std::to_string(k));
  L.aux.push_back("inv_norm_theta_hat");
  for (int k = 0; k <= rho; ++k) L.aux.push_back("sigma_rho_d" + std::to_string(k));
  L.aux.push_back("sgn_rho_hat");
  if (L.aux_var(L.aux.size() - 1) >= 62) throw std::logic_error("too many variables for the robust design");
  std::uint64_t theta_bits = 0;
  for (int j = 1; j <= q; ++j) theta_bits |= std::uint64_t{1} << L.theta_hat(j);
  const std::uint64_t rho_bit = std::uint64_t{1} << L.rho_hat();
  const auto sth = [&](int k) { return L.aux_var(static_cast<std::size_t>(k)); };
  const std::uint32_t inv_s = L.aux_var(static_cast<std::size_t>(rho + 1));
  const auto srh = [&](int k) { return L.aux_var(static_cast<std::size_t>(rho + 2 + k)); };
  const std::uint32_t sgn = L.aux_var(static_cast<std::size_t>(2 * rho + 3));
  for (int k = 0; k <= rho; ++k) {
    g->make_function_var(sth(k), theta_bits);
    g->make_function_var(srh(k), rho_bit);
  }
  g->make_function_var(inv_s, theta_bits);
  g->make_function_var(sgn, 0);
  for (int k = 0; k < rho; ++k)
    for (int j = 1; j <= q; ++j)
      g->set_partial(sth(k), L.theta_hat(j), g->product({{g->var(sth(k + 1)), 1}, {g->var(L.theta_hat(j)), 1}, {g->var(inv_s), 1}}));
  for (int j = 1; j <= q; ++j)
    g->set_partial(inv_s, L.theta_hat(j), g->product({{g->var(L.theta_hat(j)), 1}, {g->var(inv_s), 3}}, -1));
  for (int k = 0; k < rho; ++k)
    g->set_partial(srh(k), L.rho_hat(), g->product({{g->var(srh(k + 1)), 1}, {g->var(sgn), 1}}));
  top_theta = sth(rho);
  top_rho = srh(rho);

  // The code: S_r and its derivatives by Horner in t.
  const std::vector<Rational> S = smoothstep(d.sigma_smoothness);
  auto derivative_poly = [](std::vector<Rational> c, int k) {
    for (int step = 0; step < k; ++step) {
      std::vector<Rational> dc(c.size() > 1 ? c.size() - 1 : 1, 0);
      for (std::size_t i = 1; i < c.size(); ++i) dc[i - 1] = c[i] * static_cast<int>(i);
      c = dc;
    }
    return c;
  };
  auto horner = [&](const std::vector<Rational>& c) {
    std::string e = rational_literal(c.back());
    for (std::size_t i = c.size() - 1; i-- > 0;) e = "(" + e + ") * t + " + rational_literal(c[i]);
    return e;
  };
  // C++ (`c` false) or C99 (`c` true): C has no [[maybe_unused]], so the
  // variables a body may not read are marked used by (void) casts instead.
  auto block = [&](bool c, const std::string& what, const std::string& s_expr, const std::string& M,
                   const std::string& ss, const std::function<std::string(int)>& name) {
    std::string b = "  // " + what + ": σ = 0 for s <= M, σ_s for s >= 2M, σ_s S(s/M − 1) in between, S = smoothstep of degree " +
                    std::to_string(2 * d.sigma_smoothness + 1) + " (C^" + std::to_string(d.sigma_smoothness) + ").\n";
    if (c) b = "  /* " + b.substr(5, b.size() - 6) + " */\n";
    for (int k = 0; k <= rho; ++k) b += std::string(c ? "  double " : "  [[maybe_unused]] double ") + name(k) + " = 0.0;\n";
    b += "  {\n    const double s = " + s_expr + ", m_sw = " + M + ", s_max = " + ss + ";\n";
    b += "    if (s >= 2.0 * m_sw) {\n      " + name(0) + " = s_max;\n    } else if (s > m_sw) {\n      const double t = s / m_sw - 1.0;\n";
    for (int k = 0; k <= rho; ++k) {
      const auto cs = derivative_poly(S, k);
      std::string scale = "s_max";
      for (int i = 0; i < k; ++i) scale += " / m_sw";
      b += "      " + name(k) + " = " + scale + " * (" + horner(cs) + ");\n";
    }
    b += "    }\n  }\n";
    if (c)
      for (int k = 0; k <= rho; ++k) b += "  (void)" + name(k) + ";\n";
    return b;
  };
  auto in_ref = [&](std::uint32_t v) { return "in[" + std::to_string(v) + "]"; };
  auto par_ref = [&](std::uint32_t v) { return "par[" + std::to_string(v - Layout::kParamBase) + "]"; };
  std::string norm2;
  for (int j = 1; j <= q; ++j) norm2 += (j > 1 ? " + " : "") + in_ref(L.theta_hat(j)) + " * " + in_ref(L.theta_hat(j));
  auto code = [&](bool c) {
    const std::string std_ = c ? "" : "std::", unused = c ? "" : "[[maybe_unused]] ";
    std::string text = block(c, "sigma_theta(||theta_hat||)", std_ + "sqrt(" + norm2 + ")", par_ref(L.M_theta()),
                             par_ref(L.sigma_s_theta()), [](int k) { return "sigma_theta_d" + std::to_string(k); });
    text += "  " + unused + "const double inv_norm_theta_hat = (" + norm2 + ") > 0.0 ? 1.0 / " + std_ + "sqrt(" + norm2 +
            ") : 0.0;\n";
    text += block(c, "sigma_rho(|rho_hat|)", std_ + "fabs(" + in_ref(L.rho_hat()) + ")", par_ref(L.M_rho()),
                  par_ref(L.sigma_s_rho()), [](int k) { return "sigma_rho_d" + std::to_string(k); });
    text += "  " + unused + "const double sgn_rho_hat = " + in_ref(L.rho_hat()) + " < 0.0 ? -1.0 : 1.0;\n";
    if (c) text += "  (void)inv_norm_theta_hat;\n  (void)sgn_rho_hat;\n";
    return text;
  };
  d.aux_code = code(false);
  d.aux_code_c = code(true);
}
// The recursion of spec sections 2-4, one member function per step or
// quantity. Node ids follow the order of construction and the output
// follows the node ids, so every quantity is built in the same order as the
// mathematics is written: inputs, K-filters, σ, step 1, steps 2..ρ, laws.
class Derivation {
 public:
  Derivation(Design& d, Fault fault)
      : d_(d), L_(d.layout), g_(d.dag.get()), fault_(fault), n_(L_.n), m_(L_.m), rho_(L_.rho), q_(L_.q),
        zero_{g_, g_->zero()} {
    inputs();
  }

  void run() {
    k_filters();
    if (L_.robust) sigma_modification();
    gamma_sigma_rho_rho_ = gamma_ * sigma_rho_ * rho_hat_;
    step_1();
    known_rates();
    dalpha_dtheta_.assign(rho_ + 1, Vec(q_, zero_));
    for (int i = 2; i <= rho_; ++i) step(i);
    control_and_update_laws();
    if (L_.robust) check_sigma_orders();
  }

 private:
  Ex V(std::uint32_t v) const { return d_.var(v); }
  Ex c(int i) const { return V(L_.c(i)); }
  Ex dd(int i) const { return V(L_.d(i)); }

  // The slots as expressions (spec section 7), in a fixed order.
  void inputs() {
    y_ = V(L_.y()), rho_hat_ = V(L_.rho_hat());
    for (int j = 0; j <= rho_; ++j) yr_.push_back(V(L_.yr(j)));
    for (int i = 1; i <= n_; ++i) {
      eta_.push_back(V(L_.eta(i)));
      lambda_.push_back(V(L_.lambda(i)));
      k_.push_back(V(L_.k(i)));
    }
    for (int i = 1; i <= q_; ++i) theta_hat_.push_back(V(L_.theta_hat(i)));
    Gamma_.assign(q_, Vec(q_, zero_));
    for (int i = 0; i < q_; ++i)
      for (int j = 0; j < q_; ++j) Gamma_[i][j] = V(L_.Gamma(i + 1, j + 1));
    gamma_ = V(L_.gamma()), sgn_b_ = V(L_.sgn_b());
  }

  Vec Gamma_times(const Vec& x) const {
    Vec r(q_, zero_);
    for (int i = 0; i < q_; ++i) r[i] = dot(g_, Gamma_[i], x);
    return r;
  }

  // Γ σ_θ θ̂ (spec section 4).
  Vec Gamma_sigma_theta() const {
    Vec r = Gamma_times(theta_hat_);
    for (auto& x : r) x = sigma_theta_ * x;
    return r;
  }

  // K-filters (Table 2.1): A0 x = (−k_i x_1 + x_{i+1})_i.
  Vec A0(const Vec& x) const {
    Vec r(n_, zero_);
    for (int i = 0; i < n_; ++i) r[i] = (i + 1 < n_ ? x[i + 1] : zero_) - k_[i] * x[0];
    return r;
  }

  // Spec section 2: v_j = A0^j λ, ω over the full θ = [b_m..b_0, a_{n-1}..a_0]
  // (2.36), ξ_2 = −(A0^n η)_2 with the known entries' terms folded in, and ω,
  // ω̄ restricted to the unknown entries.
  void k_filters() {
    std::vector<Vec> A0j_eta{eta_};  // A0^j η, j = 0..n
    for (int j = 1; j <= n_; ++j) A0j_eta.push_back(A0(A0j_eta.back()));
    v_ = {lambda_};  // v_j = A0^j λ, j = 0..m
    for (int j = 1; j <= m_; ++j) v_.push_back(A0(v_.back()));
    const auto row2 = [&](const Vec& x) { return n_ >= 2 ? x[1] : zero_; };  // n = 1: no row 2

    Vec omega_full;
    for (int i = 0; i <= m_; ++i) omega_full.push_back(row2(v_[m_ - i]));
    for (int l = 0; l < n_; ++l) {  // a_{n-1-l}: Ξ column −A0^{n-1-l} η
      Ex e = -row2(A0j_eta[n_ - 1 - l]);
      if (l == 0) e -= y_;
      omega_full.push_back(e);
    }
    Vec xi2_terms{-row2(A0j_eta[n_])};
    for (int i = 0; i < d_.spec.theta_size(); ++i) {
      if (auto it = d_.spec.known.find(i); it != d_.spec.known.end())
        xi2_terms.push_back(it->second * omega_full[i]);  // known drift ξ_2'
      else
        d_.unknown.push_back(i);
    }
    d_.xi2 = sum_of(g_, xi2_terms);
    for (int i : d_.unknown) d_.omega.push_back(omega_full[i]);
    d_.omega_bar = d_.omega;
    d_.omega_bar[0] = zero_;  // b_m is θ̂'s first entry
  }

  // Robust design (spec section 4): the switching σ's as function variables
  // σ^{(k)}(s) of s = ‖θ̂‖ (resp. |ρ̂|), with ∂σ_θ^{(k)}/∂θ̂_j = σ_θ^{(k+1)} θ̂_j/s
  // and ∂σ_ρ^{(k)}/∂ρ̂ = σ_ρ^{(k+1)} sgn ρ̂; C^{ρ−1} for ρ ≥ 3.
  void sigma_modification() {
    d_.sigma_smoothness = rho_ <= 2 ? 1 : rho_ - 1;
    setup_sigma(d_, sigma_top_theta_, sigma_top_rho_);
    sigma_theta_ = V(L_.aux_var(0));
    sigma_rho_ = V(L_.aux_var(static_cast<std::size_t>(rho_ + 2)));
    g0_ = V(L_.g0());
  }

  // Step 1: z_1 (2.41), ᾱ_1 (2.48), α_1 (2.46) (+ Υ_1), ρ̂̇ (2.54), τ_1 (2.55).
  void step_1() {
    d_.z.assign(rho_ + 1, zero_);
    d_.alpha.assign(rho_ + 1, zero_);
    d_.beta.assign(rho_ + 1, zero_);
    d_.w.assign(rho_ + 1, zero_);
    d_.tau.assign(rho_ + 1, Vec(q_, zero_));
    d_.z[1] = y_ - yr_[0];
    d_.alpha_bar1 = sum_of(g_, {-(c(1) + dd(1)) * d_.z[1], -d_.xi2, -dot(g_, d_.omega_bar, theta_hat_)});
    d_.alpha[1] = rho_hat_ * d_.alpha_bar1;
    d_.w[1] = Ex{g_, g_->constant(-1)};
    const Ex yr1_plus_abar = yr_[1] + d_.alpha_bar1;  // ẏ_r + ᾱ_1
    if (L_.robust) d_.alpha[1] += -(g0_ * sgn_b_ * yr1_plus_abar.pow(2) * d_.z[1]);  // Υ_1
    rho_hat_dot0_ = -(gamma_ * sgn_b_ * yr1_plus_abar * d_.z[1]);  // σ-free part of ρ̂̇
    d_.rho_hat_dot = L_.robust ? rho_hat_dot0_ - gamma_sigma_rho_rho_ : rho_hat_dot0_;
    const Vec& omega = d_.omega;
    for (int j = 0; j < q_; ++j) d_.tau[1][j] = omega[j] * d_.z[1];
    d_.tau[1][0] = rho_ == 1 ? zero_  // ρ = 1: b̂_m is neither used nor adapted (spec 3)
                             : (omega[0] - rho_hat_ * yr1_plus_abar) * d_.z[1];
  }

  // The rates β_i knows: η̇ = A0 η + e_n y and the estimate ξ_2 + ωᵀθ̂ of ẏ.
  void known_rates() {
    eta_dot_ = A0(eta_);
    eta_dot_[n_ - 1] += y_;
    y_dot_hat_ = d_.xi2 + dot(g_, d_.omega, theta_hat_);
  }

  // Step i = 2..ρ: ∂α_{i-1}/∂θ̂, w_i = ∂α_{i-1}/∂y, z_i, τ_i, β_i, α_i.
  void step(int i) {
    const Ex& a = d_.alpha[i - 1];
    for (int j = 0; j < q_; ++j) dalpha_dtheta_[i - 1][j] = a.diff(L_.theta_hat(j + 1));
    d_.w[i] = a.diff(L_.y());
    d_.z[i] = v_[m_][i - 1] - rho_hat_ * yr_[i - 1] - a;
    for (int j = 0; j < q_; ++j) d_.tau[i][j] = d_.tau[i - 1][j] - d_.w[i] * d_.omega[j] * d_.z[i];
    if (fault_ == Fault::DropTauTerm && i == 2) d_.tau[i] = d_.tau[i - 1];
    d_.beta[i] = beta(i);
    d_.alpha[i] = alpha(i);
  }

  // y_r^{(i-1)} + ∂α_{i-1}/∂ρ̂, the factor of ρ̂̇ in β_i and of γ σ_ρ ρ̂ in Υ_i.
  Ex yr_plus_dalpha_drho(int i) const { return yr_[i - 1] + d_.alpha[i - 1].diff(L_.rho_hat()); }

  // β_i (summary after (2.90)): every known-rate term of α̇_{i-1}, plus
  // k_i v_{m,1}; robust: only the σ-free part of ρ̂̇ (spec section 4).
  Ex beta(int i) const {
    const Ex& a = d_.alpha[i - 1];
    Vec bt{d_.w[i] * y_dot_hat_};
    for (int l = 1; l <= n_; ++l) {
      const Ex da = a.diff(L_.eta(l));
      if (!da.is_zero()) bt.push_back(da * eta_dot_[l - 1]);
    }
    for (int j = 0; j < rho_; ++j) {  // y_r^{(j)} → y_r^{(j+1)}
      const Ex da = a.diff(L_.yr(j));
      if (!da.is_zero()) bt.push_back(da * yr_[j + 1]);
    }
    if (!a.diff(L_.yr(rho_)).is_zero()) throw std::logic_error("alpha depends on yr[rho]");
    const Ex kv = k_[i - 1] * v_[m_][0];
    bt.push_back(fault_ == Fault::FlipBetaFilterTerm && i == 2 ? -kv : kv);
    for (int l = 1; l <= n_; ++l) {  // λ̇_l = −k_l λ_1 + λ_{l+1}
      const Ex da = a.diff(L_.lambda(l));
      if (da.is_zero()) continue;
      if (l == n_) throw std::logic_error("alpha depends on lambda[n]");
      bt.push_back(da * (lambda_[l] - k_[l - 1] * lambda_[0]));
    }
    bt.push_back(yr_plus_dalpha_drho(i) * rho_hat_dot0_);
    return sum_of(g_, bt);
  }

  // α_i (summary after (2.90)), robust: + Υ_i (spec section 4).
  Ex alpha(int i) const {
    Vec at;
    at.push_back(i == 2 ? -(theta_hat_[0] * d_.z[1]) : -d_.z[i - 1]);
    at.push_back(-((c(i) + dd(i) * d_.w[i].pow(2)) * d_.z[i]));
    at.push_back(d_.beta[i]);
    at.push_back(dot(g_, dalpha_dtheta_[i - 1], Gamma_times(d_.tau[i])));
    const Vec Gamma_omega = Gamma_times(d_.omega);
    for (int j = 2; j <= i - 1; ++j)
      at.push_back(-(dot(g_, dalpha_dtheta_[j - 1], Gamma_omega) * d_.w[i] * d_.z[j]));
    if (L_.robust) {  // Υ_i
      at.push_back(-dot(g_, dalpha_dtheta_[i - 1], Gamma_sigma_theta()));
      if (!(fault_ == Fault::DropUpsilonRho && i == 2)) at.push_back(-(yr_plus_dalpha_drho(i) * gamma_sigma_rho_rho_));
    }
    return sum_of(g_, at);
  }

  // u = α_ρ − v_{m,ρ+1} + ρ̂ y_r^{(ρ)}, θ̂̇ = Γ τ_ρ (robust: − Γ σ_θ θ̂),
  // λ̇ = A0 λ + e_n u; the outputs in slot order (Layout::out).
  void control_and_update_laws() {
    const Ex v_m_rho1 = rho_ + 1 <= n_ ? v_[m_][rho_] : zero_;  // v_{m,ρ+1}
    d_.u = d_.alpha[rho_] - v_m_rho1 + rho_hat_ * yr_[rho_];
    d_.theta_hat_dot = Gamma_times(d_.tau[rho_]);
    if (L_.robust) {
      const Vec gs = Gamma_sigma_theta();
      for (int j = 0; j < q_; ++j) d_.theta_hat_dot[j] -= gs[j];
    }
    Vec lambda_dot = A0(lambda_);
    lambda_dot[n_ - 1] += d_.u;

    d_.out.push_back(d_.u.id());
    for (const auto& x : d_.theta_hat_dot) d_.out.push_back(x.id());
    d_.out.push_back(d_.rho_hat_dot.id());
    for (const auto& x : eta_dot_) d_.out.push_back(x.id());
    for (const auto& x : lambda_dot) d_.out.push_back(x.id());
    for (int i = 1; i <= rho_; ++i) d_.out.push_back(d_.z[i].id());
  }

  // The highest σ derivatives carry no partials: they must not be needed.
  void check_sigma_orders() const {
    for (NodeId id : g_->reachable(d_.out)) {
      const Node& nd = g_->node(id);
      if (nd.kind == Kind::Var && (nd.var == sigma_top_theta_ || nd.var == sigma_top_rho_))
        throw std::logic_error("robust design needs a smoother connecting function");
    }
  }

  Design& d_;
  const Layout& L_;
  Dag* g_;
  const Fault fault_;
  const int n_, m_, rho_, q_;
  const Ex zero_;
  // Inputs and parameters.
  Ex y_, rho_hat_, gamma_, sgn_b_;
  Vec yr_, eta_, lambda_, theta_hat_, k_;  // 0-based
  std::vector<Vec> Gamma_;
  // K-filters and the known rates.
  std::vector<Vec> v_;  // v_j = A0^j λ
  Vec eta_dot_;
  Ex y_dot_hat_;        // ξ_2 + ωᵀθ̂
  // σ-modification (zero in the ideal design).
  Ex sigma_theta_ = zero_, sigma_rho_ = zero_, g0_ = zero_, gamma_sigma_rho_rho_;
  std::uint32_t sigma_top_theta_ = 0, sigma_top_rho_ = 0;
  // The recursion.
  Ex rho_hat_dot0_;                   // σ-free part of ρ̂̇
  std::vector<Vec> dalpha_dtheta_;    // ∂α_i/∂θ̂
};

}  // namespace

std::unique_ptr<Design> derive(const Spec& spec, Fault fault) {
  auto d = std::make_unique<Design>(spec);
  Derivation(*d, fault).run();
  return d;
}

}  // namespace tfgen

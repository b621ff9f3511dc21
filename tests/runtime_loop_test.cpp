// The closed loop of spec section 5 with generated controllers (issue 3):
// the thesis's Chapter 5 plant, stable and unstable, and an (n = 4, m = 2)
// and an (n = 2, m = 1) plant, all with c_i = d_i = γ = 0.5, Γ = γI.
#include "case_n2_m1.hpp"
#include "case_n3_m0_a0.hpp"
#include "case_n4_m2.hpp"
#include "case_n4_m0.hpp"
#include "case_n5_m2.hpp"

#include "tfloop/closed_loop.hpp"
#include "tfloop/options.hpp"
#include "sim/poly.hpp"
#include "tfloop/record.hpp"
#include "tfloop/simulate.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

using namespace tfgen::rt;

namespace {

struct LoopCase {
  const char* what;
  Controller ctl;
  const char* plant;             // --plant syntax
  std::map<int, double> known;   // θ index → value
  const char* k;                 // --k syntax, or "" for the default
};

std::vector<int> unknown_of(const Controller& c, const std::map<int, double>& known) {
  std::vector<int> u;
  for (int i = 0; i < c.n + c.m + 1; ++i)
    if (!known.count(i)) u.push_back(i);
  return u;
}

ClosedLoop make_loop(const LoopCase& c, double kappa = 0.5, Perturbation p = {}) {
  const Plant plant = parse_plant(c.plant, c.ctl.n, c.ctl.m, c.known);
  const Eigen::VectorXd k = *c.k ? parse_filter_gains(c.k, c.ctl.n) : default_filter_gains(c.ctl.n);
  Reference ref;
  ref.D = thesis_reference_filter(c.ctl.rho);
  ref.r = parse_signal("step");
  const auto unknown = unknown_of(c.ctl, c.known);
  return ClosedLoop(c.ctl, plant, unknown, kappa_gains(k, c.ctl.rho, static_cast<int>(unknown.size()), kappa), ref, p);
}

// The plants of issue 3. θ = [b_m..b_0, a_{n-1}..a_0].
std::vector<LoopCase> cases() {
  return {
      {"Chapter 5, stable (a1 = 5)", TFGEN_LINKED_CONTROLLER_WITH_JACOBIAN(case_n3_m0_a0), "b0=1,a2=1,a1=5", {{3, 0.0}}, ""},
      {"Chapter 5, unstable (a1 = -1)", TFGEN_LINKED_CONTROLLER_WITH_JACOBIAN(case_n3_m0_a0), "b0=1,a2=1,a1=-1", {{3, 0.0}}, ""},
      // (s² + 3s + 2) / (s⁴ + s³ + 2s² − s + 3): open-loop unstable, minimum phase.
      {"n = 4, m = 2", TFGEN_LINKED_CONTROLLER_WITH_JACOBIAN(case_n4_m2), "b2=1,b1=3,b0=2,a3=1,a2=2,a1=-1,a0=3", {}, "20,150,500,625"},
      // (s + 2) / (s² − s + 2): open-loop unstable, minimum phase; K(s) = (s + 1)².
      {"n = 2, m = 1", TFGEN_LINKED_CONTROLLER_WITH_JACOBIAN(case_n2_m1), "b1=1,b0=2,a1=-1,a0=2", {}, "2,1"},
  };
}

}  // namespace

TEST_CASE("closed loop: bounded, tracks, V non-increasing, norms below the bounds", "[runtime][loop]") {
  for (const auto& c : cases()) {
    SECTION(c.what) {
      ClosedLoop loop = make_loop(c);
      SimOptions so;  // adaptive Dormand–Prince, rtol 1e-9, atol 1e-12
      so.t_end = 20.0;
      RunStats st;
      st.tail_from = 15.0;
      double V_prev = INFINITY, worst_rise = -INFINITY, max_abs = 0;
      const SimResult res = simulate(loop, loop.default_state(), so, [&](const double* s, const Signals& g) {
        // What Dormand–Prince may get wrong at this run's own scale V(0).
        if (g.t == 0.0) st.V_tol = 100 * (so.atol + so.rtol * std::max(1.0, g.V));
        st.add(loop, s, g);
        worst_rise = std::max(worst_rise, g.V - V_prev);
        V_prev = g.V;
        for (int i = 0; i < loop.size(); ++i) max_abs = std::max(max_abs, std::fabs(s[i]));
        max_abs = std::max(max_abs, std::fabs(g.u));
      });
      INFO(c.what << ": " << res.failure);
      REQUIRE(res.finished);
      CHECK(max_abs < 1e3);                 // all signals bounded over 20 s
      CHECK(st.e_inf_tail < 1e-3);          // |y − y_r| after 15 s
      CHECK(worst_rise <= st.V_tol);        // V non-increasing within tolerance
      CHECK_FALSE(st.V_increased);
      const auto b = st.to_json(loop)["bounds"];
      CHECK(b["z_l2"]["simulated"].get<double>() < b["z_l2"]["value"].get<double>());
      CHECK(b["z_inf"]["simulated"].get<double>() < b["z_inf"]["value"].get<double>());
      CHECK(b["z_inf_2126"]["simulated"].get<double>() < b["z_inf_2126"]["value"].get<double>());
      // The bounds are not vacuous: V(0) > 0 and ‖z‖₂ is a real integral.
      CHECK(st.V0 > 1.0);
      CHECK(st.int_z2 > 0.0);
    }
  }
}

TEST_CASE("the closed-loop checks can fail", "[runtime][loop]") {
  // A controller that sees a wrong θ̂_1 (a constant 0.3 added to its input)
  // is no longer certified by V: the monitor must notice, although the loop
  // still tracks. A 1e-4 offset in η_1 also costs the tracking.
  for (const auto& [slot, eps, tracks] : {std::tuple{"theta_hat[1]", 0.3, true}, std::tuple{"eta[1]", 1e-4, false}}) {
    Perturbation p;
    p.slot = slot;
    p.eps = eps;
    ClosedLoop loop = make_loop(cases()[0], 0.5, p);
    SimOptions so;
    RunStats st;
    st.V_tol = 100 * (so.atol + so.rtol * 27.0);
    const SimResult res = simulate(loop, loop.default_state(), so, [&](const double* s, const Signals& g) { st.add(loop, s, g); });
    INFO(slot);
    REQUIRE(res.finished);
    CHECK(st.V_increased);
    CHECK((st.e_inf_tail < 1e-3) == tracks);
  }
}

TEST_CASE("the runtime's K-filters and ᾱ_1 agree with the generated eval", "[runtime][loop]") {
  // η̇, λ̇ are integrated by the runtime; the generated eta_dot, lambda_dot
  // must be the same, and ρ̂̇ = −γ sgn(b_m)(ẏ_r + ᾱ_1) z_1 checks the ᾱ_1
  // the runtime computes for the (2.126) bound.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const auto& c : cases()) {
    ClosedLoop loop = make_loop(c);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> s(loop.size());
      for (double& v : s) v = U(rng);
      s[loop.rho_hat0()] = 1.0 + 0.5 * U(rng);
      std::vector<double> ds(loop.size()), in(loop.controller().in.size()), out(loop.controller().out.size());
      loop.rhs(s.data(), 0.3, ds.data());
      const Signals g = loop.observe(s.data(), 0.3);
      // Rebuild the eval inputs by name from the state.
      const auto& C = loop.controller();
      for (std::size_t i = 0; i < C.in.size(); ++i) {
        const std::string& name = C.in[i];
        in[i] = name == "y" ? s[0] : s[loop.state_index(name)];
      }
      // The generated code's own filter derivatives, at the same point.
      C.eval(in.data(), loop.params().data(), out.data());
      for (int i = 1; i <= loop.n(); ++i) {
        const std::string idx = "[" + std::to_string(i) + "]";
        const int e = loop.state_index("eta" + idx), l = loop.state_index("lambda" + idx);
        const double eta_dot = out[C.out_slot("eta_dot" + idx)], lam_dot = out[C.out_slot("lambda_dot" + idx)];
        CHECK(ds[e] == Approx(eta_dot).epsilon(1e-14).margin(1e-14));
        CHECK(ds[l] == Approx(lam_dot).epsilon(1e-14).margin(1e-14));
        // and A0 v + e_n y (Table 2.1) by hand.
        const double k = loop.gains().k[i - 1];
        CHECK(ds[e] == Approx(-k * s[loop.eta0()] + (i < loop.n() ? s[e + 1] : s[0])).epsilon(1e-14).margin(1e-14));
        CHECK(ds[l] == Approx(-k * s[loop.lambda0()] + (i < loop.n() ? s[l + 1] : g.u)).epsilon(1e-14).margin(1e-14));
      }
      CHECK(g.u == out[C.out_slot("u")]);
      const double sgn = loop.plant().b[0] > 0 ? 1.0 : -1.0;
      const double rho_hat_dot = -loop.gains().gamma * sgn * (s[loop.ref0() + 1] + g.alpha_bar1) * g.z[0];
      CHECK(ds[loop.rho_hat0()] == Approx(rho_hat_dot).epsilon(1e-12).margin(1e-12));
    }
  }
}

TEST_CASE("trajectory initialization gives z(0) = 0", "[runtime][init]") {
  // (2.112)–(2.114), general form, for ρ = 1, 2, 3, 3 (n = 5) and 4.
  std::vector<LoopCase> cs = cases();
  cs.push_back({"n = 4, m = 0", TFGEN_LINKED_CONTROLLER(case_n4_m0), "b0=2,a3=1,a2=-1,a1=2,a0=0.5", {}, ""});
  cs.push_back({"n = 5, m = 2", TFGEN_LINKED_CONTROLLER(case_n5_m2), "b2=1,b1=2,b0=1,a4=1,a3=0,a2=-2,a1=1,a0=1", {}, ""});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const auto& c : cs) {
    ClosedLoop loop = make_loop(c);
    for (int trial = 0; trial < 20; ++trial) {
      // Even trials: what a user sets (plant output, θ̂(0), ρ̂(0); filters at
      // rest). Odd trials: every state random.
      // For ρ = 4 random filter states ask for y_r^{(3)}(0) ~ 1e15, and α_3's
      // own terms are larger still: rounding then decides z_4, and the
      // all-random trials are left out there.
      const bool all_random = trial % 2 && loop.rho() <= 3;
      std::vector<double> s = loop.default_state();
      for (int i = 0; i < loop.ref0(); ++i)
        if (all_random || i < loop.eta0() || i >= loop.theta0()) s[i] = U(rng);
      s[loop.rho_hat0()] = (trial % 4 < 2 ? 1.0 : -1.0) * (0.5 + std::fabs(U(rng)));
      const double z_before = loop.observe(s.data(), 0.0).z.norm();
      loop.initialize_trajectory(s);
      const Signals g = loop.observe(s.data(), 0.0);
      INFO(c.what << (all_random ? ", all states random" : ", filters at rest") << ", trial " << trial);
      CHECK(z_before > 1e-3);  // the test starts away from z = 0
      CHECK(s[loop.ref0()] == g.y);  // (2.112)
      // z_{i+1} = v_{m,i+1} − ρ̂ y_r^{(i)} − α_i cancels terms that grow with
      // n, ρ and k (ρ̂ y_r^{(i)} reaches 1e14 for n = ρ = 4 from random
      // filter states); double rounding leaves ~1 ulp of them. So: 1e-12
      // absolute, or relative to the largest cancelling term when above 1.
      double scale = 1.0;
      for (int j = 1; j < g.z.size(); ++j) scale = std::max(scale, std::fabs(s[loop.rho_hat0()] * s[loop.ref0() + j]));
      if (!all_random && loop.n() <= 4 && loop.rho() <= 3) REQUIRE(scale < 1e3);  // the plants: terms O(1..100)
      for (int i = 0; i < g.z.size(); ++i) CHECK(std::fabs(g.z[i]) <= 1e-12 * scale);
      // The plants from a user's initial state: 1e-12 absolute.
      if (!all_random && loop.n() <= 4 && loop.rho() <= 3)
        for (int i = 0; i < g.z.size(); ++i) CHECK(std::fabs(g.z[i]) <= 1e-12);
    }
  }
  // ρ̂(0) = 0 makes (2.113) ill-posed: a clear error, not a NaN.
  ClosedLoop loop = make_loop(cases()[0]);
  std::vector<double> s = loop.default_state();
  s[loop.rho_hat0()] = 0.0;
  CHECK_THROWS_WITH(loop.initialize_trajectory(s), Catch::Contains("rho_hat(0) = 0"));
}

namespace {

// u sampled every 1 ms over 4 s on Chapter 5's plant (a1 = 5).
std::vector<double> u_of_run(double kappa, const Perturbation& p) {
  ClosedLoop loop = make_loop(cases()[0], kappa, p);
  SimOptions so;
  so.method = Method::RK4;  // κ = 2 needs dt ≈ 2e-5 with RK4; 1e-5 is safe
  so.dt = 1e-5;
  so.sample = 1e-3;
  so.t_end = 4.0;
  std::vector<double> u;
  const SimResult res = simulate(loop, loop.default_state(), so, [&](const double*, const Signals& g) { u.push_back(g.u); });
  REQUIRE(res.finished);
  return u;
}

// Mean squared second difference of u: its energy above ~100 Hz, where a
// smooth control law has essentially none.
double hf_energy(const std::vector<double>& u) {
  double e = 0;
  for (std::size_t i = 2; i < u.size(); ++i) e += std::pow(u[i] - 2 * u[i - 1] + u[i - 2], 2);
  return e / static_cast<double>(u.size() - 2);
}

double max_abs(const std::vector<double>& u) {
  double m = 0;
  for (double v : u) m = std::max(m, std::fabs(v));
  return m;
}

}  // namespace

// The samples at t ≥ t0 (1 ms grid).
std::vector<double> from(const std::vector<double>& u, double t0) {
  return {u.begin() + static_cast<std::ptrdiff_t>(std::lround(t0 / 1e-3)), u.end()};
}

double max_dev(const std::vector<double>& v, const std::vector<double>& u) {
  double d = 0;
  for (std::size_t i = 0; i < u.size(); ++i) d = std::max(d, std::fabs(v[i] - u[i]));
  return d;
}

TEST_CASE("Figure 5.1: a 1e-7 perturbation of eta[1] is harmless at kappa = 0.5 and corrupts u at kappa = 2",
          "[runtime][figure5.1]") {
  // The thesis's corruption comes from rounding, which is fresh at every
  // evaluation: the seeded random mode (uniform in [−1e-7, 1e-7], a new draw
  // at every evaluation of the control law) models it. The first 10 ms are
  // left out, so that no single instant (u reaches −822 at t = 0 for κ = 2)
  // decides the outcome.
  Perturbation rnd;
  rnd.slot = "eta[1]";
  rnd.eps = 1e-7;
  rnd.random = true;
  rnd.seed = 1;
  const auto u05 = from(u_of_run(0.5, {}), 0.01), u2 = from(u_of_run(2.0, {}), 0.01);
  const auto v05 = from(u_of_run(0.5, rnd), 0.01), v2 = from(u_of_run(2.0, rnd), 0.01);
  REQUIRE(u05.size() == v05.size());
  REQUIRE(u2.size() == v2.size());
  const double hf05 = hf_energy(v05), hf2 = hf_energy(v2);
  const double dev05 = max_dev(v05, u05), dev2 = max_dev(v2, u2);
  INFO("t >= 10 ms: HF energy of u " << hf05 << " (kappa 0.5), " << hf2 << " (kappa 2); max |u~ - u| " << dev05
                                     << ", " << dev2 << "; max |u| " << max_abs(u05) << ", " << max_abs(u2));
  CHECK(hf2 >= 100 * hf05);    // the criterion
  CHECK(dev2 >= 100 * dev05);  // and the same in the size of the corruption
  // κ = 2: the corruption is larger than the control itself (visibly
  // corrupted); κ = 0.5: the nominal u stands out of the noise.
  CHECK(dev2 > 10 * max_abs(u2));
  CHECK(dev05 < 0.25 * max_abs(u05));
  // The same seed gives the same run.
  CHECK(from(u_of_run(2.0, rnd), 0.01) == v2);
}

TEST_CASE("Figure 5.1, constant mode: a constant 1e-7 on eta[1] is a smooth offset, 100x larger at kappa = 2",
          "[runtime][figure5.1]") {
  // Chapter 5's constant ε(t) = 1e-7 is the experiment of Table 5.1. In
  // closed loop, after the first 10 ms, it shifts u by a smooth offset that
  // grows about 100x from κ = 0.5 to κ = 2 (measured 3.1e-3 → 0.31, max |u|
  // ≈ 29) and adds no high-frequency energy worth the name (measured 0 % and
  // 3 %): a constant perturbation does not corrupt u, rounding-like noise does.
  Perturbation p;
  p.slot = "eta[1]";
  p.eps = 1e-7;
  double dev[2], hf_change[2];
  int i = 0;
  for (double kappa : {0.5, 2.0}) {
    const auto u = from(u_of_run(kappa, {}), 0.01), v = from(u_of_run(kappa, p), 0.01);
    dev[i] = max_dev(v, u) / max_abs(u);
    hf_change[i] = std::fabs(hf_energy(v) / hf_energy(u) - 1);
    ++i;
  }
  INFO("max |u~ - u| / max |u|: " << dev[0] << ", " << dev[1] << "; HF energy change " << hf_change[0] << ", "
                                   << hf_change[1]);
  CHECK(dev[1] > 50 * dev[0]);
  CHECK(dev[1] < 0.02);
  CHECK(hf_change[0] < 0.01);
  CHECK(hf_change[1] < 0.1);
}

TEST_CASE("reference signals, the reference filter and the output disturbance", "[runtime][reference]") {
  CHECK(parse_signal("step")(3.0) == 1.0);
  CHECK(parse_signal("step:2.5")(0.0) == 2.5);
  CHECK(parse_signal("sine:2,0.25")(1.0) == Approx(2.0));  // 2 sin(2π · 0.25 · 1)
  const std::string path = (std::filesystem::temp_directory_path() / "tfgen_ref_test.csv").string();
  {
    std::ofstream f(path);
    f << "t,r\n0,0\n1,2\n3,0\n";
  }
  const auto r = parse_signal("file:" + path);
  CHECK(r(-1.0) == 0.0);
  CHECK(r(0.5) == Approx(1.0));
  CHECK(r(2.0) == Approx(1.0));
  CHECK(r(9.0) == 0.0);
  {
    std::ofstream f(path);
    f << "t,r\n0,0\n1,x\n";
  }
  CHECK_THROWS_WITH(parse_signal("file:" + path), Catch::Contains(":3"));  // names the line
  std::filesystem::remove(path);
  CHECK_THROWS(parse_signal("ramp"));
  CHECK_THROWS(parse_signal("sine:1"));

  // Chapter 5's filter 1/(p1 p2) has unit DC gain and order 4; ρ = 4 gets
  // order 6 (≥ ρ + 1).
  const Poly D = thesis_reference_filter(3);
  REQUIRE(D.size() == 5);
  CHECK(D[4] == Approx(std::pow(4.9, 4)));
  CHECK(thesis_reference_filter(4).size() == 7);
  CHECK(is_hurwitz(D));

  // y = x_1 + p(t): the law and the filters see the disturbed output.
  LoopCase c = cases()[0];
  ClosedLoop clean = make_loop(c);
  Plant plant = parse_plant(c.plant, 3, 0, c.known);
  plant.p = parse_signal("step:0.1");
  Reference ref;
  ref.D = thesis_reference_filter(3);
  ref.r = parse_signal("step");
  ClosedLoop disturbed(c.ctl, plant, {0, 1, 2}, clean.gains(), ref);
  std::vector<double> s = disturbed.default_state(), ds(disturbed.size());
  s[0] = 0.3;
  CHECK(disturbed.observe(s.data(), 0.0).y == Approx(0.4));
  disturbed.rhs(s.data(), 0.0, ds.data());
  CHECK(ds[disturbed.eta0() + 2] == Approx(0.4));  // η̇_3 = −k_3 η_1 + y
  CHECK(ds[disturbed.x0()] == Approx(-1.0 * 0.3));  // ẋ_1 = x_2 − a_2 x_1: the plant sees x_1
}

namespace {

// Central differences of the loop's right-hand side, Richardson-extrapolated
// from h and h/2 (h = 1e-5 (1 + |s_j|)): error O(h^4). The law is far from
// linear at kappa = 2 (∂u/∂η₁ ≈ −1.9e10 at t = 3 s), where plain central
// differences at h = 1e-6 are off in the third digit.
Eigen::MatrixXd fd_jacobian(ClosedLoop& loop, const std::vector<double>& s, double t) {
  const int N = loop.size();
  Eigen::MatrixXd J(N, N);
  std::vector<double> a = s, fa(N), fb(N);
  auto central = [&](int j, double h, int i) {
    a[j] = s[j] + h, loop.rhs(a.data(), t, fa.data());
    a[j] = s[j] - h, loop.rhs(a.data(), t, fb.data());
    a[j] = s[j];
    return (fa[i] - fb[i]) / (2 * h);
  };
  for (int j = 0; j < N; ++j) {
    const double h = 1e-5 * (1 + std::fabs(s[j]));
    for (int i = 0; i < N; ++i) J(i, j) = (4 * central(j, h / 2, i) - central(j, h, i)) / 3;
  }
  return J;
}

// max |J - F| over an entry, relative to the largest entry of its row of F.
double row_error(const std::vector<double>& J, const Eigen::MatrixXd& F, int i, int j) {
  return std::fabs(J[i * F.cols() + j] - F(i, j)) / (1 + F.row(i).cwiseAbs().maxCoeff());
}

// States along a run: every `every` seconds of a 4 s RK4 run.
std::vector<std::pair<double, std::vector<double>>> states_along(ClosedLoop& loop, double every) {
  SimOptions so;
  so.method = Method::Adaptive;
  so.t_end = 4.0;
  so.sample = every;
  std::vector<std::pair<double, std::vector<double>>> out;
  simulate(loop, loop.default_state(), so, [&](const double* s, const Signals& g) {
    out.emplace_back(g.t, std::vector<double>(s, s + loop.size()));
  });
  return out;
}

}  // namespace

TEST_CASE("the closed loop's Jacobian by the chain rule agrees with central differences of its rhs", "[runtime][jacobian]") {
  for (const auto& c : cases())
    for (double kappa : {0.5, 2.0}) {
      ClosedLoop loop = make_loop(c, kappa);
      const int N = loop.size();
      std::vector<double> J(N * N), dfdt(N);
      double worst = 0, wt = 0, wJ = 0, wF = 0;
      int wi = 0, wj = 0;
      for (const auto& [t, s] : states_along(loop, 0.5)) {
        loop.jacobian(s.data(), t, J.data(), dfdt.data());
        const Eigen::MatrixXd F = fd_jacobian(loop, s, t);
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j) {
            const double e = row_error(J, F, i, j);
            if (e > worst) worst = e, wi = i, wj = j, wt = t, wJ = J[i * N + j], wF = F(i, j);
          }
      }
      INFO(c.what << ", kappa = " << kappa << ": worst at d " << loop.state_names()[wi] << " / d " << loop.state_names()[wj]
                  << " t = " << wt << ": " << wJ << " against " << wF);
      CHECK(worst < 1e-5);
    }
}

TEST_CASE("a wrong Jacobian fails that comparison", "[runtime][jacobian]") {
  ClosedLoop loop = make_loop(cases()[1], 0.5);
  const int N = loop.size();
  const auto states = states_along(loop, 1.0);
  const auto& [t, s] = states[2];
  std::vector<double> J(N * N), dfdt(N);
  loop.jacobian(s.data(), t, J.data(), dfdt.data());
  const Eigen::MatrixXd F = fd_jacobian(loop, s, t);
  J[loop.lambda0() * N + loop.x0()] += 1e-3;  // one entry off
  double worst = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) worst = std::max(worst, row_error(J, F, i, j));
  CHECK(worst > 1e-5);
}

namespace {

struct StiffRun {
  std::vector<double> y;
  IntegrationResult ir;
  long long steps = 0;
};

// y sampled every 10 ms over 4 s on Chapter 5's plant (a1 = 5).
StiffRun y_of_run(double kappa, Method m, double rtol) {
  ClosedLoop loop = make_loop(cases()[0], kappa);
  SimOptions so;
  so.method = m;
  so.rtol = rtol, so.atol = rtol * 1e-3;
  so.sample = 0.01;
  so.t_end = 4.0;
  so.jacobian = [&loop](const double* x, double t, double* J, double* d) { loop.jacobian(x, t, J, d); };
  StiffRun r;
  const SimResult res = simulate(loop, loop.default_state(), so, [&](const double*, const Signals& g) { r.y.push_back(g.y); });
  REQUIRE(res.finished);
  r.steps = res.steps;
  r.ir = res.integration;
  return r;
}

}  // namespace

TEST_CASE("Rosenbrock with the exact Jacobian gives Dormand-Prince's y(t) to 1e-6", "[runtime][stiff]") {
  for (double kappa : {0.5, 2.0}) {
    const StiffRun dp = y_of_run(kappa, Method::Adaptive, 1e-10), ros = y_of_run(kappa, Method::Rosenbrock, 1e-8);
    REQUIRE(dp.y.size() == ros.y.size());
    double d = 0;
    for (std::size_t i = 0; i < dp.y.size(); ++i) d = std::max(d, std::fabs(dp.y[i] - ros.y[i]));
    INFO("kappa = " << kappa << ": max |y_DP - y_Ros| = " << d << ", steps " << dp.steps << " against " << ros.steps);
    CHECK(d < 1e-6);
  }
}

TEST_CASE("auto switches to Rosenbrock at kappa = 2 and not at kappa = 0.5", "[runtime][stiff]") {
  const StiffRun slow = y_of_run(0.5, Method::Auto, 1e-9), fast = y_of_run(2.0, Method::Auto, 1e-9);
  CHECK(slow.ir.used == Method::Adaptive);
  CHECK(slow.ir.t_switch < 0);
  CHECK(fast.ir.used == Method::Rosenbrock);
  CHECK(fast.ir.t_switch >= 0);
  CHECK(fast.ir.h_switch * fast.ir.lambda_switch > kStiffRatio);
}

#include "tfloop/sampling.hpp"

TEST_CASE("the predicted sampling limits of step_euler and step_rk4 are within 20 % of the bisection's",
          "[runtime][sampling]") {
  // The bisection over whole 20 s runs of the firmware loop (bench/embedded_limits, docs/embedded.md):
  // plant (cases 0, 1: a1 = 5, -1), kappa, Euler and RK4 in double, then in float (kappa = 1: double only,
  // float's limits are within 1 % of double's at kappa = 0.5 and 2).
  struct Row { int plant; double kappa, euler, rk4, euler_f, rk4_f; };
  const Row rows[] = {{0, 0.5, 1.47e-3, 1.45e-3, 1.47e-3, 1.44e-3}, {0, 1.0, 4.68e-4, 4.68e-4, 4.68e-4, 4.68e-4},
                      {0, 2.0, 1.77e-5, 1.81e-5, 1.77e-5, 1.81e-5}, {1, 0.5, 1.65e-3, 1.65e-3, 1.63e-3, 1.65e-3},
                      {1, 1.0, 5.70e-4, 5.70e-4, 5.70e-4, 5.70e-4}, {1, 2.0, 2.61e-5, 2.57e-5, 2.60e-5, 2.56e-5}};
  for (const Row& r : rows) {
    ClosedLoop loop = make_loop(cases()[r.plant], r.kappa);
    SimOptions so;
    so.method = Method::Auto;
    so.jacobian = [&loop](const double* x, double t, double* J, double* d) { loop.jacobian(x, t, J, d); };
    so.t_end = 20.0;
    so.sample = 0.05;
    so.rtol = 1e-7, so.atol = 1e-10;
    std::vector<std::pair<double, std::vector<double>>> states;
    const SimResult res = simulate(loop, loop.default_state(), so, [&](const double* s, const Signals& g) {
      states.emplace_back(g.t, std::vector<double>(s, s + loop.size()));
    });
    REQUIRE(res.finished);
    const double euler = sampling_limit(loop, states, FirmwareStep::Euler), rk4 = sampling_limit(loop, states, FirmwareStep::Rk4);
    INFO(cases()[r.plant].what << ", kappa = " << r.kappa << ": predicted Euler " << euler << " (bisection " << r.euler
                               << "), RK4 " << rk4 << " (bisection " << r.rk4 << ")");
    CHECK(std::fabs(euler / r.euler - 1) < 0.2);
    CHECK(std::fabs(rk4 / r.rk4 - 1) < 0.2);
    CHECK(std::fabs(euler / r.euler_f - 1) < 0.2);
    CHECK(std::fabs(rk4 / r.rk4_f - 1) < 0.2);
  }
}

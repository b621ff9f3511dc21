// runtime/strict_loop: the reference's derivatives, and the loop with a
// controller and a plant written out by hand for n = 1 (spec section 2 with
// n = 1: z1 = x1 − y_r, α1 = −c1 z1 − θ̂ x1², u = α1 + ẏ_r, θ̂̇ = Γ x1² z1
// for x1' = θ x1² + u), so that V̇ = −c1 z1² exactly; a controller with a
// wrong sign must be caught by the run's V and identity checks.
#include "sim/parse.hpp"
#include "strict_loop/run.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace tfgen::rt;
using namespace tfgen::rt::strict;

namespace {

// y^(k) against the central difference of y^(k−1), for t in (0, 10].
void check_derivatives(const Reference& r) {
  const int n = r.n();
  std::vector<double> a(n + 1), b(n + 1), m(n + 1);
  for (double t = 0.37; t < 10; t += 0.71) {
    const double h = 1e-5;
    r.eval(t + h, a.data()), r.eval(t - h, b.data()), r.eval(t, m.data());
    for (int k = 1; k <= n; ++k) {
      const double fd = (a[k - 1] - b[k - 1]) / (2 * h);
      INFO(r.text() << " t = " << t << " k = " << k);
      CHECK(std::fabs(fd - m[k]) <= 1e-6 * (1 + std::fabs(m[k])));
    }
  }
}

// Spec section 2 for n = 1, p = 1 (f = 0, φ1 = x1², β = 1); `sign` = −1 breaks it.
double g_sign = 1;
void ctl_eval(const double* in, const double* par, double* out) {
  const double x = in[0], yr0 = in[1], yr1 = in[2], th = in[3], c = par[0], G = par[1];
  const double z = x - yr0;
  out[0] = -c * z - g_sign * th * x * x + yr1;  // u = α1 + ẏ_r
  out[1] = G * x * x * z;                       // θ̂̇ = Γ τ1
  out[2] = z;
}
void plant_eval(const double* in, const double* par, double* out) { out[0] = par[0] * in[0] * in[0] + in[1]; }

Loop make_loop(const std::string& reference) {
  Controller ctl{"hand_n1", 0, 0, 0, 0, {"x[1]", "yr[0]", "yr[1]", "theta_hat[1]"}, {"c[1]", "Gamma[1][1]"},
                 {"u", "theta_hat_dot[1]", "z[1]"}, ctl_eval};
  Controller plant{"hand_n1_plant", 0, 0, 0, 0, {"x[1]", "u"}, {"theta[1]"}, {"x_dot[1]"}, plant_eval};
  return Loop({"hand_n1", {"x1"}, {"theta1"}, false}, plant, ctl, {{2.0}, {}, {5.0}}, {1.5}, Reference(reference, 1));
}

}  // namespace

TEST_CASE("strict reference: exact derivatives of the filtered step and of sums of sines") {
  for (int n : {1, 3, 5}) {
    check_derivatives(Reference("step:2,0.7", n));
    check_derivatives(Reference("sin:1,0.5", n));
    check_derivatives(Reference("sin:1,0.5,0.3+sin:0.2,3", n));
  }
  std::vector<double> y(4);
  Reference("step:2,0.7", 3).eval(0, y.data());
  CHECK(y == std::vector<double>{0, 0, 0, 0});
  Reference("step:2,0.7", 3).eval(60, y.data());
  CHECK(y[0] == Approx(2).epsilon(1e-12));
  for (const char* bad : {"step:1", "step:1,0", "sin:1", "cos:1,2", "sin:1,2+", "sin:a,1", ""})
    CHECK_THROWS_AS(Reference(bad, 3), BadInput);
}

TEST_CASE("strict loop n = 1: x' and V by hand, V(t) − V(0) = −∫ c z² along a run") {
  g_sign = 1;
  const Loop loop = make_loop("sin:1,0.5");
  const double X[3] = {0.8, 0.3, 0};  // x1, θ̂, Q
  double dX[3];
  loop.rhs(X, 0.0, dX);
  const double z = 0.8, u = -2 * z - 0.3 * 0.64 + 0.5;
  CHECK(dX[0] == Approx(1.5 * 0.64 + u).epsilon(1e-15));
  CHECK(dX[1] == Approx(5.0 * 0.64 * z).epsilon(1e-15));
  CHECK(dX[2] == Approx(2 * z * z).epsilon(1e-15));
  CHECK(loop.observe(X, 0.0).V == Approx(z * z / 2 + 1.2 * 1.2 / (2 * 5.0)).epsilon(1e-15));
  RunSettings rs;
  rs.integ.method = Method::Auto, rs.integ.t_end = 40;
  const RunStats st = run(loop, {0.8}, {0.3}, rs);
  INFO("max |e| after 20 s " << st.max_e_after << ", identity error " << st.max_identity_error << ", V0 " << st.V0);
  CHECK(st.status == Status::Completed);
  CHECK(st.V_non_increasing);
  CHECK(st.max_identity_error < 1e-7 * st.V0);
  CHECK(st.identity_holds);  // within the tolerance derived from the integrator's (identity.hpp)
  CHECK(st.max_identity_error <= st.identity_tolerance);
  CHECK(st.identity_tolerance < 1e-5 * st.V0);
  CHECK(st.max_e_after < 1e-3);
}

TEST_CASE("strict loop n = 1: a broken controller is caught by V, the identity, or a finite escape") {
  g_sign = -1;  // +θ̂ x² instead of −θ̂ x²
  const Loop loop = make_loop("sin:1,0.5");
  RunSettings rs;
  rs.integ.method = Method::Auto, rs.integ.t_end = 30;
  const RunStats st = run(loop, {0.8}, {0.3}, rs);
  g_sign = 1;
  CHECK((st.status == Status::Diverged || !st.V_non_increasing));
  CHECK(st.max_identity_error > 1e-3);
  CHECK(!st.identity_holds);
  if (st.status == Status::Diverged) CHECK(st.message.find("diverged at t = ") == 0);
}

TEST_CASE("strict loop: slots and gains are checked") {
  Controller ctl{"c", 0, 0, 0, 0, {"x[1]", "yr[0]", "yr[1]", "theta_hat[1]"}, {"c[1]", "Gamma[1][1]"},
                 {"u", "theta_hat_dot[1]", "z[1]"}, ctl_eval};
  Controller plant{"p", 0, 0, 0, 0, {"x[1]", "u"}, {"theta[1]"}, {"x_dot[1]"}, plant_eval};
  const Problem pb{"hand_n1", {"x1"}, {"theta1"}, false};
  CHECK_THROWS_AS(Loop(pb, plant, ctl, {{1.0}, {}, {-1.0}}, {1}, Reference("sin:1,1", 1)), BadInput);  // Γ not ≻ 0
  Controller wrong = ctl;
  wrong.in[1] = "yr[1]";
  CHECK_THROWS_AS(Loop(pb, plant, wrong, {{1.0}, {}, {1.0}}, {1}, Reference("sin:1,1", 1)), BadInput);
  CHECK_THROWS_AS(Loop({"d", {"x1"}, {"theta1"}, true}, plant, ctl, {{1.0}, {0.1}, {1.0}}, {1}, Reference("sin:1,1", 1)),
                  BadInput);  // damping: the controller has no kappa
  Controller two = plant;
  two.par = {"theta[1]", "theta[2]"};
  CHECK_THROWS_AS(Loop(pb, two, ctl, {{1.0}, {}, {1.0}}, {1}, Reference("sin:1,1", 1)), BadInput);
}

TEST_CASE("strict loop n = 1: the identity judged against the integrator's tolerance, for every method") {
  g_sign = 1;
  // The designed plant: holds, the error below the tolerance, with each method.
  for (Method m : {Method::Adaptive, Method::Rosenbrock, Method::Auto, Method::RK4}) {
    RunSettings rs;
    rs.integ.method = m, rs.integ.t_end = 10;
    const RunStats st = run(make_loop("sin:1,0.5"), {0.8}, {0.3}, rs);
    INFO(method_name(m) << ": error " << st.max_identity_error << ", tolerance " << st.identity_tolerance);
    CHECK(st.status == Status::Completed);
    CHECK(st.identity_holds);
    CHECK(st.identity_tolerance > 0);
    CHECK(st.identity_tolerance < 1e-4 * st.V0);
  }
  // The true plant x1' = θ x1² + x1/10 + u under the controller designed for θ x1² + u: V' != -c z².
  Controller ctl{"hand_n1", 0, 0, 0, 0, {"x[1]", "yr[0]", "yr[1]", "theta_hat[1]"}, {"c[1]", "Gamma[1][1]"},
                 {"u", "theta_hat_dot[1]", "z[1]"}, ctl_eval};
  Controller other{"other_plant", 0, 0, 0, 0, {"x[1]", "u"}, {"theta[1]"}, {"x_dot[1]"},
                   [](const double* in, const double* par, double* out) { out[0] = par[0] * in[0] * in[0] + in[0] / 10 + in[1]; }};
  const Loop loop({"hand_n1", {"x1"}, {"theta1"}, false}, other, ctl, {{2.0}, {}, {5.0}}, {1.5}, Reference("sin:1,0.5", 1));
  for (Method m : {Method::Auto, Method::RK4}) {
    RunSettings rs;
    rs.integ.method = m, rs.integ.t_end = 10;
    const RunStats st = run(loop, {0.8}, {0.3}, rs);
    INFO(method_name(m) << ": error " << st.max_identity_error << ", tolerance " << st.identity_tolerance);
    CHECK(st.status == Status::Completed);
    CHECK(!st.identity_holds);
    CHECK(st.max_identity_error > 100 * st.identity_tolerance);
  }
}

#include "strict_loop/run.hpp"

#include "strict_loop/identity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tfgen::rt::strict {

const char* status_name(Status s) {
  switch (s) {
    case Status::Completed: return "completed";
    case Status::Diverged: return "diverged";
    case Status::Limit: return "limit";
  }
  return "?";
}

namespace {

// Thrown from the visit (a sample beyond the bound or not finite) or from
// the progress callback (the step size fell below kCollapse t, a few
// roundings of t: the integrator no longer moves, as it creeps towards a
// finite escape time; a stiff transient that recovers stays above it).
struct Escape {
  double t;
  std::string what;
};

constexpr double kCollapse = 1e-15;

// The first of x and θ̂ beyond the bound, or "" (u is not checked: the
// tuning-functions law has gains that grow with powers of x, and u reaches
// 1e6 in transients that converge).
std::string beyond(const Loop& loop, const double* X, double bound) {
  const int n = loop.n(), p = loop.p();
  auto out = [&](double v) { return !std::isfinite(v) || std::fabs(v) > bound; };
  for (int i = 0; i < n; ++i)
    if (out(X[i])) return fmt::format("|{}| = {:.3g}", loop.problem().states[static_cast<std::size_t>(i)], std::fabs(X[i]));
  for (int j = 0; j < p; ++j)
    if (out(X[n + j]))
      return fmt::format("|{}_hat| = {:.3g}", loop.problem().theta[static_cast<std::size_t>(j)], std::fabs(X[n + j]));
  return {};
}

// The statistics of one sample.
void account(RunStats& st, const Loop& loop, double t, const double* X, const Sample& s, double& V_prev,
             const RunSettings& rs) {
  const int n = loop.n(), p = loop.p();
  st.t_reached = t;
  st.max_u = std::max(st.max_u, std::fabs(s.u));
  st.max_e = std::max(st.max_e, std::fabs(s.e));
  st.final_e = std::fabs(s.e);
  if (t >= st.transient) st.max_e_after = std::isnan(st.max_e_after) ? std::fabs(s.e) : std::max(st.max_e_after, std::fabs(s.e));
  for (int j = 0; j < p; ++j) st.max_theta_hat = std::max(st.max_theta_hat, std::fabs(X[n + j]));
  if (std::isnan(st.V0)) st.V0 = s.V;
  else st.max_V_rise = std::max(st.max_V_rise, s.V - V_prev);
  V_prev = st.V_end = s.V;
  // Spec section 3: V(t) − V(0) = −Q(t) (damping: ≤ −Q(t), it dissipates more).
  const double gap = s.V - st.V0 + X[n + p];
  st.max_identity_error = std::max(st.max_identity_error, loop.problem().damping ? std::max(gap, 0.0) : std::fabs(gap));
  st.V_non_increasing = st.max_V_rise <= rs.v_tol * (1 + st.V0);
  st.theta_hat_end.assign(X + n, X + n + p);
}

}  // namespace

RunStats run(const Loop& loop, const std::vector<double>& x0, const std::vector<double>& theta_hat0,
             const RunSettings& rs, const SampleFn& sample) {
  RunStats st;
  st.transient = rs.transient >= 0 ? rs.transient : rs.integ.t_end / 2;
  std::vector<double> X = x0;
  X.insert(X.end(), theta_hat0.begin(), theta_hat0.end());
  X.push_back(0);  // Q
  const Rhs f = [&](const double* x, double t, double* dx) {
    loop.rhs(x, t, dx);
    ++st.evaluations;
  };
  IntegratorOptions opt = rs.integ;
  opt.progress = [&](double t, long long steps, double h) {
    if (rs.integ.progress) rs.integ.progress(t, steps, h);
    if (h < kCollapse * std::max(1.0, std::fabs(t)))
      throw Escape{t, fmt::format("the step size fell to {:.3g} s after {} steps, below the resolution of t "
                                  "(a finite escape time, or a loop too stiff to integrate)", h, steps)};
  };
  opt.jacobian = [&](const double* x, double t, double* J, double* dfdt) { loop.jacobian(x, t, J, dfdt); };
  double V_prev = 0;
  IdentityBound bound(loop, opt);
  const Visit visit = [&](const std::vector<double>& x, double t) {
    const Sample s = loop.observe(x.data(), t);
    const std::string what = beyond(loop, x.data(), rs.bound);
    if (!what.empty()) throw Escape{t, what + fmt::format(" > {:.3g}", rs.bound)};
    account(st, loop, t, x.data(), s, V_prev, rs);
    bound.sample(t, x.data(), s.V, st.evaluations);
    if (sample) sample(t, x.data(), s);
    return true;
  };
  try {
    st.integration = integrate(f, X, opt, visit);
    st.steps = st.integration.steps;
    if (st.integration.step_collapsed) {
      st.status = Status::Diverged;
      st.t_reached = st.integration.t_collapse;
      st.message = fmt::format("diverged at t = {:.6g} s: {}", st.t_reached, st.integration.collapse_message);
    } else if (st.integration.limit_reached) {
      st.status = Status::Limit;
      st.message = fmt::format("{} reached at t = {:.6g} s (step {:.3g} s)", st.integration.limit,
                               st.integration.t_limit, st.integration.h_limit);
    }
  } catch (const Escape& e) {
    st.status = Status::Diverged, st.escaped = true;
    st.t_reached = e.t;
    st.message = fmt::format("diverged at t = {:.6g} s: {}", e.t, e.what);
  }
  if (!std::isnan(st.V0)) {
    st.identity_tolerance = bound.tolerance(st.integration.t_switch);
    // A step whose error is not finite leaves no tolerance: the identity is then not shown to hold.
    st.identity_holds = std::isfinite(st.identity_tolerance) && st.max_identity_error <= st.identity_tolerance;
  }
  return st;
}

}  // namespace tfgen::rt::strict

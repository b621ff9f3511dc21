#include "state/run.hpp"

#include <algorithm>
#include <cmath>

namespace tfgen::rt::state {

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Converged: return "converged";
    case Outcome::Diverged: return "diverged";
    case Outcome::Slow: return "slow";
  }
  return "?";
}

double norm(const double* x, int n) {
  double s = 0;
  for (int i = 0; i < n; ++i) s += x[i] * x[i];
  return std::sqrt(s);
}

namespace {

// The extremes of one point, a sample or an integration step: max |u|, and
// the certificate's sign away from 0 (|x| >= tol).
void account_extremes(RunStats& st, const System& sys, double nx, const double* u, const double* cert,
                      const RunSettings& s) {
  for (int k = 0; k < sys.m(); ++k) st.max_u = std::max(st.max_u, std::fabs(u[k]));
  if (nx < s.tol) return;
  const auto& cert_names = sys.certificate();
  if (cert_names.size() == 1) st.min_G = std::isnan(st.min_G) ? cert[0] : std::min(st.min_G, cert[0]);
  if (cert_names.size() == 2) st.max_Vdot = std::isnan(st.max_Vdot) ? cert[1] : std::max(st.max_Vdot, cert[1]);
}

// The times of one sample: convergence and settling.
void account_times(RunStats& st, double t, double nx, double nx0, const RunSettings& s) {
  if (std::isnan(st.t_converge) && nx < s.tol) st.t_converge = t;
  if (std::isnan(st.t_settle) && nx <= 1e-3 * nx0) st.t_settle = t;
}

}  // namespace

RunStats run(const System& sys, const std::vector<double>& x0, const std::vector<double>& p, const RunSettings& s,
             const SampleFn& sample) {
  const int n = sys.n();
  const double nx0 = norm(x0.data(), n);
  std::vector<double> u(static_cast<std::size_t>(sys.m())), dx(static_cast<std::size_t>(n)),
      cert(sys.certificate().size() + 1);
  RunStats st;
  const Rhs f = [&](const double* x, double, double* d) { sys.rhs(x, p.data(), d); };
  // A point of the run: false (diverged) beyond the bound or not finite.
  auto point = [&](const std::vector<double>& x, double t) {
    const double nx = norm(x.data(), n);
    st.t_stop = t;
    st.final_norm = nx;
    if (!std::isfinite(nx) || nx > s.bound) {
      st.outcome = Outcome::Diverged;
      return false;
    }
    sys.observe(x.data(), p.data(), u.data(), dx.data(), cert.data());
    account_extremes(st, sys, nx, u.data(), cert.data(), s);
    return true;
  };
  const Visit visit = [&](const std::vector<double>& x, double t) {
    if (!point(x, t)) return false;
    const double nx = st.final_norm;
    account_times(st, t, nx, nx0, s);
    if (sample) sample(t, x.data(), u.data(), cert.data());
    return !(s.stop_when_converged && nx < s.tol);
  };
  IntegratorOptions integ = s.integ;
  integ.on_step = point;  // the extremes and the bound over every step, not only the samples
  const IntegrationResult r = integrate(f, x0, integ, visit);
  st.steps = r.steps;
  st.stopped = r.limit_reached;
  if (st.outcome != Outcome::Diverged) st.outcome = st.final_norm < s.tol ? Outcome::Converged : Outcome::Slow;
  if (r.step_collapsed) st.outcome = Outcome::Diverged;  // the step size went to zero: a blow-up in finite time
  return st;
}

}  // namespace tfgen::rt::state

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

// The statistics of one sample: |x|, u and the certificate columns.
void account(RunStats& st, const System& sys, double t, double nx, double nx0, const double* u, const double* cert,
             const RunSettings& s) {
  for (int k = 0; k < sys.m(); ++k) st.max_u = std::max(st.max_u, std::fabs(u[k]));
  if (std::isnan(st.t_converge) && nx < s.tol) st.t_converge = t;
  if (std::isnan(st.t_settle) && nx <= 1e-3 * nx0) st.t_settle = t;
  if (nx < s.tol) return;  // the certificate's sign matters away from 0
  const auto& cert_names = sys.certificate();
  if (cert_names.size() == 1) st.min_G = std::isnan(st.min_G) ? cert[0] : std::min(st.min_G, cert[0]);
  if (cert_names.size() == 2) st.max_Vdot = std::isnan(st.max_Vdot) ? cert[1] : std::max(st.max_Vdot, cert[1]);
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
  const Visit visit = [&](const std::vector<double>& x, double t) {
    const double nx = norm(x.data(), n);
    st.t_stop = t;
    st.final_norm = nx;
    if (!std::isfinite(nx) || nx > s.bound) {
      st.outcome = Outcome::Diverged;
      return false;
    }
    sys.observe(x.data(), p.data(), u.data(), dx.data(), cert.data());
    account(st, sys, t, nx, nx0, u.data(), cert.data(), s);
    if (sample) sample(t, x.data(), u.data(), cert.data());
    return !(s.stop_when_converged && nx < s.tol);
  };
  const IntegrationResult r = integrate(f, x0, s.integ, visit);
  st.steps = r.steps;
  if (st.outcome != Outcome::Diverged) st.outcome = st.final_norm < s.tol ? Outcome::Converged : Outcome::Slow;
  if (r.step_collapsed) st.outcome = Outcome::Diverged;  // the step size went to zero: a blow-up in finite time
  return st;
}

}  // namespace tfgen::rt::state

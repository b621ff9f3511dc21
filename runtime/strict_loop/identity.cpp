#include "strict_loop/identity.hpp"

#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tfgen::rt::strict {

namespace odeint = boost::numeric::odeint;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kEvaluationsPerStep = 6;  // Dormand-Prince (FSAL) and Rosenbrock 4(3): >= 6 evaluations of X' a step
constexpr double kSafety = 10;             // for the variation of the defect between two samples

using State = std::vector<double>;

}  // namespace

double IdentityBound::H(const double* X, double t) const { return loop_.observe(X, t).V + X[loop_.n() + loop_.p()]; }

// One step of h from (X, t) by `method`, the integrator's own stepper (Rosenbrock with the loop's Jacobian).
State IdentityBound::step(Method method, const double* X, double t, double h) const {
  const std::size_t m = static_cast<std::size_t>(loop_.size());
  State x(X, X + m);
  auto sys = [&](const State& y, State& dy, double s) { loop_.rhs(y.data(), s, dy.data()); };
  if (method == Method::RK4) {
    odeint::runge_kutta4<State>().do_step(sys, x, t, h);
  } else if (method == Method::Adaptive) {
    odeint::runge_kutta_dopri5<State>().do_step(sys, x, t, h);
  } else {
    using UVec = boost::numeric::ublas::vector<double>;
    using UMat = boost::numeric::ublas::matrix<double>;
    State J(m * m), dfdt(m);
    auto f = [&](const UVec& y, UVec& dy, double s) { loop_.rhs(&y[0], s, &dy[0]); };
    auto jac = [&](const UVec& y, UMat& M, const double& s, UVec& dt) {
      loop_.jacobian(&y[0], s, J.data(), dfdt.data());
      for (std::size_t i = 0; i < m; ++i) {
        for (std::size_t j = 0; j < m; ++j) M(i, j) = J[i * m + j];
        dt[i] = dfdt[i];
      }
    };
    UVec u(m), out(m);
    std::copy(x.begin(), x.end(), u.begin());
    odeint::rosenbrock4<double>().do_step(std::make_pair(f, jac), u, t, out, h);
    std::copy(out.begin(), out.end(), x.begin());
  }
  return x;
}

// The step's error in H by step doubling: |H(one step of h) - H(two of h/2)|
// (Richardson: the local error of the step, up to 2^p / (2^p - 1), p >= 4).
double IdentityBound::defect(Method method, const double* X, double t, double h) const {
  if (!(h > 0)) return 0;
  const State one = step(method, X, t, h);
  const State half = step(method, X, t, h / 2);
  const State two = step(method, half.data(), t + h / 2, h / 2);
  const double d = std::fabs(H(one.data(), t + h) - H(two.data(), t + h));
  return std::isfinite(d) ? d : std::numeric_limits<double>::infinity();
}

void IdentityBound::sample(double t, const double* X, double V, long long evaluations) {
  const int m = loop_.size();
  if (times_.empty()) V0_ = V;
  rounding_ = std::max(rounding_, 64 * kEps * (V0_ + std::fabs(V) + std::fabs(X[m - 1])));
  const double span = times_.empty() ? 0 : t - times_.back();
  const bool rk4 = integ_.method == Method::RK4;
  const double steps = rk4 ? std::ceil(span / integ_.dt - 1e-9)
                           : std::ceil(static_cast<double>(evaluations - evals_prev_) / kEvaluationsPerStep);
  // A step that covers several samples is counted in the interval where it ends, over all of them.
  carried_ += span;
  const double h = rk4 ? integ_.dt : steps > 0 ? carried_ / steps : 0;
  if (rk4 || steps > 0) carried_ = 0;
  // Auto runs Dormand-Prince, then perhaps Rosenbrock: both sums, chosen at the end by the switch time.
  const bool explicit_part = integ_.method != Method::Rosenbrock, implicit_part = integ_.method == Method::Rosenbrock ||
                                                                                      integ_.method == Method::Auto;
  const double b_exp = explicit_part ? kSafety * defect(rk4 ? Method::RK4 : Method::Adaptive, X, t, h) : 0;
  const double b_imp = implicit_part ? kSafety * defect(Method::Rosenbrock, X, t, h) : 0;
  const double sum_exp = times_.empty() ? 0 : sum_exp_.back() + steps * std::max(b_exp, b_exp_prev_);
  const double sum_imp = times_.empty() ? 0 : sum_imp_.back() + steps * std::max(b_imp, b_imp_prev_);
  times_.push_back(t), sum_exp_.push_back(sum_exp), sum_imp_.push_back(sum_imp);
  b_exp_prev_ = b_exp, b_imp_prev_ = b_imp, evals_prev_ = evaluations;
}

double IdentityBound::tolerance(double t_switch) const {
  if (times_.empty()) return rounding_;
  if (integ_.method == Method::Rosenbrock) return sum_imp_.back() + rounding_;
  if (integ_.method != Method::Auto || t_switch < 0) return sum_exp_.back() + rounding_;
  // Dormand-Prince's sum up to the switch, Rosenbrock's after it.
  const auto k = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t_switch) - times_.begin());
  const std::size_t at = k == 0 ? 0 : k - 1;
  return sum_exp_[at] + (sum_imp_.back() - sum_imp_[at]) + rounding_;
}

}  // namespace tfgen::rt::strict

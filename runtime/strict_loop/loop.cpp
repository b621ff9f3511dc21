#include "strict_loop/loop.hpp"

#include "sim/parse.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tfgen::rt::strict {

namespace {

constexpr int kMaxSlots = 128;  // the evals' arrays, on the stack

std::string slot(const char* base, int i) { return fmt::format("{}[{}]", base, i); }
std::string list(const std::vector<std::string>& v) { return fmt::format("({})", fmt::join(v, ", ")); }

std::vector<double> inverse_spd(const std::vector<double>& G, int p) {
  Eigen::MatrixXd M(p, p);
  for (int j = 0; j < p; ++j)
    for (int k = 0; k < p; ++k) M(j, k) = G[static_cast<std::size_t>(j * p + k)];
  if (!M.isApprox(M.transpose(), 1e-12)) throw BadInput("--gamma: Gamma must be symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) throw BadInput("--gamma: Gamma must be positive definite");
  const Eigen::MatrixXd I = llt.solve(Eigen::MatrixXd::Identity(p, p));
  std::vector<double> v(static_cast<std::size_t>(p * p));
  for (int j = 0; j < p; ++j)
    for (int k = 0; k < p; ++k) v[static_cast<std::size_t>(j * p + k)] = I(j, k);
  return v;
}

}  // namespace

std::vector<std::string> controller_inputs(int n, int p) {
  std::vector<std::string> in;
  for (int i = 1; i <= n; ++i) in.push_back(slot("x", i));
  for (int i = 0; i <= n; ++i) in.push_back(slot("yr", i));
  for (int j = 1; j <= p; ++j) in.push_back(slot("theta_hat", j));
  return in;
}

std::vector<std::string> controller_parameters(int n, int p, bool damping) {
  std::vector<std::string> par;
  for (int i = 1; i <= n; ++i) par.push_back(slot("c", i));
  if (damping)
    for (int i = 1; i <= n; ++i) par.push_back(slot("kappa", i));
  for (int j = 1; j <= p; ++j)
    for (int k = 1; k <= p; ++k) par.push_back(fmt::format("Gamma[{}][{}]", j, k));
  return par;
}

Loop::Loop(Problem problem, Controller plant, Controller controller, Gains gains, std::vector<double> theta,
           Reference reference)
    : pb_(std::move(problem)), plant_(std::move(plant)), ctl_(std::move(controller)), gains_(std::move(gains)),
      theta_(std::move(theta)), ref_(std::move(reference)) {
  const int n = this->n(), p = this->p();
  if (2 * n + p + 1 > kMaxSlots) throw BadInput(fmt::format("problem {}: too many states and parameters", pb_.name));
  // The plant: spec section 1 in the contract's slots.
  std::vector<std::string> pin, ppar, pout;
  for (int i = 1; i <= n; ++i) pin.push_back(slot("x", i)), pout.push_back(slot("x_dot", i));
  pin.push_back("u");
  for (int j = 1; j <= p; ++j) ppar.push_back(slot("theta", j));
  if (plant_.in != pin || plant_.par != ppar || plant_.out != pout)
    throw BadInput(fmt::format("plant {} has slots in {} par {} out {}; problem {} needs in {} par {} out {}", plant_.name,
                               list(plant_.in), list(plant_.par), list(plant_.out), pb_.name, list(pin), list(ppar),
                               list(pout)));
  // The controller: spec section 5.
  const auto cin = controller_inputs(n, p), cpar = controller_parameters(n, p, pb_.damping);
  if (ctl_.in != cin || ctl_.par != cpar)
    throw BadInput(fmt::format("--controller {} has slots in {} par {}; problem {} (damping {}) needs in {} par {}",
                               ctl_.name, list(ctl_.in), list(ctl_.par), pb_.name, pb_.damping, list(cin), list(cpar)));
  if (static_cast<int>(ctl_.out.size()) > kMaxSlots) throw BadInput("--controller: too many outputs");
  try {
    u_ = ctl_.out_slot("u");
    for (int j = 1; j <= p; ++j) th_dot_.push_back(ctl_.out_slot(slot("theta_hat_dot", j)));
    for (int i = 1; i <= n; ++i) z_.push_back(ctl_.out_slot(slot("z", i)));
  } catch (const std::runtime_error& e) {
    throw BadInput(fmt::format("--controller {}: {}", ctl_.name, e.what()));
  }
  Gamma_inv_ = inverse_spd(gains_.Gamma, p);
  par_ = gains_.c;
  if (pb_.damping) par_.insert(par_.end(), gains_.kappa.begin(), gains_.kappa.end());
  par_.insert(par_.end(), gains_.Gamma.begin(), gains_.Gamma.end());
}

void Loop::control(const double* X, double t, double* yr, double* out) const {
  const int n = this->n(), p = this->p();
  double in[kMaxSlots];
  std::copy(X, X + n, in);
  ref_.eval(t, yr);
  std::copy(yr, yr + n + 1, in + n);
  std::copy(X + n, X + n + p, in + 2 * n + 1);
  ctl_.eval(in, par_.data(), out);
}

void Loop::rhs(const double* X, double t, double* dX) const {
  const int n = this->n(), p = this->p();
  double yr[kMaxSlots], out[kMaxSlots], pin[kMaxSlots];
  control(X, t, yr, out);
  std::copy(X, X + n, pin);
  pin[n] = out[u_];
  plant_.eval(pin, theta_.data(), dX);  // ẋ (spec section 1, the true θ)
  double q = 0;
  for (int i = 0; i < n; ++i) q += gains_.c[static_cast<std::size_t>(i)] * out[z_[static_cast<std::size_t>(i)]] * out[z_[static_cast<std::size_t>(i)]];
  for (int j = 0; j < p; ++j) dX[n + j] = out[th_dot_[static_cast<std::size_t>(j)]];  // θ̂̇ = Γ τ_n
  dX[n + p] = q;                                                                       // Q' = Σ c_i z_i²
}

void Loop::jacobian(const double* X, double t, double* J, double* dfdt) const {
  const int m = size();
  double Xp[kMaxSlots], fp[kMaxSlots], fm[kMaxSlots];
  std::copy(X, X + m, Xp);
  for (int k = 0; k < m; ++k) {
    const double h = 1e-6 * std::max(1.0, std::fabs(X[k]));
    Xp[k] = X[k] + h;
    rhs(Xp, t, fp);
    Xp[k] = X[k] - h;
    rhs(Xp, t, fm);
    Xp[k] = X[k];
    for (int i = 0; i < m; ++i) J[i * m + k] = (fp[i] - fm[i]) / (2 * h);
  }
  const double h = 1e-6 * std::max(1.0, std::fabs(t));
  rhs(X, t + h, fp);
  rhs(X, t - h, fm);
  for (int i = 0; i < m; ++i) dfdt[i] = (fp[i] - fm[i]) / (2 * h);
}

double Loop::lyapunov(const double* z, const double* theta_hat) const {
  const int n = this->n(), p = this->p();
  double V = 0;
  for (int i = 0; i < n; ++i) V += z[i] * z[i] / 2;
  for (int j = 0; j < p; ++j)
    for (int k = 0; k < p; ++k)
      V += (theta_[static_cast<std::size_t>(j)] - theta_hat[j]) * Gamma_inv_[static_cast<std::size_t>(j * p + k)] *
           (theta_[static_cast<std::size_t>(k)] - theta_hat[k]) / 2;
  return V;
}

Sample Loop::observe(const double* X, double t) const {
  const int n = this->n(), p = this->p();
  double yr[kMaxSlots], out[kMaxSlots];
  control(X, t, yr, out);
  Sample s;
  s.yr.assign(yr, yr + n + 1);
  for (int i = 0; i < n; ++i) s.z.push_back(out[z_[static_cast<std::size_t>(i)]]);
  for (int j = 0; j < p; ++j) s.theta_hat_dot.push_back(out[th_dot_[static_cast<std::size_t>(j)]]);
  s.u = out[u_];
  s.e = X[0] - yr[0];
  s.V = lyapunov(s.z.data(), X + n);
  return s;
}

}  // namespace tfgen::rt::strict

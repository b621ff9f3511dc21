// The firmware loop of issue 6 on the thesis's Chapter 5 plant, for the
// tests and the benchmarks (tests/embedded_test.cpp, bench/embedded_limits.cpp):
//   controller: a generated n = ρ = 3, a0 = 0 known step() (C or C++, float
//               or double), called once per period dt;
//   reference:  y_r = r / p(s)², p = s²/ω² + 2ξs/ω + 1, ξ = 0.7, ω = 4.9,
//               r = unit step, its phase vector (y_r, ..., y_r''') advanced by
//               one RK4 step per period in double (the runtime does the same);
//   plant:      b0 / (s (s² + a2 s + a1)), b0 = 1, a2 = 1, a0 = 0, observer
//               form as in the runtime, in double, RK4 substeps of at most
//               1e-4 s under the held u (zero-order hold).
// The controller sees y and y_r rounded to its scalar type; nothing else
// differs between a float and a double run. The tracking error and the
// recorded y are the plant's (double) y, never the rounded one.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace emb {

struct Setup {
  double a1 = 5.0;
  double kappa = 0.5;    // c_i = d_i = γ = κ, Γ = κ I (Chapter 5)
  double dt = 1e-3;      // control period
  double t_end = 20.0;
  double tail_from = 15.0;
  double bound = 1e6;    // |u| or |y| above this: diverged
  bool record = false;   // keep u(t_k), y(t_k) (the plant's y, double)
};

struct Run {
  bool finished = true;  // reached t_end bounded, every status OK
  int status = 0;        // the first status other than OK, or 0
  double t_stop = 0;     // time of the last period
  double tail = 0;       // max |y − y_r| over t ≥ tail_from (the plant's y, double)
  double e_inf = 0;      // max |y − y_r|
  double u_inf = 0;      // max |u|
  long steps = 0;
  std::vector<double> u, y;
};

// Chapter 5's parameters in the slot order of the n = ρ = 3, a0-known
// controller: k = 12, 48, 64 (K(s) = (s + 4)³), c, d, Γ (3×3), γ, sgn_b.
template <class T>
void ch5_params(T* par, double kappa) {
  const double k[3] = {12, 48, 64};
  for (int i = 0; i < 3; ++i) par[i] = static_cast<T>(k[i]);
  for (int i = 0; i < 3; ++i) par[3 + i] = par[6 + i] = static_cast<T>(kappa);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) par[9 + 3 * i + j] = static_cast<T>(i == j ? kappa : 0.0);
  par[18] = static_cast<T>(kappa);
  par[19] = static_cast<T>(1.0);
}

struct Reference {
  double d[4], x[4] = {0, 0, 0, 0};
  explicit Reference(double xi = 0.7, double w = 4.9) {
    const double a = 2 * xi * w, b = w * w;  // (s² + a s + b)²
    d[0] = b * b;
    d[1] = 2 * a * b;
    d[2] = a * a + 2 * b;
    d[3] = 2 * a;
  }
  void rate(const double* v, double r, double* dv) const {
    dv[0] = v[1];
    dv[1] = v[2];
    dv[2] = v[3];
    dv[3] = d[0] * (r - v[0]) - d[1] * v[1] - d[2] * v[2] - d[3] * v[3];
  }
  void step(double r, double h) {
    double k1[4], k2[4], k3[4], k4[4], v[4];
    rate(x, r, k1);
    for (int i = 0; i < 4; ++i) v[i] = x[i] + 0.5 * h * k1[i];
    rate(v, r, k2);
    for (int i = 0; i < 4; ++i) v[i] = x[i] + 0.5 * h * k2[i];
    rate(v, r, k3);
    for (int i = 0; i < 4; ++i) v[i] = x[i] + h * k3[i];
    rate(v, r, k4);
    for (int i = 0; i < 4; ++i) x[i] += h / 6 * (k1[i] + 2 * (k2[i] + k3[i]) + k4[i]);
  }
};

struct Plant {
  double a2 = 1, a1 = 5, a0 = 0, b0 = 1, x[3] = {0, 0, 0};
  void rate(const double* v, double u, double* dv) const {
    dv[0] = v[1] - a2 * v[0];
    dv[1] = v[2] - a1 * v[0];
    dv[2] = -a0 * v[0] + b0 * u;
  }
  void advance(double u, double dt) {
    const int n = std::max(1, static_cast<int>(std::ceil(dt / 1e-4 - 1e-9)));
    const double h = dt / n;
    double k1[3], k2[3], k3[3], k4[3], v[3];
    for (int s = 0; s < n; ++s) {
      rate(x, u, k1);
      for (int i = 0; i < 3; ++i) v[i] = x[i] + 0.5 * h * k1[i];
      rate(v, u, k2);
      for (int i = 0; i < 3; ++i) v[i] = x[i] + 0.5 * h * k2[i];
      rate(v, u, k3);
      for (int i = 0; i < 3; ++i) v[i] = x[i] + h * k3[i];
      rate(v, u, k4);
      for (int i = 0; i < 3; ++i) x[i] += h / 6 * (k1[i] + 2 * (k2[i] + k3[i]) + k4[i]);
    }
  }
};

// Runs the loop. `init(State&)` sets θ̂(0) = 0, ρ̂(0) = 1; `step(State&, T y,
// const T* yr, const T* par, T dt) -> T` is one period; `status(const
// State&) -> int` reads the state's status.
template <class T, class State, class Init, class Step, class Status>
Run run(const Setup& su, Init init, Step step, Status status, State& s) {
  Run r;
  Plant p;
  p.a1 = su.a1;
  Reference ref;
  T par[20];
  ch5_params(par, su.kappa);
  init(s);
  const long n = std::lround(su.t_end / su.dt);
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * su.dt;
    const T y = static_cast<T>(p.x[0]);
    T yr[4];
    for (int j = 0; j < 4; ++j) yr[j] = static_cast<T>(ref.x[j]);
    const T u = step(s, y, yr, par, static_cast<T>(su.dt));
    r.t_stop = t;
    r.steps = k + 1;
    const int st = status(s);
    // The plant's y in double, not the rounded y the controller sees: with
    // float, |float(y) − y_r| is 0 whenever y and y_r round to the same
    // float, which would show tracking below float's resolution.
    const double e = std::fabs(p.x[0] - ref.x[0]);
    if (st != 0 || !(std::fabs(static_cast<double>(u)) <= su.bound) || !(std::fabs(p.x[0]) <= su.bound)) {
      r.finished = false;
      r.status = st;
      return r;
    }
    r.e_inf = std::max(r.e_inf, e);
    r.u_inf = std::max(r.u_inf, std::fabs(static_cast<double>(u)));
    if (t >= su.tail_from - 1e-12) r.tail = std::max(r.tail, e);
    if (su.record) {
      r.u.push_back(static_cast<double>(u));
      r.y.push_back(p.x[0]);
    }
    if (k == n) break;
    p.advance(static_cast<double>(u), su.dt);
    ref.step(1.0, su.dt);
  }
  return r;
}

}  // namespace emb

#include "tfloop/poles.hpp"

#include "linalg/linalg.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tfgen::rt {

using nlohmann::json;

Poles closed_loop_poles(ClosedLoop& loop, const double* s, double t) {
  const int N = loop.size(), M = loop.int_z2();  // ∫|z|² is the last entry; drop its row and column
  std::vector<double> J(static_cast<std::size_t>(N * N)), dfdt(static_cast<std::size_t>(N));
  loop.jacobian(s, t, J.data(), dfdt.data());
  Eigen::MatrixXd A(M, M);
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < M; ++j) A(i, j) = J[static_cast<std::size_t>(i * N + j)];
  Poles p;
  if (!A.allFinite()) return p;
  const Eigen::VectorXcd ev = linalg::eigenvalues(A);
  for (int i = 0; i < M; ++i) p.push_back(ev[i]);
  std::sort(p.begin(), p.end(), [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag(); });
  return p;
}

std::complex<double> fastest(const Poles& p) {
  std::complex<double> f{0, 0};
  for (const auto& l : p)
    if (std::abs(l) > std::abs(f)) f = l;
  return f;
}

PoleRecorder::PoleRecorder(double t_end, double sample, int count)
    : every_(std::max<long long>(1, std::llround(std::ceil(t_end / sample / count)))) {}

void PoleRecorder::note(const Poles& p, double t) {
  const auto f = fastest(p);
  if (std::abs(f) > std::abs(fastest_)) fastest_ = f, t_fastest_ = t;
}

void PoleRecorder::observe(ClosedLoop& loop, const double* s, double t) {
  if (k_++ % every_ != 0) return;
  const Poles p = closed_loop_poles(loop, s, t);
  if (p.empty()) return;
  states_.emplace_back(t, std::vector<double>(s, s + loop.size()));
  note(p, t);
  double slowest = -INFINITY;
  for (const auto& l : p) slowest = std::max(slowest, l.real());
  const auto f = fastest(p);
  along_.push_back({{"t", t}, {"fastest", {f.real(), f.imag()}}, {"max_real_part", slowest}});
}

void PoleRecorder::finish(ClosedLoop& loop, const double* s, double t) {
  final_ = closed_loop_poles(loop, s, t);
  t_final_ = t;
  note(final_, t);
}

json PoleRecorder::to_json() const {
  json fin = json::array();
  for (const auto& l : final_) fin.push_back({l.real(), l.imag()});
  return {{"final", {{"t", t_final_}, {"poles", fin}}},
          {"fastest", {{"t", t_fastest_}, {"pole", {fastest_.real(), fastest_.imag()}}, {"abs", std::abs(fastest_)}}},
          {"along", along_},
          {"note", "eigenvalues of the closed loop's Jacobian (without the quadrature of |z|^2), [re, im] in 1/s"}};
}

namespace {

const char* stiffness_advice(bool stiff_method) {
  return stiff_method ? "the stiff method too is held here: smaller gains or slower filter poles (--k)"
                      : "try --integrator rosenbrock, or smaller gains";
}

}  // namespace

std::string stiffness_line(ClosedLoop& loop, const double* s, double t, double h, const std::string& why,
                           bool stiff_method) {
  const auto f = fastest(closed_loop_poles(loop, s, t));
  if (!(std::abs(f) > 0)) return fmt::format("{} at t = {:.6g} s (step size {:.3g} s)", why, t, h);
  return fmt::format("{} at t = {:.6g} s: a pole at {:.3g}{:+.3g}i 1/s holds the step ({:.3g} s); {}", why, t,
                     f.real(), f.imag(), h, stiffness_advice(stiff_method));
}

std::string stiffness_diagnosis(ClosedLoop& loop, const double* s, double t, double h, const std::string& why,
                                bool stiff_method) {
  const char* advice = stiffness_advice(stiff_method);
  const Poles p = closed_loop_poles(loop, s, t);
  const auto f = fastest(p);
  const double a = std::abs(f);
  if (!(a > 0)) return fmt::format("{} at t = {:.6g} s (step size {:.3g} s)", why, t, h);
  return fmt::format(
      "{} at t = {:.6g} s, step size {:.3g} s: the closed loop has a pole at {:.3g}{:+.3g}i 1/s there "
      "(|lambda| h = {:.3g}); an explicit method needs h < {:.3g} s, a firmware step_rk4 a sampling period "
      "below {:.3g} s (step_euler {:.3g} s); {} (docs/runtime.md)",
      why, t, h, f.real(), f.imag(), a * h, kDopri5Limit / a, kRk4Limit / a, kEulerLimit / a, advice);
}

}  // namespace tfgen::rt

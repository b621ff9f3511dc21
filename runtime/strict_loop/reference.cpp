#include "strict_loop/reference.hpp"

#include "sim/parse.hpp"

#include <fmt/format.h>

#include <cmath>

namespace tfgen::rt::strict {

namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

const char* kForms = "step:A,T, sin:A,w[,phase] or a sum sin:A1,w1+sin:A2,w2";

std::vector<double> numbers(const std::string& list, const std::string& item) {
  std::vector<double> v;
  for (const std::string& s : split(list, ',')) v.push_back(parse_number(s, "--reference '" + item + "'"));
  return v;
}

double binomial(int q, int j) {
  double b = 1;
  for (int k = 1; k <= j; ++k) b = b * (q - j + k) / k;
  return b;
}

}  // namespace

Reference::Reference(const std::string& text, int n) : text_(text), n_(n) {
  if (text.rfind("step:", 0) == 0) {
    const auto v = numbers(text.substr(5), text);
    if (v.size() != 2) throw BadInput(fmt::format("--reference '{}': step takes A,T ({})", text, kForms));
    if (!(v[1] > 0)) throw BadInput(fmt::format("--reference '{}': the filter's time constant T must be > 0", text));
    is_step_ = true, A_ = v[0], T_ = v[1];
    return;
  }
  if (text.empty()) throw BadInput(fmt::format("--reference: empty (give {})", kForms));
  for (const std::string& term : split(text, '+')) {
    if (term.rfind("sin:", 0) != 0) throw BadInput(fmt::format("--reference '{}': '{}' is not {}", text, term, kForms));
    const auto v = numbers(term.substr(4), term);
    if (v.size() != 2 && v.size() != 3)
      throw BadInput(fmt::format("--reference '{}': sin takes A,w or A,w,phase ({})", text, kForms));
    sines_.push_back({v[0], v[1], v.size() == 3 ? v[2] : 0.0});
  }
}

void Reference::eval(double t, double* yr) const {
  if (is_step_) return step(t, yr);
  for (int k = 0; k <= n_; ++k) yr[k] = 0;
  for (const Sine& s : sines_) {
    double wk = 1;  // w^k: d^k/dt^k sin(w t + φ) = w^k sin(w t + φ + k π/2)
    for (int k = 0; k <= n_; ++k, wk *= s.w) yr[k] += s.A * wk * std::sin(s.w * t + s.phase + k * kPi / 2);
  }
}

// A through (1/(T s + 1))^m, m = n + 1: y = A (1 − e^{−t/T} Σ_{j<m} (t/T)^j / j!),
// y' = A g(t) / (T^m (m−1)!) with g = t^{m−1} e^{−t/T}, and y^(k) from
// g^(k−1) by Leibniz: g^(q) = Σ_j C(q, j) (m−1)!/(m−1−j)! t^{m−1−j} (−1/T)^{q−j} e^{−t/T}.
void Reference::step(double t, double* yr) const {
  const int m = n_ + 1;
  for (int k = 0; k <= n_; ++k) yr[k] = 0;
  if (t <= 0) return;
  const double e = std::exp(-t / T_), s = t / T_;
  double sum = 0, term = 1, fact = 1;  // fact = (m−1)!
  for (int j = 0; j < m; ++j, term *= s / j) sum += term;
  for (int j = 1; j < m; ++j) fact *= j;
  yr[0] = A_ * (1 - e * sum);
  const double scale = A_ / (std::pow(T_, m) * fact);
  for (int k = 1; k <= n_; ++k) {
    const int q = k - 1;
    double g = 0, falling = 1;  // falling = (m−1)!/(m−1−j)!
    for (int j = 0; j <= q && j <= m - 1; ++j) {
      g += binomial(q, j) * falling * std::pow(t, m - 1 - j) * std::pow(-1 / T_, q - j);
      falling *= m - 1 - j;
    }
    yr[k] = scale * g * e;
  }
}

}  // namespace tfgen::rt::strict

#include "state/roa.hpp"

#include "sim/poly.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace tfgen::rt::state {

double RoaSet::value(const double* x, const double* p, double* bound) const {
  double v = 0, abs_sum = 0;
  int deg = 0;
  for (const RoaTerm& t : V) {
    double m = t.c;
    int d = 0;
    for (std::size_t k = 0; k < t.e.size(); ++k)
      for (int r = 0; r < t.e[k]; ++r, ++d) m *= static_cast<int>(k) < n ? x[k] : p[k - static_cast<std::size_t>(n)];
    v += m, abs_sum += std::fabs(m), deg = std::max(deg, d);
  }
  // Each term is deg products, the sum |V| - 1 additions: at most (deg + |V| + 1) eps sum |term|.
  if (bound) *bound = (deg + static_cast<double>(V.size()) + 1) * std::numeric_limits<double>::epsilon() * abs_sum;
  return v;
}

// The homogeneous parts of V in x at (x, p): V(t x, p) = sum_k h[k] t^k; abs_sum and deg as in value().
std::vector<double> RoaSet::along_ray(const double* x, const double* p, double& err) const {
  std::vector<double> h;
  double abs_sum = 0;
  int deg = 0;
  for (const RoaTerm& t : V) {
    double m = t.c;
    int dx = 0, d = 0;
    for (std::size_t k = 0; k < t.e.size(); ++k)
      for (int r = 0; r < t.e[k]; ++r, ++d) {
        const bool state = static_cast<int>(k) < n;
        m *= state ? x[k] : p[k - static_cast<std::size_t>(n)];
        dx += state;
      }
    if (h.size() <= static_cast<std::size_t>(dx)) h.resize(static_cast<std::size_t>(dx) + 1, 0.0);
    h[static_cast<std::size_t>(dx)] += m, abs_sum += std::fabs(m), deg = std::max(deg, d);
  }
  // For t in [0, 1] every term of V(t x, p) is at most |term| in size: the bound of value() holds on the segment.
  err = (deg + static_cast<double>(V.size()) + 3) * std::numeric_limits<double>::epsilon() * abs_sum;
  return h;
}

// The certificate covers the connected component of {V < gamma} that holds the origin
// (spec region-of-attraction.md section 2); x is in it when the segment from 0 to x is
// in {V < gamma}: max over t in [0, 1] of V(t x, p), at t = 0, 1 and at the critical
// points of the polynomial in t (the real parts of every root of its derivative, which
// can only raise the maximum), plus the rounding bound, is below gamma.
bool RoaSet::inside(const double* x, const double* p, double t_max) const {
  double err = 0;
  const std::vector<double> h = along_ray(x, p, err);
  auto at = [&](double t) {
    double v = 0;
    for (std::size_t k = h.size(); k-- > 0;) v = v * t + h[k];
    return v;
  };
  double vmax = std::max(at(0), at(t_max));
  Poly dp;  // d/dt, highest power first, leading zeros dropped
  for (std::size_t k = h.size(); k-- > 1;)
    if (!dp.empty() || h[k] != 0) dp.push_back(static_cast<double>(k) * h[k]);
  if (dp.size() > 1)
    for (const auto& r : poly_roots(dp))
      if (r.real() > 0 && r.real() < t_max) vmax = std::max(vmax, at(r.real()));
  return vmax + err < gamma;
}

double RoaCount::coverage() const {
  return converged > 0 ? static_cast<double>(inside_converged) / static_cast<double>(converged)
                       : std::numeric_limits<double>::quiet_NaN();
}

RoaCount roa_count(const RoaSet& set, const BasinResult& basin, const std::vector<double>& p) {
  RoaCount c;
  for (std::size_t k = 0; k < basin.samples.size(); ++k) {
    const BasinSample& s = basin.samples[k];
    const bool conv = s.stats.outcome == Outcome::Converged;
    c.converged += conv;
    if (!set.inside(s.x0.data(), p.data())) continue;
    ++c.inside;
    if (conv) ++c.inside_converged;
    else c.failed.push_back(static_cast<long long>(k));
  }
  return c;
}

namespace {

struct Pt {
  double a, b;
};

// Where V - gamma changes sign on the edge u-v (linear interpolation).
Pt crossing(Pt u, Pt v, double fu, double fv) {
  const double t = fu / (fu - fv);
  return {u.a + t * (v.a - u.a), u.b + t * (v.b - u.b)};
}

}  // namespace

std::string roa_curve(const RoaSet& set, const std::vector<std::string>& names, const std::vector<double>& base,
                      const std::vector<double>& p, int i, int j, double lo_i, double hi_i, double lo_j, double hi_j,
                      int cells) {
  const int N = cells + 1;
  std::vector<double> f(static_cast<std::size_t>(N * N)), x = base;
  auto at = [&](int a, int b) { return Pt{lo_i + (hi_i - lo_i) * a / cells, lo_j + (hi_j - lo_j) * b / cells}; };
  for (int a = 0; a < N; ++a)
    for (int b = 0; b < N; ++b) {
      const Pt q = at(a, b);
      x[static_cast<std::size_t>(i)] = q.a, x[static_cast<std::size_t>(j)] = q.b;
      f[static_cast<std::size_t>(a * N + b)] = set.value(x.data(), p.data()) - set.gamma;
    }
  std::string out = names[static_cast<std::size_t>(i)] + "," + names[static_cast<std::size_t>(j)] + "\n";
  // A segment of the boundary of the component around 0: its midpoint m has [0, 0.98 m] inside.
  auto segment = [&](Pt u, Pt v) {
    x[static_cast<std::size_t>(i)] = (u.a + v.a) / 2, x[static_cast<std::size_t>(j)] = (u.b + v.b) / 2;
    if (set.inside(x.data(), p.data(), 0.98)) out += fmt::format("{},{}\n{},{}\n\n", u.a, u.b, v.a, v.b);
  };
  for (int a = 0; a < cells; ++a)
    for (int b = 0; b < cells; ++b) {
      const Pt c[4] = {at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)};
      const double v[4] = {f[static_cast<std::size_t>(a * N + b)], f[static_cast<std::size_t>((a + 1) * N + b)],
                           f[static_cast<std::size_t>((a + 1) * N + b + 1)], f[static_cast<std::size_t>(a * N + b + 1)]};
      Pt e[4] = {};
      bool has[4] = {};
      int count = 0;
      for (int k = 0; k < 4; ++k) {  // edge k joins corners k and k + 1
        const int l = (k + 1) % 4;
        has[k] = (v[k] < 0) != (v[l] < 0);
        if (has[k]) e[k] = crossing(c[k], c[l], v[k], v[l]), ++count;
      }
      if (count == 2) {
        int first = -1;
        for (int k = 0; k < 4; ++k)
          if (has[k]) {
            if (first < 0) first = k;
            else segment(e[first], e[k]);
          }
      } else if (count == 4) {  // a saddle cell: the centre's sign decides which corners the curve cuts off
        const bool centre_like_0 = ((v[0] + v[1] + v[2] + v[3]) < 0) == (v[0] < 0);
        if (centre_like_0) segment(e[0], e[1]), segment(e[2], e[3]);
        else segment(e[3], e[0]), segment(e[1], e[2]);
      }
    }
  return out;
}

}  // namespace tfgen::rt::state

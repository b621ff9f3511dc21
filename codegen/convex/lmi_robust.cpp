// The parameter box of a problem (7.5) for robust LMI designs (spec 2.1):
// its vertices, a grid, and whether A(p), B(p) are affine in p (then the
// vertices decide quadratic stability on the whole box).
#include "convex/lmi_design.hpp"

#include "convex/convex.hpp"
#include "emit/numbers.hpp"

namespace tfgen::convex {

Plant plant_at(const Problem& pr, const std::vector<Rational>& p) { return {p, linearize_at(pr, p)}; }

std::vector<std::vector<Rational>> box_grid(const Problem& pr, int per_axis) {
  std::vector<std::vector<Rational>> out{{}};
  for (const auto& q : pr.parameters) {
    std::vector<std::vector<Rational>> next;
    for (const auto& head : out)
      for (int k = 0; k < per_axis; ++k) {
        auto p = head;
        p.push_back(per_axis == 1 ? (q.lo + q.hi) / 2 : q.lo + (q.hi - q.lo) * k / (per_axis - 1));
        next.push_back(p);
      }
    out = next;
  }
  return out;
}

std::vector<std::vector<Rational>> box_vertices(const Problem& pr) { return box_grid(pr, 2); }

// Every second derivative in p of every entry of the Jacobians at x = 0 is 0.
bool affine_in_p(const Problem& pr) {
  if (pr.lmi.A || pr.q() == 0) return true;
  GiNaC::exmap at;
  for (const auto& s : pr.x) at[s] = 0;
  std::vector<GiNaC::ex> entries;
  for (std::size_t i = 0; i < pr.n(); ++i) {
    for (std::size_t j = 0; j < pr.n(); ++j) entries.push_back((pr.f[i].diff(pr.x[j]) / pr.h).subs(at));
    for (std::size_t k = 0; k < pr.m(); ++k) entries.push_back((pr.g[i][k] / pr.h).subs(at));
  }
  for (const auto& e : entries)
    for (const auto& a : pr.p)
      for (const auto& b : pr.p)
        if (!GiNaC::normal(e.diff(a).diff(b)).is_zero()) return false;
  return true;
}

}  // namespace tfgen::convex

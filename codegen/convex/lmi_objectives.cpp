// The designs of spec 2.1 as one SDP each (lmi_program.hpp): the blocks of
// the objective, the decay and the regions at every plant (the box's
// vertices with --robust), the input bound; in time scaled by sigma
// (A~ = A/sigma, B~ = B/sigma, Bw~ = Bw/sigma: Q, L and K unchanged).
#include "convex/lmi_design.hpp"

#include "convex/convex.hpp"
#include "convex/lmi_program.hpp"
#include "emit/numbers.hpp"
#include "linalg/linalg.hpp"

#include <cln/real.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tfgen::convex {
namespace {

using Eigen::MatrixXd;
constexpr double kEps = 1e-7;        // the margin of a strict inequality (scaled problem)
// min-gain: Q <= qmax I, qmax the first of these with a solution (the condition number allowed to Q;
// a larger one for a faster decay).
constexpr double kQmax[] = {1e3, 1e6, 1e9};

struct ScaledPlants {
  std::vector<MatrixXd> A, B;  // per plant, divided by sigma
  MatrixXd Bw, C, D;
  double sigma = 1;
};

MatrixXd I_(int n) { return MatrixXd::Identity(n, n); }
MatrixXd sym(const MatrixXd& X) { return X + X.transpose(); }

// Strict: X - margin I >= 0, the margin a variable t (feasibility) or kEps.
MatrixXd strict(const MatrixXd& X, const LmiVars& v, bool feasibility) {
  return X - (feasibility ? v.s(0) : kEps) * I_(static_cast<int>(X.rows()));
}

// The decay and the regions (Chilali-Gahinet) at one plant, M = AQ + BL.
void add_regions(LmiProgram& pg, const MatrixXd& A, const MatrixXd& B, const DesignOptions& o, double sigma, bool fz) {
  const auto M = [A, B](const LmiVars& v) -> MatrixXd { return A * v.Q + B * v.L; };
  const double lambda = cln::double_approx(o.decay) / sigma;
  pg.blocks.push_back({[=](const LmiVars& v) { return strict(-(sym(M(v)) + 2 * lambda * v.Q), v, fz); }, "decay"});
  for (const auto& g : o.regions) {
    const double a = g.a / sigma, q = g.q / sigma, r = g.r / sigma, s = std::sin(g.theta), c = std::cos(g.theta);
    if (g.kind == Region::HalfPlane)
      pg.blocks.push_back({[=](const LmiVars& v) { return strict(-(sym(M(v)) + 2 * a * v.Q), v, fz); }, g.text});
    else if (g.kind == Region::Disk)
      pg.blocks.push_back({[=](const LmiVars& v) {
                             const int n = static_cast<int>(v.Q.rows());
                             MatrixXd X(2 * n, 2 * n);
                             X << -r * v.Q, q * v.Q + M(v), q * v.Q + M(v).transpose(), -r * v.Q;
                             return strict(-X, v, fz);
                           }, g.text});
    else
      pg.blocks.push_back({[=](const LmiVars& v) {
                             const int n = static_cast<int>(v.Q.rows());
                             const MatrixXd Mv = M(v);
                             MatrixXd X(2 * n, 2 * n);
                             X << s * sym(Mv), c * (Mv - Mv.transpose()), c * (Mv.transpose() - Mv), s * sym(Mv);
                             return strict(-X, v, fz);
                           }, g.text});
  }
}

// H2 (first block per plant) and H-infinity blocks of spec 2.1.
void add_performance(LmiProgram& pg, const ScaledPlants& sc, const DesignOptions& o) {
  const MatrixXd Bw = sc.Bw, C = sc.C, D = sc.D;
  const int nw = static_cast<int>(Bw.cols()), nz = static_cast<int>(C.rows());
  const auto Z = [C, D](const LmiVars& v) -> MatrixXd { return C * v.Q + D * v.L; };
  for (std::size_t k = 0; k < sc.A.size(); ++k) {
    const MatrixXd A = sc.A[k], B = sc.B[k];
    if (o.objective == Objective::H2) {
      pg.blocks.push_back({[=](const LmiVars& v) {
                             return strict(-(sym(A * v.Q + B * v.L) + Bw * Bw.transpose()), v, false);
                           }, "h2"});
    } else {
      pg.blocks.push_back({[=](const LmiVars& v) {
                             const int n = static_cast<int>(v.Q.rows());
                             MatrixXd X = MatrixXd::Zero(n + nw + nz, n + nw + nz);
                             X.block(0, 0, n, n) = sym(A * v.Q + B * v.L);
                             X.block(0, n, n, nw) = Bw, X.block(n, 0, nw, n) = Bw.transpose();
                             X.block(0, n + nw, n, nz) = Z(v).transpose(), X.block(n + nw, 0, nz, n) = Z(v);
                             X.block(n, n, nw, nw) = -v.s(0) * I_(nw);
                             X.block(n + nw, n + nw, nz, nz) = -v.s(0) * I_(nz);
                             return strict(-X, v, false);
                           }, "hinf"});
    }
  }
  if (o.objective == Objective::H2)
    pg.blocks.push_back({[=](const LmiVars& v) {
                           const int n = static_cast<int>(v.Q.rows());
                           MatrixXd X(nz + n, nz + n);
                           X << v.W, Z(v), Z(v).transpose(), v.Q;
                           return X;
                         }, "h2 trace"});
}

// |u_i| <= U on {x' Q^-1 x <= 1} and x0 inside (spec 2.1).
void add_input_bound(LmiProgram& pg, const DesignOptions& o) {
  const Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(o.x0.data(), static_cast<int>(o.x0.size()));
  pg.blocks.push_back({[=](const LmiVars& v) {
                         const int n = static_cast<int>(v.Q.rows());
                         MatrixXd X(1 + n, 1 + n);
                         X << MatrixXd::Ones(1, 1), x0.transpose(), x0, v.Q;
                         return X;
                       }, "x0"});
  for (int i = 0; i < pg.m; ++i)
    pg.blocks.push_back({[=](const LmiVars& v) {
                           const int n = static_cast<int>(v.Q.rows());
                           MatrixXd X(n + 1, n + 1);
                           X << v.Q, v.L.row(i).transpose(), v.L.row(i), o.umax * o.umax * MatrixXd::Ones(1, 1);
                           return X;
                         }, "umax"});
}

// The gain block of min-gain: spec 2.1's [[kappa I, L], [L^T, I]] (||L||^2 = ||K Q||^2 <= kappa) or
// [[kappa I, L], [L^T, Q]] (K Q K^T <= kappa I): with Q >= I both give ||K||^2 <= kappa; the second
// is tighter by up to cond Q, which a decay needs large (docs/convex.md "LMI designs").
enum class GainBlock { L, KQK };

LmiProgram program(const ScaledPlants& sc, const DesignOptions& o, int n, int m, double qmax, GainBlock gb = GainBlock::L) {
  LmiProgram pg;
  pg.n = n, pg.m = m;
  const bool fz = o.objective == Objective::Feasibility, bounded = o.umax > 0;
  pg.ns = o.objective == Objective::H2 ? 0 : 1;  // t, kappa or gamma
  pg.nw = o.objective == Objective::H2 ? static_cast<int>(sc.C.rows()) : 0;
  if (fz) {  // max t: Q >= tI, Q <= I (or t <= 1 with the input bound, which fixes the scale of Q)
    pg.blocks.push_back({[](const LmiVars& v) { return MatrixXd(v.Q - v.s(0) * I_(v.Q.rows())); }, "Q >= tI"});
    if (bounded) pg.blocks.push_back({[](const LmiVars& v) { return MatrixXd(MatrixXd::Ones(1, 1) - v.s.head(1)); }, "t <= 1"});
    else pg.blocks.push_back({[](const LmiVars& v) { return MatrixXd(I_(v.Q.rows()) - v.Q); }, "Q <= I"});
    pg.objective = [](const LmiVars& v) { return -v.s(0); };
  } else {  // Q >= I normalises the gain design; Q >= eps I otherwise
    const double floor = o.objective == Objective::MinGain && !bounded ? 1 : kEps;
    pg.blocks.push_back({[=](const LmiVars& v) { return MatrixXd(v.Q - floor * I_(v.Q.rows())); }, "Q normalised"});
    // Q <= kQmax I: the infimum of ||L|| can lie at Q unbounded (a direction K need not act on); the cap
    // keeps the optimum attained and the SDP well posed.
    double x0sq = 0;
    for (double x : o.x0) x0sq += x * x;
    const double cap = qmax * std::max(1.0, x0sq);  // the scale of Q: I, or x0 x0^T with the input bound
    if (o.objective == Objective::MinGain)
      pg.blocks.push_back({[=](const LmiVars& v) { return MatrixXd(cap * I_(v.Q.rows()) - v.Q); }, "Q capped"});
  }
  for (std::size_t k = 0; k < sc.A.size(); ++k) add_regions(pg, sc.A[k], sc.B[k], o, sc.sigma, fz);
  if (o.objective == Objective::MinGain) {
    const bool kqk = gb == GainBlock::KQK;
    pg.blocks.push_back({[kqk](const LmiVars& v) {
                           const int n = static_cast<int>(v.Q.rows()), m = static_cast<int>(v.L.rows());
                           MatrixXd X(m + n, m + n);
                           X << v.s(0) * I_(m), v.L, v.L.transpose(), kqk ? v.Q : I_(n);
                           return X;
                         }, "gain"});
    pg.objective = [](const LmiVars& v) { return v.s(0); };
  }
  if (o.objective == Objective::H2 || o.objective == Objective::Hinf) add_performance(pg, sc, o);
  if (o.objective == Objective::H2) pg.objective = [](const LmiVars& v) { return v.W.trace(); };
  if (o.objective == Objective::Hinf) pg.objective = [](const LmiVars& v) { return v.s(0); };
  if (bounded) add_input_bound(pg, o);
  return pg;
}

std::string tried(const DesignOptions& o, std::size_t plants, const std::string& size) {
  std::string s = fmt::format("objective {}, decay {}", objective_name(o.objective), rat_str(o.decay));
  for (const auto& g : o.regions) s += ", region " + g.text;
  if (o.robust) s += fmt::format(", {} vertices of the box", plants);
  if (o.umax > 0) s += fmt::format(", |u| <= {} on the ellipsoid through x0", o.umax);
  return s + "; " + size;
}

void fail(DesignResult& r, const std::string& why) {
  if (r.ok) r.ok = false, r.why = why;
}

// Everything after the solve, without the solver (spec 2.1).
void check_design(const Problem& pr, const DesignOptions& o, DesignResult& r) {
  const MatrixXd &K = r.base.K, &P = r.base.P;
  r.centre = check_vertex({{}, r.base.lin}, K, P, o);
  r.base.check = r.centre.lyap;
  r.base.check.norm_K = linalg::largest_singular_value(K);
  r.affine = affine_in_p(pr);
  if (pr.q() > 0) {
    for (const auto& p : box_vertices(pr)) r.vertices.push_back(check_vertex(plant_at(pr, p), K, P, o));
    const int per_axis = std::clamp(static_cast<int>(std::pow(729.0, 1.0 / static_cast<double>(pr.q()))), 2, 9);
    for (const auto& p : box_grid(pr, per_axis)) r.grid.push_back(check_vertex(plant_at(pr, p), K, MatrixXd(), o));
  }
  r.ok = true;
  if (!r.centre.lyap.ok) fail(r, "at the centre: " + r.centre.lyap.why);
  if (!r.centre.in_regions) fail(r, "at the centre: a closed-loop pole outside the decay half-plane or a region");
  if (o.robust) {
    for (const auto& v : r.vertices) {
      if (!v.lyap.ok) fail(r, "at a vertex: " + v.lyap.why);
      if (!v.in_regions) fail(r, "at a vertex: a closed-loop pole outside the decay half-plane or a region");
    }
    for (const auto& v : r.grid)
      if (!v.in_regions) fail(r, "on the grid of the box: a closed-loop pole outside the decay half-plane or a region");
  }
  if (pr.performance && (o.objective == Objective::H2 || o.objective == Objective::Hinf)) {
    const MatrixXd Bw = eigen_of(pr.performance->Bw), Cz = eigen_of(pr.performance->C) + eigen_of(pr.performance->D) * K;
    std::vector<Linear> at{r.base.lin};
    if (o.robust) at.clear();
    if (o.robust) for (const auto& p : box_vertices(pr)) at.push_back(linearize_at(pr, p));
    for (const auto& l : at) {
      const MatrixXd Acl = eigen_of(l.A) + eigen_of(l.B) * K;
      if (o.objective == Objective::H2) r.h2 = std::max(r.h2, h2_norm(Acl, Bw, Cz));
      else r.hinf = std::max(r.hinf, hinf_norm(Acl, Bw, Cz));
    }
    const double got = o.objective == Objective::H2 ? r.h2 : r.hinf;
    if (!(got <= r.bound * (1 + 1e-6))) fail(r, fmt::format("the closed loop's norm {:.8g} exceeds the LMI's bound {:.8g}", got, r.bound));
  }
  if (o.umax > 0) {  // max of |K_i x| on x'Px <= 1 is sqrt(K_i P^-1 K_i^T)
    const MatrixXd Q = P.inverse();
    for (int i = 0; i < K.rows(); ++i) r.u_peak = std::max(r.u_peak, std::sqrt((K.row(i) * Q * K.row(i).transpose())(0)));
    const Eigen::VectorXd x0 = Eigen::Map<const Eigen::VectorXd>(o.x0.data(), static_cast<int>(o.x0.size()));
    r.x0_level = x0.dot(P * x0);
    if (!(r.u_peak <= o.umax * (1 + 1e-6))) fail(r, fmt::format("max |u| on the ellipsoid {:.8g} exceeds --umax", r.u_peak));
    if (!(r.x0_level <= 1 + 1e-6)) fail(r, fmt::format("x0'Px0 = {:.8g} > 1: x0 outside the ellipsoid", r.x0_level));
  }
}

}  // namespace

DesignResult design_lmi(const Problem& pr, const DesignOptions& o) {
  DesignResult r;
  const int n = static_cast<int>(pr.n()), m = static_cast<int>(pr.m());
  std::vector<Plant> plants;
  if (o.robust)
    for (const auto& p : box_vertices(pr)) plants.push_back(plant_at(pr, p));
  else
    plants.push_back({{}, linearize(pr)});
  ScaledPlants sc;
  double scale = cln::double_approx(o.decay);
  for (const auto& g : o.regions) scale = std::max({scale, g.a, std::abs(g.q) + g.r});
  double data = 0;
  for (const auto& pl : plants) data = std::max(data, eigen_of(pl.lin.A).norm() + eigen_of(pl.lin.B).norm());
  if (!std::isfinite(data)) throw InputError("lmi: the linearisation at the origin is not finite");
  sc.sigma = std::max(1.0, scale + data);
  for (const auto& pl : plants) sc.A.push_back(eigen_of(pl.lin.A) / sc.sigma), sc.B.push_back(eigen_of(pl.lin.B) / sc.sigma);
  if (pr.performance) {
    sc.Bw = eigen_of(pr.performance->Bw) / sc.sigma;
    sc.C = eigen_of(pr.performance->C), sc.D = eigen_of(pr.performance->D);
  }
  LmiResult& b = r.base;
  b.lin = plants.front().lin;
  if (o.robust) b.lin = linearize(pr);
  b.decay = o.decay;
  LmiProgram pg;
  std::string caps;
  // min-gain (docs/convex.md "LMI designs"): with a decay, K Q K^T <= kappa I at each cap of Q, then spec
  // 2.1's ||L||^2 <= kappa at each; at decay 0 the other way round (K Q K^T's infimum lies on the axis)
  const bool second = o.objective == Objective::MinGain && o.umax == 0;
  const bool kqk_first = second && cln::plusp(certified_decay(o));
  const GainBlock first = kqk_first ? GainBlock::KQK : GainBlock::L, then = kqk_first ? GainBlock::L : GainBlock::KQK;
  for (const GainBlock gb : {first, then}) {
    if (gb == then && (!second || solved(b.sdp.status))) break;
    if (o.objective == Objective::MinGain)
      caps += fmt::format("{}{} for c = ", gb == first ? "" : "; then ",
                          gb == GainBlock::KQK ? "K Q K' <= kappa I, Q <= c I" : "||L||^2 <= kappa, Q <= c I");
    for (std::size_t k = 0; k < std::size(kQmax); ++k) {
      pg = program(sc, o, n, m, kQmax[k], gb);
      const Sdp s = pg.sdp();
      b.sizes = size_text(s);
      b.sdp = solve_sdp(s);
      caps += fmt::format("{}{:g}", k == 0 ? "" : ", ", kQmax[k]);
      r.gain_kqk = gb == GainBlock::KQK && solved(b.sdp.status);
      if (solved(b.sdp.status) || o.objective != Objective::MinGain) break;
    }
  }
  if (o.objective == Objective::MinGain) b.sizes = caps + "; " + b.sizes;
  if (!solved(b.sdp.status))
    throw NotEstablished(fmt::format("lmi: no state feedback found: the SDP solver reports {} (no proof that none "
                                     "exists; tried {})", status_text(b.sdp.status), tried(o, plants.size(), b.sizes)));
  const LmiVars v = pg.values(b.sdp.y);
  if (o.objective == Objective::Feasibility && !(v.s(0) > kMinMargin))
    throw NotEstablished(fmt::format("lmi: no state feedback found (largest margin {:.3g}; CSDP's margin is no proof "
                                     "that none exists; {})", v.s(0), tried(o, plants.size(), b.sizes)));
  b.margin = o.objective == Objective::Feasibility ? v.s(0) : kEps;
  b.Q = v.Q, b.L = v.L;
  b.P = v.Q.inverse();
  b.P = ((b.P + b.P.transpose()) / 2).eval();
  b.K = v.L * b.P;
  r.bound = o.objective == Objective::MinGain ? std::sqrt(std::max(0.0, v.s(0)))
            : o.objective == Objective::H2    ? std::sqrt(std::max(0.0, sc.sigma * v.W.trace()))
            : o.objective == Objective::Hinf  ? v.s(0)
                                              : 0;
  check_design(pr, o, r);
  return r;
}

}  // namespace tfgen::convex

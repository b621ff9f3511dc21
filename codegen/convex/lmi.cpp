#include "convex/lmi.hpp"

#include "convex/convex.hpp"
#include "linalg/linalg.hpp"

#include "emit/numbers.hpp"

#include <fmt/format.h>

#include <cln/float.h>
#include <cln/real.h>

#include <algorithm>
#include <cmath>

namespace tfgen::convex {
namespace {

// num / den at `at`, a Jacobian entry at the origin, as an exact rational
// (rounded to a double when it is not rational, e.g. sin(1)).
Rational to_rational(const GiNaC::ex& num, const GiNaC::ex& den, const GiNaC::exmap& at, const std::string& what) {
  double x = 0;
  try {
    const GiNaC::ex v = GiNaC::normal(num.subs(at) / den.subs(at));
    if (GiNaC::is_a<GiNaC::numeric>(v) && GiNaC::ex_to<GiNaC::numeric>(v).is_rational())
      return cln::the<cln::cl_RA>(GiNaC::ex_to<GiNaC::numeric>(v).to_cl_N());
    const GiNaC::ex d = GiNaC::evalf(v);
    if (!GiNaC::is_a<GiNaC::numeric>(d) || !GiNaC::ex_to<GiNaC::numeric>(d).is_real())
      throw InputError(what + ": the linearisation at the origin is not a real number");
    x = GiNaC::ex_to<GiNaC::numeric>(d).to_double();
  } catch (const GiNaC::pole_error&) {  // h(0) = 0, or 1/x1 in f
    throw InputError(what + ": the linearisation at the origin divides by zero");
  } catch (const cln::floating_point_exception&) {  // exp(10^10)
    throw InputError(what + ": the linearisation at the origin is beyond the floating-point range");
  }
  if (!std::isfinite(x)) throw InputError(what + ": the linearisation at the origin is beyond the range of doubles");
  return exact(x);
}

Eigen::MatrixXd to_eigen(const RatMatrix& M) {
  Eigen::MatrixXd E(M.size(), M.empty() ? 0 : M[0].size());
  for (std::size_t i = 0; i < M.size(); ++i)
    for (std::size_t j = 0; j < M[i].size(); ++j) E(i, j) = cln::double_approx(M[i][j]);
  return E;
}

RatMatrix to_rat(const Eigen::MatrixXd& E) {
  RatMatrix M(E.rows(), std::vector<Rational>(E.cols()));
  for (int i = 0; i < E.rows(); ++i)
    for (int j = 0; j < E.cols(); ++j) M[i][j] = exact(E(i, j));
  return M;
}

RatMatrix mul(const RatMatrix& X, const RatMatrix& Y) {
  RatMatrix Z(X.size(), std::vector<Rational>(Y[0].size(), 0));
  for (std::size_t i = 0; i < X.size(); ++i)
    for (std::size_t k = 0; k < Y.size(); ++k)
      for (std::size_t j = 0; j < Y[0].size(); ++j) Z[i][j] += X[i][k] * Y[k][j];
  return Z;
}

}  // namespace

Linear linearize(const Problem& pr) {
  std::vector<Rational> centre;
  for (const auto& q : pr.parameters) centre.push_back((q.lo + q.hi) / 2);
  return linearize_at(pr, centre);
}

Linear linearize_at(const Problem& pr, const std::vector<Rational>& p) {
  Linear lin;
  if (pr.lmi.A) {
    lin.A = *pr.lmi.A;
    lin.B = *pr.lmi.B;
    lin.from_file = true;
    return lin;
  }
  GiNaC::exmap at;
  for (const auto& s : pr.x) at[s] = 0;
  for (std::size_t k = 0; k < pr.q(); ++k) at[pr.p[k]] = GiNaC::numeric(p[k]);
  const GiNaC::ex& h = pr.h;  // f = f~/h, g = g~/h (6.3.6) with f~(0) = 0: the Jacobians are f~'(0)/h(0), g~(0)/h(0)
  for (std::size_t i = 0; i < pr.n(); ++i) {
    lin.A.emplace_back();
    for (std::size_t j = 0; j < pr.n(); ++j)
      lin.A[i].push_back(to_rational(pr.f[i].diff(pr.x[j]), h, at, fmt::format("f[{}]", i)));
    lin.B.emplace_back();
    for (std::size_t k = 0; k < pr.m(); ++k)
      lin.B[i].push_back(to_rational(pr.g[i][k], h, at, fmt::format("g[{}][{}]", i, k)));
  }
  return lin;
}

namespace {

// The SDP of (6.6) with a margin t, in CSDP's dual form: y = (Q_ij for
// i <= j, L_kl, t); blocks 0: Q - tI, 1: -(AQ + QA^T + BL + L^T B^T + 2 lambda Q) - tI,
// 2: I - Q, 3: [mu I, L; L^T, mu I] (||L|| <= mu).
// With a gain bound k (> 0): block 0 is Q - I, block 2 mu I - Q and
// block 3 has k for mu: Q >= I and ||L|| <= k give ||K|| = ||L Q^-1|| <= k.
Sdp lmi_sdp(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double lambda, double mu, double gain_bound) {
  const bool bounded = gain_bound > 0;
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  Sdp s;
  s.blocks = {{n, false}, {n, false}, {n, false}, {m + n, false}};
  const auto sym_entries = [&](int block, const Eigen::MatrixXd& M, double sign, std::vector<SdpEntry>& row) {
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j)
        if (M(i, j) != 0) row.push_back({block, i, j, sign * M(i, j)});
  };
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) {
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, n);
      E(i, j) = E(j, i) = 1;
      std::vector<SdpEntry> row;
      sym_entries(0, E, 1, row);
      sym_entries(1, A * E + E * A.transpose() + 2 * lambda * E, -1, row);
      sym_entries(2, E, -1, row);
      s.A.push_back(row);
      s.a.push_back(0);
    }
  for (int k = 0; k < m; ++k)
    for (int l = 0; l < n; ++l) {
      Eigen::MatrixXd BE = Eigen::MatrixXd::Zero(n, n);
      BE.col(l) = B.col(k);
      std::vector<SdpEntry> row;
      sym_entries(1, BE + BE.transpose(), -1, row);
      row.push_back({3, k, m + l, 1});
      s.A.push_back(row);
      s.a.push_back(0);
    }
  std::vector<SdpEntry> trow;
  for (int i = 0; i < n; ++i) {
    if (!bounded) trow.push_back({0, i, i, -1});
    trow.push_back({1, i, i, -1});
  }
  s.A.push_back(trow);
  s.a.push_back(-1);  // min -t
  for (int i = 0; i < n; ++i) {
    if (bounded) s.C.push_back({0, i, i, 1});
    s.C.push_back({2, i, i, bounded ? -mu : -1});
  }
  for (int i = 0; i < m + n; ++i) s.C.push_back({3, i, i, bounded ? -gain_bound : -mu});
  return s;
}

}  // namespace

namespace {

// One solve of (6.6) in coordinates x = T x~ and time tau = sigma t:
// A~ = T^-1 A T / sigma, B~ = T^-1 B / sigma, lambda~ = lambda / sigma; the
// same LMI, better conditioned. Back: Q = T Q~ T^T, L = L~ T^T, K = K~ T^-1.
struct ScaledSolve {
  Eigen::MatrixXd T;
  double sigma = 1;
  Eigen::MatrixXd Qs, Q, L, K, P;  // Qs: Q~ of the scaled problem
  double margin = -1;
  SdpSolution sdp;
  std::string sizes;
};

ScaledSolve solve_scaled(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double lambda, double gain_bound,
                    const Eigen::MatrixXd& T, double sigma) {
  ScaledSolve r;
  r.T = T;
  r.sigma = sigma;
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  const Eigen::MatrixXd Ti = T.inverse(), As = Ti * A * T / sigma, Bs = Ti * B / sigma;
  const Sdp s = lmi_sdp(As, Bs, lambda / sigma, 1e3, gain_bound);
  r.sizes = size_text(s);
  r.sdp = solve_sdp(s);
  if (!solved(r.sdp.status)) return r;
  Eigen::MatrixXd Ls = Eigen::MatrixXd::Zero(m, n);
  r.Qs = Eigen::MatrixXd::Zero(n, n);
  std::size_t v = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) r.Qs(i, j) = r.Qs(j, i) = r.sdp.y[v++];
  for (int k = 0; k < m; ++k)
    for (int l = 0; l < n; ++l) Ls(k, l) = r.sdp.y[v++];
  r.margin = r.sdp.y[v];
  const Eigen::MatrixXd Ps = r.Qs.inverse();
  r.Q = T * r.Qs * T.transpose();
  r.L = Ls * T.transpose();
  r.K = Ls * Ps * Ti;  // K~ T^-1, K~ = L~ Q~^-1
  r.P = Ti.transpose() * Ps * Ti;
  r.P = ((r.P + r.P.transpose()) / 2).eval();  // exactly symmetric (no aliasing)
  return r;
}

// Q~^(1/2), its eigenvalues kept above 1e-12 of the largest: the next
// coordinates make the next Q~ close to a multiple of I.
Eigen::MatrixXd sqrt_psd(const Eigen::MatrixXd& Q) {
  const linalg::SymmetricEigen es = linalg::symmetric_eigen((Q + Q.transpose()) / 2);
  const double top = std::max(es.values.maxCoeff(), 1e-300);
  const Eigen::VectorXd d = es.values.cwiseMax(1e-12 * top).cwiseSqrt() / std::sqrt(top);
  return es.vectors * d.asDiagonal() * es.vectors.transpose();
}

constexpr int kRecentres = 8;

}  // namespace

LmiResult synthesize_lmi(const Problem& pr, const Rational& decay, double gain_bound) {
  LmiResult r;
  r.lin = linearize(pr);
  r.decay = decay;
  r.gain_bound = gain_bound;
  const Eigen::MatrixXd A = to_eigen(r.lin.A), B = to_eigen(r.lin.B);
  const double lambda = cln::double_approx(decay);
  if (!A.allFinite() || !B.allFinite()) throw InputError("lmi: the linearisation at the origin is not finite");
  // First the data as it is; if the margin is too small, time scaled to the
  // data and (without a gain bound, which fixes the coordinates of K) the
  // coordinates re-centred on the last Q, up to kRecentres times.
  const double sigma = std::max(1.0, lambda + A.norm() + B.norm());
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(A.rows(), A.rows());
  ScaledSolve best, cur;
  int solves = 0;
  for (int k = 0; k <= 1 + (gain_bound > 0 ? 0 : kRecentres); ++k) {
    cur = solve_scaled(A, B, lambda, gain_bound, T, k == 0 ? 1.0 : sigma);
    ++solves;
    if (k == 0 || (solved(cur.sdp.status) && cur.margin > best.margin)) best = cur;
    if (best.margin > kMinMargin || (solved(cur.sdp.status) && !cur.Qs.allFinite())) break;
    if (k > 0 && !solved(cur.sdp.status)) break;
    if (k > 0 && gain_bound <= 0 && solved(cur.sdp.status)) {
      T = T * sqrt_psd(cur.Qs);
      T /= T.norm();
    }
  }
  r.sizes = best.sizes;
  r.sdp = best.sdp;
  if (!solved(best.sdp.status))
    throw NotEstablished(fmt::format("lmi: the SDP solver stopped: {} ({})", status_text(best.sdp.status), r.sizes));
  r.margin = best.margin;
  if (!(r.margin > kMinMargin))
    throw NotEstablished(fmt::format("lmi: no state feedback with decay rate {}{} found (largest margin {:.3g} in {} "
                                     "solve(s), scaled and re-centred; CSDP's margin is no proof that none exists; {})",
                                     rat_str(decay), gain_bound > 0 ? fmt::format(" and ||K|| <= {}", gain_bound) : "",
                                     r.margin, solves, r.sizes));
  r.Q = best.Q, r.L = best.L, r.K = best.K, r.P = best.P;
  r.check = check_lmi(r.lin.A, r.lin.B, r.K, r.P, decay);
  // ||K|| (the largest singular value), checked on K as emitted.
  r.check.norm_K = linalg::largest_singular_value(r.K);
  if (gain_bound > 0 && !(r.check.norm_K <= gain_bound)) {
    r.check.ok = false;
    r.check.why = fmt::format("||K|| = {:.6g} exceeds the bound {}", r.check.norm_K, gain_bound);
  }
  return r;
}

LmiCheck check_lmi(const RatMatrix& Ar, const RatMatrix& Br, const Eigen::MatrixXd& K, const Eigen::MatrixXd& P,
                   const Rational& decay) {
  LmiCheck c;
  const Eigen::MatrixXd A = to_eigen(Ar), B = to_eigen(Br), Acl = A + B * K;
  const double lambda = cln::double_approx(decay);
  c.max_real_eig = linalg::eigenvalues(Acl).real().maxCoeff();
  c.min_eig_P = linalg::symmetric_eigenvalues(P).minCoeff();
  const Eigen::MatrixXd lyap = P * Acl + Acl.transpose() * P + 2 * lambda * P;
  c.max_eig_lyap = linalg::symmetric_eigenvalues((lyap + lyap.transpose()) / 2).maxCoeff();
  // Exactly, with K and P as the doubles they are.
  const RatMatrix Kr = to_rat(K), Pr = to_rat(P), BK = mul(Br, Kr);
  RatMatrix Aclr = Ar;
  for (std::size_t i = 0; i < Aclr.size(); ++i)
    for (std::size_t j = 0; j < Aclr.size(); ++j) Aclr[i][j] += BK[i][j];
  const RatMatrix PA = mul(Pr, Aclr);
  RatMatrix neg(PA.size(), std::vector<Rational>(PA.size()));
  for (std::size_t i = 0; i < PA.size(); ++i)
    for (std::size_t j = 0; j < PA.size(); ++j) neg[i][j] = -(PA[i][j] + PA[j][i] + 2 * decay * Pr[i][j]);
  const Definiteness dp = ldl_definiteness(Pr), dl = ldl_definiteness(neg);
  c.exact = dp.pd && dl.pd;
  c.why = !dp.pd ? "P: " + dp.why : !dl.pd ? "-(P(A+BK) + (A+BK)'P + 2 lambda P): " + dl.why : "";
  // The exact LDL^T is the proof: P > 0 and P(A+BK) + (A+BK)'P + 2 lambda P < 0 put every eigenvalue of
  // A+BK left of -lambda (Lyapunov). The double eigenvalues are reported beside it; with ||K|| ~ 1e7 they
  // can miss by rounding, which must not veto a certificate that holds.
  c.ok = c.exact;
  return c;
}

}  // namespace tfgen::convex

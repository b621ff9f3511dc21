#include "roa/program.hpp"

#include "convex/certificate.hpp"

#include <cln/real.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tfgen::roa {
namespace {

double d(const Rational& r) { return cln::double_approx(r); }

using Rows = std::map<Mono, std::vector<convex::SdpEntry>>;

struct Layout {  // block 0: the LP block (v+, v-, t, slack); then per constraint Q, S_1 .. S_J
  int t_idx = 0, slack_idx = 0;
  std::vector<int> q_block;
};

void gram_rows(Rows& rows, const Basis& B, int block, bool margin, int t_idx) {
  for (std::size_t a = 0; a < B.z.size(); ++a)
    for (std::size_t b = a; b < B.z.size(); ++b) {
      const Mono m = convex::add(B.z[a], B.z[b]);
      rows[m].push_back({block, static_cast<int>(a), static_cast<int>(b), 1.0});
      if (a == b && margin) rows[m].push_back({0, t_idx, t_idx, 1.0});
    }
}

void multiplier_rows(Rows& rows, const std::vector<Multiplier>& mult, int first, bool margin, int t_idx) {
  for (std::size_t j = 0; j < mult.size(); ++j) {
    const auto& w = mult[j].basis;
    for (std::size_t a = 0; a < w.size(); ++a)
      for (std::size_t b = a; b < w.size(); ++b)
        for (const auto& [mw, cw] : mult[j].weight) {
          const Mono m = convex::add(convex::add(w[a], w[b]), mw);
          rows[m].push_back({first + static_cast<int>(j), static_cast<int>(a), static_cast<int>(b), d(cw)});
          if (a == b && margin) rows[m].push_back({0, t_idx, t_idx, d(cw)});
        }
  }
}

Matrix dense(const std::vector<double>& X, std::size_t n, double t) {
  Matrix M(n, std::vector<double>(n, 0.0));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) M[a][b] = X[a * n + b] + (a == b ? t : 0.0);
  return M;
}

// The equations of one constraint: p(v) = z^T Q z + sum_j s_j c_j (+ t terms).
// A row no square, multiplier or variable enters must have a zero right-hand
// side (up to 1e-9 of the largest: the rounding of fixed data); else the
// program is infeasible as written (`impossible`).
void constraint_rows(const SosCon& c, int block, const Layout& L, bool margin, convex::Sdp& sdp, bool& impossible) {
  Rows rows;
  for (const auto& [m, v] : c.p.c0) rows[m];
  for (const auto& [k, t] : c.p.c)
    for (const auto& [m, v] : t) {
      rows[m].push_back({0, static_cast<int>(2 * k), static_cast<int>(2 * k), -d(v)});
      rows[m].push_back({0, static_cast<int>(2 * k + 1), static_cast<int>(2 * k + 1), d(v)});
    }
  gram_rows(rows, c.basis, block, margin, L.t_idx);
  multiplier_rows(rows, c.mult, block + 1, margin, L.t_idx);
  double big = 0;
  for (const auto& [m, v] : c.p.c0) big = std::max(big, std::abs(d(v)));
  for (auto& [m, row] : rows) {
    const double rhs = c.p.c0.count(m) ? d(c.p.c0.at(m)) : 0.0;
    if (row.empty()) {
      impossible = impossible || std::abs(rhs) > 1e-9 * big;
      continue;
    }
    sdp.A.push_back(row);
    sdp.a.push_back(rhs);
  }
}

}  // namespace

Terms AffineTerms::support() const {
  Terms s = c0;
  for (const auto& [k, t] : c)
    for (const auto& [m, v] : t) s[m] = 1;
  for (auto& [m, v] : s) v = 1;
  return s;
}

Terms AffineTerms::at(const std::vector<Rational>& v) const {
  Terms s = c0;
  for (const auto& [k, t] : c)
    for (const auto& [m, x] : t) s[m] += v[k] * x;
  for (auto it = s.begin(); it != s.end();) it = cln::zerop(it->second) ? s.erase(it) : std::next(it);
  return s;
}

Basis basis_for(const AffineTerms& p, const std::vector<Multiplier>& mult, std::size_t n_states) {
  return convex::sos_basis(convex::support_with(p.support(), convex::multiplier_support(mult)), n_states);
}

Solution solve(const Program& prog) {
  Solution s;
  Layout L;
  L.t_idx = static_cast<int>(2 * prog.vars);
  L.slack_idx = L.t_idx + 1;
  const int bound_idx = L.t_idx + (prog.margin ? 2 : 0);
  const int lp = bound_idx + (prog.vars ? 1 : 0);
  s.sdp.blocks.push_back({std::max(lp, 1), true});
  for (const auto& c : prog.cons) {
    L.q_block.push_back(static_cast<int>(s.sdp.blocks.size()));
    s.sdp.blocks.push_back({static_cast<int>(c.basis.z.size()), false});
    for (const auto& mu : c.mult) s.sdp.blocks.push_back({static_cast<int>(mu.basis.size()), false});
  }
  bool impossible = false;
  for (std::size_t i = 0; i < prog.cons.size(); ++i) constraint_rows(prog.cons[i], L.q_block[i], L, prog.margin, s.sdp, impossible);
  for (const auto& [k, w] : prog.objective) {
    s.sdp.C.push_back({0, static_cast<int>(2 * k), static_cast<int>(2 * k), w});
    s.sdp.C.push_back({0, static_cast<int>(2 * k + 1), static_cast<int>(2 * k + 1), -w});
  }
  if (prog.margin) {  // max t, t + slack = 1
    s.sdp.C.push_back({0, L.t_idx, L.t_idx, 1.0});
    s.sdp.A.push_back({{0, L.t_idx, L.t_idx, 1.0}, {0, L.slack_idx, L.slack_idx, 1.0}});
    s.sdp.a.push_back(1.0);
  }
  if (prog.vars) {  // sum (v+ + v-) + slack = bound
    std::vector<convex::SdpEntry> row;
    for (int i = 0; i <= 2 * static_cast<int>(prog.vars); ++i) {
      const int at = i < 2 * static_cast<int>(prog.vars) ? i : bound_idx;
      row.push_back({0, at, at, 1.0});
    }
    s.sdp.A.push_back(row);
    s.sdp.a.push_back(prog.bound);
  }
  if (impossible) {  // a term nothing can make: infeasible without a solve
    s.sol.status = 1;
    return s;
  }
  s.sol = convex::solve_sdp(s.sdp);
  if (!s.ok() || s.sol.X.size() != s.sdp.blocks.size()) return s;
  for (std::size_t k = 0; k < prog.vars; ++k) s.v.push_back(s.sol.X[0][2 * k] - s.sol.X[0][2 * k + 1]);
  if (prog.margin) s.t = s.sol.X[0][static_cast<std::size_t>(L.t_idx)];
  for (std::size_t i = 0; i < prog.cons.size(); ++i) {
    const auto& c = prog.cons[i];
    const auto qb = static_cast<std::size_t>(L.q_block[i]);
    s.gram.push_back(dense(s.sol.X[qb], c.basis.z.size(), s.t));
    s.mult_gram.emplace_back();
    for (std::size_t j = 0; j < c.mult.size(); ++j)
      s.mult_gram.back().push_back(dense(s.sol.X[qb + 1 + j], c.mult[j].basis.size(), s.t));
  }
  return s;
}

std::string unsolved_text(const Solution& s, const std::string& what) {
  if (s.sol.status == 1)
    return fmt::format("CSDP reported the SOS program of {} infeasible (no exact infeasibility certificate; {})", what,
                       convex::size_text(s.sdp));
  return fmt::format("the SDP solver stopped on {}: {} ({})", what, convex::status_text(s.sol.status),
                     convex::size_text(s.sdp));
}

convex::ExactCert exact_con(const SosCon& c, const std::vector<Rational>& v, const Solution& s, std::size_t k) {
  convex::SosSolve fx;
  fx.gram = s.gram[k];
  fx.mult_gram = s.mult_gram[k];
  return convex::exact_certificate(c.p.at(v), c.basis, c.mult, fx);
}

}  // namespace tfgen::roa

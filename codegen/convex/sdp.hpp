// A semidefinite program in CSDP's standard form and its solution.
//
//   (P)  max tr(C X)   s.t. tr(A_i X) = a_i (i = 1..k),   X = blockdiag(X_b) >= 0
//   (D)  min a^T y     s.t. Z = sum_i y_i A_i - C >= 0
//
// Symmetric matrices are given by entries (block, i, j, v) with i <= j
// (0-based); (i, j) and (j, i) both hold v. A diagonal block is an LP block
// of nonnegative variables.
#pragma once

#include "emit/verdict.hpp"

#include <string>
#include <vector>

namespace tfgen::convex {

struct SdpEntry {
  int block, i, j;
  double v;
};

struct SdpBlock {
  int size;
  bool diag;
};

struct Sdp {
  std::vector<SdpBlock> blocks;
  std::vector<SdpEntry> C;
  std::vector<std::vector<SdpEntry>> A;
  std::vector<double> a;
  std::size_t order() const;  // sum of block sizes
};

// Dense block values: X[b] is size*size row-major (a diagonal block: size).
using BlockValues = std::vector<std::vector<double>>;

struct SdpSolution {
  int status = -1;  // CSDP's easy_sdp return code (0 solved, 1 primal infeasible, ...)
  double pobj = 0, dobj = 0;
  std::vector<double> y;
  BlockValues X, Z;
  double seconds = 0;
  std::string log;  // the solver's output
};

// X entry (i, j) of block b.
double at(const BlockValues& X, const Sdp& s, int b, int i, int j);

// Scales the data (every constraint row to unit norm, a and C to unit
// largest entry), solves with CSDP in a child process and unscales. Never
// exits or prints. Data that is not finite is an InputError; a program
// without constraints is solved here (X = 0, or unbounded: status 2); a
// NaN/Inf result is status 9; a crash of the solver is tfgen::NotEstablished;
// running out of the time budget (set_solver_seconds) kills the child and
// throws tfgen::NotEstablished naming the limit.
SdpSolution solve_sdp(const Sdp& sdp);

// The wall-clock budget of all CSDP solves of one command together
// (--solver-seconds; default kDefaultSolverSeconds). InputError naming
// --solver-seconds unless seconds is a finite number > 0.
constexpr double kDefaultSolverSeconds = 120;
void set_solver_seconds(double seconds);
double solver_seconds();

// The time limit was reached (not established; no retry may swallow it).
struct SolverTimeLimit : NotEstablished {
  using NotEstablished::NotEstablished;
};

// True if CSDP's status counts as solved (0 solved, 3 reduced accuracy).
inline bool solved(int status) { return status == 0 || status == 3; }

// "solved", "primal infeasible", ... for a CSDP status.
std::string status_text(int status);
// "k = 33 constraints, blocks 5x5, diag 18" for messages.
std::string size_text(const Sdp& sdp);

// In csdp_child.cpp, the only translation unit that sees CSDP: solves the
// (already scaled) program in this process. Call only in a child process.
void csdp_solve_here(const Sdp& sdp, SdpSolution& out);

}  // namespace tfgen::convex

// Scaling of the SDP data and the child process that runs CSDP.
#include "convex/sdp.hpp"

#include "convex/solver_process.hpp"
#include "emit/numbers.hpp"
#include "emit/verdict.hpp"
#include "linalg/linalg.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <tuple>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace tfgen::convex {

std::size_t Sdp::order() const {
  std::size_t n = 0;
  for (const auto& b : blocks) n += static_cast<std::size_t>(b.size);
  return n;
}

double at(const BlockValues& X, const Sdp& s, int b, int i, int j) {
  const auto& blk = s.blocks[static_cast<std::size_t>(b)];
  if (blk.diag) return i == j ? X[static_cast<std::size_t>(b)][static_cast<std::size_t>(i)] : 0.0;
  return X[static_cast<std::size_t>(b)][static_cast<std::size_t>(i * blk.size + j)];
}

std::string status_text(int status) {
  switch (status) {
    case 0: return "solved";
    case 1: return "primal infeasible";
    case 2: return "dual infeasible";
    case 3: return "solved to reduced accuracy only";
    case 4: return "stopped at the iteration limit";
    case 5: return "stuck at the edge of primal feasibility";
    case 6: return "stuck at the edge of dual infeasibility";
    case 7: return "stopped for lack of progress";
    case 8: return "numerical trouble (X, Z or O singular)";
    case 9: return "numerical trouble (NaN or Inf)";
    default: return fmt::format("unknown solver status {}", status);
  }
}

std::string size_text(const Sdp& s) {
  std::string blocks;
  for (const auto& b : s.blocks) blocks += (blocks.empty() ? "" : ", ") + (b.diag ? fmt::format("LP {}", b.size) : fmt::format("{}x{}", b.size, b.size));
  return fmt::format("{} constraints, blocks {}", s.A.size(), blocks);
}

namespace {

// Merges duplicate entries of a row and drops zeros.
std::vector<SdpEntry> merged(const std::vector<SdpEntry>& row) {
  std::map<std::tuple<int, int, int>, double> acc;
  for (const auto& e : row) acc[{e.block, std::min(e.i, e.j), std::max(e.i, e.j)}] += e.v;
  std::vector<SdpEntry> out;
  for (const auto& [k, v] : acc)
    if (v != 0) out.push_back({std::get<0>(k), std::get<1>(k), std::get<2>(k), v});
  return out;
}

// The Frobenius norm of a symmetric row, without overflow (scaled by its largest entry).
double norm(const std::vector<SdpEntry>& row) {
  double big = 0, s = 0;
  for (const auto& e : row) big = std::max(big, std::abs(e.v));
  if (big == 0) return 0;
  for (const auto& e : row) s += (e.i == e.j ? 1 : 2) * (e.v / big) * (e.v / big);
  return big * std::sqrt(s);
}

// The solver layer refuses NaN and Inf data (a coefficient beyond the double range).
void require_finite(const Sdp& s) {
  bool ok = true;
  for (const auto& e : s.C) ok = ok && std::isfinite(e.v);
  for (const auto& row : s.A)
    for (const auto& e : row) ok = ok && std::isfinite(e.v);
  for (double v : s.a) ok = ok && std::isfinite(v);
  if (!ok)
    throw InputError("the semidefinite program has a coefficient that is not a finite double "
                     "(a coefficient of the problem beyond the double range)");
}

struct Scaling {
  std::vector<double> row;  // s_i
  double beta = 1, gamma = 1;
  std::vector<std::size_t> kept;  // original index of each scaled row
};

Sdp scaled(const Sdp& s, Scaling& sc) {
  Sdp t;
  t.blocks = s.blocks;
  for (std::size_t i = 0; i < s.A.size(); ++i) {
    std::vector<SdpEntry> row = merged(s.A[i]);
    const double nr = norm(row);
    if (nr == 0) {
      if (s.a[i] != 0) throw std::logic_error("empty constraint with a nonzero right-hand side");
      continue;
    }
    for (auto& e : row) e.v /= nr;
    t.A.push_back(row);
    t.a.push_back(s.a[i] / nr);
    sc.row.push_back(1 / nr);
    sc.kept.push_back(i);
  }
  double amax = 0;
  for (double v : t.a) amax = std::max(amax, std::abs(v));
  sc.beta = amax > 0 ? amax : 1;
  t.C = merged(s.C);
  double cmax = 0;
  for (const auto& e : t.C) cmax = std::max(cmax, std::abs(e.v));
  sc.gamma = cmax > 0 ? cmax : 1;
  for (auto& v : t.a) v /= sc.beta;
  for (auto& e : t.C) e.v /= sc.gamma;
  return t;
}

const char* kParams =
    "axtol=1.0e-9\natytol=1.0e-9\nobjtol=1.0e-9\npinftol=1.0e8\ndinftol=1.0e8\nmaxiter=200\n"
    "minstepfrac=0.90\nmaxstepfrac=0.97\nminstepp=1.0e-8\nminstepd=1.0e-8\nusexzgap=1\n"
    "tweakgap=0\naffine=0\nprintlevel=1\nperturbobj=0\nfastmode=0\n";

void write_doubles(std::FILE* f, const std::vector<double>& v) {
  const std::size_t n = v.size();
  std::fwrite(&n, sizeof n, 1, f);
  if (n) std::fwrite(v.data(), sizeof(double), n, f);
}

bool read_doubles(std::FILE* f, std::vector<double>& v) {
  std::size_t n = 0;
  if (std::fread(&n, sizeof n, 1, f) != 1 || n > (1u << 28)) return false;
  v.resize(n);
  return n == 0 || std::fread(v.data(), sizeof(double), n, f) == n;
}

// The child: its own directory (param.csdp is ours), stdout and stderr to a
// log, the result to a file; _exit so that nothing of the parent runs.
[[noreturn]] void child(const Sdp& t, const std::string& dir) {
  if (chdir(dir.c_str()) != 0) _exit(90);
  std::FILE* log = std::fopen("csdp.log", "w");
  if (!log) _exit(91);
  dup2(fileno(log), 1);
  dup2(fileno(log), 2);
  if (std::FILE* p = std::fopen("param.csdp", "w")) std::fputs(kParams, p), std::fclose(p);
  SdpSolution out;
  csdp_solve_here(t, out);
  std::fflush(stdout);
  std::FILE* f = std::fopen("result.bin", "wb");
  if (!f) _exit(92);
  std::fwrite(&out.status, sizeof out.status, 1, f);
  write_doubles(f, {out.pobj, out.dobj});
  write_doubles(f, out.y);
  for (const auto& x : out.X) write_doubles(f, x);
  for (const auto& z : out.Z) write_doubles(f, z);
  _exit(std::fclose(f) == 0 ? 0 : 93);
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream is(p);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

bool read_result(const std::filesystem::path& file, std::size_t nblocks, SdpSolution& out) {
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) return false;
  std::vector<double> obj;
  bool ok = std::fread(&out.status, sizeof out.status, 1, f) == 1 && read_doubles(f, obj) && obj.size() == 2 &&
            read_doubles(f, out.y);
  for (std::size_t b = 0; ok && b < 2 * nblocks; ++b) {
    std::vector<double> v;
    ok = read_doubles(f, v);
    (b < nblocks ? out.X : out.Z).push_back(v);
  }
  std::fclose(f);
  if (ok) out.pobj = obj[0], out.dobj = obj[1];
  return ok;
}

double g_budget = kDefaultSolverSeconds;  // --solver-seconds
double g_used = 0;                        // by the solves so far

std::string limit_text() { return fmt::format("--solver-seconds {}", g_budget); }

SdpSolution run_child(const Sdp& t) {
  const double left = g_budget - g_used;
  if (left <= 0)
    throw SolverTimeLimit(fmt::format("the SDP solver's time limit ({}) was used up before a solve of {}",
                                     limit_text(), size_text(t)));
  const ScratchDir dir;
  const ChildExit ex = run_child_process([&] { child(t, dir.path()); }, left);
  g_used += ex.seconds;
  if (ex.timed_out)
    throw SolverTimeLimit(fmt::format("the SDP solver (CSDP) was stopped at its time limit ({}) on a problem with {}",
                                     limit_text(), size_text(t)));
  SdpSolution out;
  out.log = read_text(std::filesystem::path(dir.path()) / "csdp.log");
  const int w = ex.wstatus;
  const bool ok = WIFEXITED(w) && WEXITSTATUS(w) == 0 &&
                  read_result(std::filesystem::path(dir.path()) / "result.bin", t.blocks.size(), out);
  if (!ok) {
    const std::string how = WIFSIGNALED(w) ? fmt::format("was killed by signal {}", WTERMSIG(w))
                                           : fmt::format("exited with code {}", WEXITSTATUS(w));
    throw NotEstablished(fmt::format("the SDP solver (CSDP) {} on a problem with {}", how, size_text(t)));
  }
  return out;
}

bool finite_result(const SdpSolution& r) {
  bool ok = std::isfinite(r.pobj) && std::isfinite(r.dobj);
  for (double v : r.y) ok = ok && std::isfinite(v);
  for (const auto* M : {&r.X, &r.Z})
    for (const auto& blk : *M)
      for (double v : blk) ok = ok && std::isfinite(v);
  return ok;
}

// CSDP takes no block of size 0 (an empty Gram basis): the program without
// them; keep[b'] is the original index of block b'.
Sdp without_empty_blocks(const Sdp& s, std::vector<std::size_t>& keep) {
  std::vector<int> to(s.blocks.size(), -1);
  Sdp t;
  for (std::size_t b = 0; b < s.blocks.size(); ++b)
    if (s.blocks[b].size > 0) to[b] = static_cast<int>(keep.size()), keep.push_back(b), t.blocks.push_back(s.blocks[b]);
  const auto moved = [&](std::vector<SdpEntry> row) {
    for (auto& e : row) e.block = to[static_cast<std::size_t>(e.block)];
    return row;
  };
  t.C = moved(s.C);
  for (const auto& row : s.A) t.A.push_back(moved(row));
  t.a = s.a;
  return t;
}

// No constraints: max tr(C X) over X >= 0 is 0 at X = 0 when C <= 0 (Z = -C),
// else unbounded (status 2, "dual infeasible"). CSDP itself cannot take k = 0.
SdpSolution solve_unconstrained(const Sdp& t) {
  SdpSolution r;
  bool bounded = true;
  for (std::size_t b = 0; b < t.blocks.size(); ++b) {
    const int n = t.blocks[b].size;
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
    for (const auto& e : t.C)
      if (e.block == static_cast<int>(b)) C(e.i, e.j) = C(e.j, e.i) = e.v;
    if (n > 0) bounded = bounded && linalg::symmetric_eigenvalues(C).maxCoeff() <= 0;
    const bool diag = t.blocks[b].diag;
    std::vector<double> X(diag ? n : n * n, 0.0), Z = X;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (diag ? i == j : true) Z[diag ? i : i * n + j] = -C(i, j);
    r.X.push_back(X);
    r.Z.push_back(Z);
  }
  r.status = bounded ? 0 : 2;
  r.log = "no constraints: solved without CSDP";
  return r;
}

}  // namespace

void set_solver_seconds(double seconds) {
  if (!(seconds > 0 && std::isfinite(seconds))) throw InputError("--solver-seconds: must be a finite number > 0");
  g_budget = seconds;
}

double solver_seconds() { return g_budget; }

SdpSolution solve_sdp(const Sdp& sdp) {
  const auto t0 = std::chrono::steady_clock::now();
  require_finite(sdp);
  std::vector<std::size_t> keep;
  Scaling sc;
  const Sdp t = scaled(without_empty_blocks(sdp, keep), sc);
  SdpSolution r = t.A.empty() ? solve_unconstrained(t) : run_child(t);
  if (r.X.size() == keep.size()) {  // the empty blocks back, with empty values
    BlockValues X(sdp.blocks.size()), Z(sdp.blocks.size());
    for (std::size_t b = 0; b < keep.size(); ++b) X[keep[b]] = r.X[b], Z[keep[b]] = r.Z[b];
    r.X = X, r.Z = Z;
  }
  if (!finite_result(r)) r.status = 9;  // "numerical trouble (NaN or Inf)": never read as solved
  // Unscale: X = beta X', y_i = gamma s_i y'_i, Z = gamma Z' (sdp.hpp's forms).
  for (auto& blk : r.X)
    for (auto& v : blk) v *= sc.beta;
  for (auto& blk : r.Z)
    for (auto& v : blk) v *= sc.gamma;
  std::vector<double> y(sdp.A.size(), 0.0);
  for (std::size_t i = 0; i < r.y.size() && i < sc.kept.size(); ++i) y[sc.kept[i]] = sc.gamma * sc.row[i] * r.y[i];
  r.y = y;
  r.pobj *= sc.beta * sc.gamma;
  r.dobj *= sc.beta * sc.gamma;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tfgen::convex

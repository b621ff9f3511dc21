// closed_loop.cpp: closed-loop simulation of the generated n = rho = 3
// tuning-functions controller (tf_n3_m0_a0.hpp, a0 = 0 known) on the
// Chapter 5 plant
//
//   y = b0 / (s^3 + a2 s^2 + a1 s + a0) u,   b0 = 1, a2 = 1, a1 = 5 (or --a1), a0 = 0,
//
// tracking y_r = r / p(s)^2, p(s) = s^2/w^2 + 2 xi s/w + 1, r = unit step.
// Integrates plant, K-filters, update laws and reference with fixed-step RK4
// and monitors the Lyapunov function V of the design, which must not grow.
//
// Usage: closed_loop [--a1 VALUE] [--kappa K] [--k k1,k2,k3] [--dt DT]
//                    [--t-end T] [--csv PATH]
// --kappa sets c_i = d_i = gamma = K and Gamma = K I. The nonlinear-damping
// terms make the closed loop stiff for larger K; explicit RK4 then needs a
// smaller --dt (e.g. K = 1 needs dt <= 1e-4, K = 2 about 1e-5).
// The controller header and namespace; scripts/main.sh passes the freshly
// generated one, the default is the checked-in header.
#ifndef TFGEN_CONTROLLER_HEADER
#define TFGEN_CONTROLLER_HEADER "tf_n3_m0_a0.hpp"
#define TFGEN_CONTROLLER_NS tf_n3_m0_a0
#endif
#include TFGEN_CONTROLLER_HEADER

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

namespace tf = TFGEN_CONTROLLER_NS;

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;

// ---------------------------------------------------------------------------
// Slot lookup by name (never hard-code the generated index numbers).
template <std::size_t K>
int slot(const char* const (&names)[K], const char* name) {
  for (std::size_t i = 0; i < K; ++i)
    if (std::strcmp(names[i], name) == 0) return static_cast<int>(i);
  std::fprintf(stderr, "error: slot '%s' not found in generated header\n", name);
  std::exit(2);
}

std::string indexed(const char* base, int i) { return std::string(base) + "[" + std::to_string(i) + "]"; }

struct Slots {
  // in
  int y, yr[4], eta[3], lambda[3], theta_hat[3], rho_hat;
  // par
  int k[3], c[3], d[3], Gamma[3][3], gamma, sgn_b;
  // out
  int u, theta_hat_dot[3], rho_hat_dot, eta_dot[3], lambda_dot[3], z[3];

  Slots() {
    y = slot(tf::IN_NAMES, "y");
    for (int i = 0; i < 4; ++i) yr[i] = slot(tf::IN_NAMES, indexed("yr", i).c_str());
    for (int i = 0; i < 3; ++i) {
      eta[i] = slot(tf::IN_NAMES, indexed("eta", i + 1).c_str());
      lambda[i] = slot(tf::IN_NAMES, indexed("lambda", i + 1).c_str());
      theta_hat[i] = slot(tf::IN_NAMES, indexed("theta_hat", i + 1).c_str());
      k[i] = slot(tf::PAR_NAMES, indexed("k", i + 1).c_str());
      c[i] = slot(tf::PAR_NAMES, indexed("c", i + 1).c_str());
      d[i] = slot(tf::PAR_NAMES, indexed("d", i + 1).c_str());
      for (int j = 0; j < 3; ++j)
        Gamma[i][j] = slot(tf::PAR_NAMES, (indexed("Gamma", i + 1) + "[" + std::to_string(j + 1) + "]").c_str());
      theta_hat_dot[i] = slot(tf::OUT_NAMES, indexed("theta_hat_dot", i + 1).c_str());
      eta_dot[i] = slot(tf::OUT_NAMES, indexed("eta_dot", i + 1).c_str());
      lambda_dot[i] = slot(tf::OUT_NAMES, indexed("lambda_dot", i + 1).c_str());
      z[i] = slot(tf::OUT_NAMES, indexed("z", i + 1).c_str());
    }
    rho_hat = slot(tf::IN_NAMES, "rho_hat");
    gamma = slot(tf::PAR_NAMES, "gamma");
    sgn_b = slot(tf::PAR_NAMES, "sgn_b");
    u = slot(tf::OUT_NAMES, "u");
    rho_hat_dot = slot(tf::OUT_NAMES, "rho_hat_dot");
  }
};

// ---------------------------------------------------------------------------
// Simulation state: 17 components.
enum : int {
  X = 0,           // plant, observer form: x1' = x2 - a2 y, x2' = x3 - a1 y, x3' = -a0 y + b0 u
  ETA = 3,         // K-filter eta' = A0 eta + e3 y
  LAMBDA = 6,      // K-filter lambda' = A0 lambda + e3 u
  THETA_HAT = 9,   // [b0_hat, a2_hat, a1_hat]
  RHO_HAT = 12,    // estimate of 1/b0
  REF = 13,        // reference model states yr, yr', yr'', yr'''
  NSTATE = 17
};
using State = std::array<double, NSTATE>;

const char* state_name(int i) {
  static const char* names[NSTATE] = {"x1", "x2", "x3", "eta1", "eta2", "eta3", "lambda1", "lambda2",
                                      "lambda3", "theta_hat1 (b0_hat)", "theta_hat2 (a2_hat)",
                                      "theta_hat3 (a1_hat)", "rho_hat", "yr", "yr'", "yr''", "yr'''"};
  return names[i];
}

struct Plant {
  double b0 = 1.0, a2 = 1.0, a1 = 5.0, a0 = 0.0;  // theta = [b0, a2, a1, a0]
};

struct Reference {
  double xi = 0.7, w = 4.9, r = 1.0;
  // p(s)^2 = (s^2 + 2 xi w s + w^2)^2 / w^4 = (s^4 + q3 s^3 + q2 s^2 + q1 s + q0) / w^4
  double q3, q2, q1, q0;
  Reference() {
    const double a = 2.0 * xi * w, b = w * w;
    q3 = 2.0 * a;
    q2 = a * a + 2.0 * b;
    q1 = 2.0 * a * b;
    q0 = b * b;  // = w^4: unit DC gain
  }
};

struct Design {
  Vec3 k{9.0, 27.0, 27.0};  // K(s) = (s+3)^3
  double kappa = 0.5;       // c_i = d_i = gamma = kappa, Gamma = kappa I
  double sgn_b = 1.0;
};

// A0 = [[-k1,1,0],[-k2,0,1],[-k3,0,0]]
Mat3 make_A0(const Vec3& k) { return Mat3{{{-k[0], 1, 0}, {-k[1], 0, 1}, {-k[2], 0, 0}}}; }

Vec3 mul(const Mat3& A, const Vec3& v) {
  Vec3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i] += A[i][j] * v[j];
  return r;
}

// Solve P A0 + A0^T P = -I for symmetric P: 6 unknowns p11,p12,p13,p22,p23,p33,
// one equation per upper-triangular entry, hand-written Gaussian elimination.
bool solve_lyapunov(const Mat3& A, Mat3& P) {
  const int iu[6] = {0, 0, 0, 1, 1, 2}, ju[6] = {0, 1, 2, 1, 2, 2};
  double M[6][7] = {};
  for (int col = 0; col < 6; ++col) {
    Mat3 E{};  // symmetric basis matrix for unknown `col`
    E[iu[col]][ju[col]] = E[ju[col]][iu[col]] = 1.0;
    for (int row = 0; row < 6; ++row) {
      const int i = iu[row], j = ju[row];
      double s = 0.0;  // (E A + A^T E)_{ij}
      for (int l = 0; l < 3; ++l) s += E[i][l] * A[l][j] + A[l][i] * E[l][j];
      M[row][col] = s;
    }
  }
  for (int row = 0; row < 6; ++row) M[row][6] = (iu[row] == ju[row]) ? -1.0 : 0.0;
  for (int c = 0; c < 6; ++c) {  // elimination with partial pivoting
    int p = c;
    for (int r = c + 1; r < 6; ++r)
      if (std::fabs(M[r][c]) > std::fabs(M[p][c])) p = r;
    if (std::fabs(M[p][c]) < 1e-14) return false;
    for (int l = 0; l < 7; ++l) std::swap(M[c][l], M[p][l]);
    for (int r = 0; r < 6; ++r) {
      if (r == c) continue;
      const double f = M[r][c] / M[c][c];
      for (int l = c; l < 7; ++l) M[r][l] -= f * M[c][l];
    }
  }
  for (int u = 0; u < 6; ++u) P[iu[u]][ju[u]] = P[ju[u]][iu[u]] = M[u][6] / M[u][u];
  return true;
}

// ---------------------------------------------------------------------------
struct Sim {
  Slots s;
  Plant plant;
  Reference ref;
  Design des;
  Mat3 A0{}, P{};
  double par[tf::N_PAR] = {};

  void init_params() {
    A0 = make_A0(des.k);
    for (int i = 0; i < 3; ++i) {
      par[s.k[i]] = des.k[i];
      par[s.c[i]] = des.kappa;
      par[s.d[i]] = des.kappa;
      for (int j = 0; j < 3; ++j) par[s.Gamma[i][j]] = (i == j) ? des.kappa : 0.0;
    }
    par[s.gamma] = des.kappa;
    par[s.sgn_b] = des.sgn_b;
  }

  // One controller evaluation at state x.
  void eval(const State& x, double* out) const {
    double in[tf::N_IN];
    in[s.y] = x[X + 0];
    for (int i = 0; i < 4; ++i) in[s.yr[i]] = x[REF + i];
    for (int i = 0; i < 3; ++i) {
      in[s.eta[i]] = x[ETA + i];
      in[s.lambda[i]] = x[LAMBDA + i];
      in[s.theta_hat[i]] = x[THETA_HAT + i];
    }
    in[s.rho_hat] = x[RHO_HAT];
    tf::eval(in, par, out);
  }

  // Right-hand side; calls eval exactly once. Returns u through *u_out.
  State rhs(const State& x, double* u_out = nullptr) const {
    double out[tf::N_OUT];
    eval(x, out);
    const double u = out[s.u];
    const double y = x[X + 0];
    State dx{};
    dx[X + 0] = x[X + 1] - plant.a2 * y;
    dx[X + 1] = x[X + 2] - plant.a1 * y;
    dx[X + 2] = -plant.a0 * y + plant.b0 * u;
    for (int i = 0; i < 3; ++i) {
      dx[ETA + i] = out[s.eta_dot[i]];
      dx[LAMBDA + i] = out[s.lambda_dot[i]];
      dx[THETA_HAT + i] = out[s.theta_hat_dot[i]];
    }
    dx[RHO_HAT] = out[s.rho_hat_dot];
    // Reference model: yr'''' = q0 (r - yr) - q1 yr' - q2 yr'' - q3 yr'''
    dx[REF + 0] = x[REF + 1];
    dx[REF + 1] = x[REF + 2];
    dx[REF + 2] = x[REF + 3];
    dx[REF + 3] = ref.q0 * ref.r - ref.q0 * x[REF + 0] - ref.q1 * x[REF + 1] - ref.q2 * x[REF + 2] -
                  ref.q3 * x[REF + 3];
    if (u_out) *u_out = u;
    return dx;
  }

  State rk4_step(const State& x, double h) const {
    auto axpy = [](const State& a, double c, const State& b) {
      State r;
      for (int i = 0; i < NSTATE; ++i) r[i] = a[i] + c * b[i];
      return r;
    };
    const State k1 = rhs(x);
    const State k2 = rhs(axpy(x, 0.5 * h, k1));
    const State k3 = rhs(axpy(x, 0.5 * h, k2));
    const State k4 = rhs(axpy(x, h, k3));
    State r;
    for (int i = 0; i < NSTATE; ++i) r[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    return r;
  }

  // Lyapunov function of the tuning-functions design, given z from eval.
  double lyapunov(const State& x, const double* z) const {
    const Vec3 eta{x[ETA], x[ETA + 1], x[ETA + 2]};
    const Vec3 lambda{x[LAMBDA], x[LAMBDA + 1], x[LAMBDA + 2]};
    // (2.29): x_hat = B(A0) lambda - A(A0) eta
    //              = b0 lambda - (A0^3 eta + a2 A0^2 eta + a1 A0 eta + a0 eta)
    const Vec3 e1 = mul(A0, eta), e2 = mul(A0, e1), e3 = mul(A0, e2);
    Vec3 eps;
    for (int i = 0; i < 3; ++i) {
      const double x_hat =
          plant.b0 * lambda[i] - (e3[i] + plant.a2 * e2[i] + plant.a1 * e1[i] + plant.a0 * eta[i]);
      eps[i] = x[X + i] - x_hat;
    }
    const Vec3 Peps = mul(P, eps);
    double epsPeps = 0.0;
    for (int i = 0; i < 3; ++i) epsPeps += eps[i] * Peps[i];

    const Vec3 theta{plant.b0, plant.a2, plant.a1};
    double V = 0.0, sum_inv_d = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double theta_tilde = theta[i] - x[THETA_HAT + i];
      V += 0.5 * z[i] * z[i] + 0.5 * theta_tilde * theta_tilde / des.kappa;  // Gamma^{-1} = I / kappa
      sum_inv_d += 1.0 / (4.0 * des.kappa);
    }
    const double rho_tilde = 1.0 / plant.b0 - x[RHO_HAT];
    V += std::fabs(plant.b0) / (2.0 * des.kappa) * rho_tilde * rho_tilde;
    V += sum_inv_d * epsPeps;
    return V;
  }
};

// ---------------------------------------------------------------------------
[[noreturn]] void usage_error(const std::string& msg) {
  std::fprintf(stderr, "error: %s (usage: closed_loop [--a1 V] [--kappa K] [--k k1,k2,k3] [--dt DT] [--t-end T] [--csv PATH])\n",
               msg.c_str());
  std::exit(2);
}

double parse_number(const std::string& flag, const std::string& text) {
  const char* b = text.c_str();
  char* e = nullptr;
  const double v = std::strtod(b, &e);
  if (text.empty() || e == b || *e != '\0' || !std::isfinite(v))
    usage_error("invalid number '" + text + "' for " + flag);
  return v;
}

struct Options {
  double a1 = 5.0, kappa = 0.5, dt = 1e-3, t_end = 20.0;
  Vec3 k{9.0, 27.0, 27.0};
  std::string csv;
};

Options parse_args(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag != "--a1" && flag != "--kappa" && flag != "--k" && flag != "--dt" && flag != "--t-end" &&
        flag != "--csv")
      usage_error("unknown argument '" + flag + "'");
    if (i + 1 >= argc) usage_error("missing value for " + flag);
    const std::string val = argv[++i];
    if (flag == "--a1") {
      o.a1 = parse_number(flag, val);
    } else if (flag == "--kappa") {
      o.kappa = parse_number(flag, val);
      if (!(o.kappa > 0.0)) usage_error("--kappa must be > 0");
    } else if (flag == "--dt") {
      o.dt = parse_number(flag, val);
      if (!(o.dt > 0.0) || o.dt > 0.01) usage_error("--dt must be in (0, 0.01]");
    } else if (flag == "--t-end") {
      o.t_end = parse_number(flag, val);
      if (!(o.t_end > 0.0)) usage_error("--t-end must be > 0");
    } else if (flag == "--csv") {
      if (val.empty()) usage_error("empty path for --csv");
      o.csv = val;
    } else {  // --k k1,k2,k3
      std::size_t p1 = val.find(','), p2 = (p1 == std::string::npos) ? p1 : val.find(',', p1 + 1);
      if (p1 == std::string::npos || p2 == std::string::npos || val.find(',', p2 + 1) != std::string::npos)
        usage_error("--k expects three comma-separated numbers, got '" + val + "'");
      o.k = {parse_number(flag, val.substr(0, p1)), parse_number(flag, val.substr(p1 + 1, p2 - p1 - 1)),
             parse_number(flag, val.substr(p2 + 1))};
      // A0 must be Hurwitz (Routh-Hurwitz for s^3 + k1 s^2 + k2 s + k3).
      if (!(o.k[0] > 0 && o.k[2] > 0 && o.k[0] * o.k[1] > o.k[2]))
        usage_error("--k: s^3 + k1 s^2 + k2 s + k3 is not Hurwitz");
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse_args(argc, argv);

  Sim sim;
  sim.plant.a1 = opt.a1;
  sim.des.k = opt.k;
  sim.des.kappa = opt.kappa;
  sim.init_params();
  if (!solve_lyapunov(sim.A0, sim.P)) {
    std::fprintf(stderr, "error: could not solve P A0 + A0^T P = -I\n");
    return 1;
  }

  std::FILE* csv = nullptr;
  if (!opt.csv.empty()) {
    csv = std::fopen(opt.csv.c_str(), "w");
    if (!csv) usage_error("cannot open '" + opt.csv + "' for writing");
    std::fprintf(csv, "t,y,yr,u,z1,z2,z3,V\n");
  }

  // Initial state: everything 0 except rho_hat(0) = 1.
  State x{};
  x[RHO_HAT] = 1.0;

  const double dt = opt.dt;
  const long long steps = std::llround(opt.t_end / dt);
  const long long stride = std::max(1LL, std::llround(0.01 / dt));  // output every 10 ms

  double max_err_tail = -1.0, max_abs_u = 0.0, V0 = 0.0, V_max = 0.0, V_prev = 0.0;
  double max_increase = 0.0, t_max_increase = 0.0;
  bool V_increased = false;

  for (long long n = 0; n <= steps; ++n) {
    const double t = n * dt;
    for (int i = 0; i < NSTATE; ++i)
      if (!std::isfinite(x[i])) {
        std::printf("non-finite state %s at t = %.6f s (stiff? try a smaller --dt)\n", state_name(i), t);
        if (csv) std::fclose(csv);
        return 1;
      }
    double out[tf::N_OUT];
    sim.eval(x, out);
    const double u = out[sim.s.u];
    const double z[3] = {out[sim.s.z[0]], out[sim.s.z[1]], out[sim.s.z[2]]};
    if (!std::isfinite(u)) {
      std::printf("non-finite control u at t = %.6f s (stiff? try a smaller --dt)\n", t);
      if (csv) std::fclose(csv);
      return 1;
    }
    const double y = x[X], yr = x[REF];
    const double V = sim.lyapunov(x, z);
    if (!std::isfinite(V)) {
      std::printf("non-finite Lyapunov function V at t = %.6f s\n", t);
      if (csv) std::fclose(csv);
      return 1;
    }
    if (n == 0) V0 = V_prev = V;
    V_max = std::max(V_max, V);
    max_abs_u = std::max(max_abs_u, std::fabs(u));
    if (t >= 15.0 - 1e-12) max_err_tail = std::max(max_err_tail, std::fabs(y - yr));

    if (n % stride == 0) {
      if (n > 0) {
        const double inc = V - V_prev;
        if (inc > 1e-9 * std::max(1.0, V0)) V_increased = true;
        if (inc > max_increase) { max_increase = inc; t_max_increase = t; }
        V_prev = V;
      }
      if (csv)
        std::fprintf(csv, "%.4f,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", t, y, yr, u, z[0], z[1], z[2], V);
    }
    if (n < steps) x = sim.rk4_step(x, dt);
  }
  if (csv) std::fclose(csv);

  std::printf("plant: b0 = %g, a2 = %g, a1 = %g, a0 = %g; k = (%g, %g, %g), kappa = %g, dt = %g, t_end = %g\n",
              sim.plant.b0, sim.plant.a2, sim.plant.a1, sim.plant.a0, opt.k[0], opt.k[1], opt.k[2], opt.kappa,
              dt, opt.t_end);
  if (max_err_tail >= 0.0)
    std::printf("max |y - yr| for t >= 15 s : %.3e\n", max_err_tail);
  else
    std::printf("max |y - yr| for t >= 15 s : n/a (t_end < 15 s)\n");
  std::printf("max |u|                    : %.6g\n", max_abs_u);
  std::printf("V(0)                       : %.10g\n", V0);
  std::printf("max V                      : %.10g\n", V_max);
  std::printf("V ever increased           : %s (tol %.1e; largest increase between samples %.3e at t = %.2f s)\n",
              V_increased ? "YES" : "no", 1e-9 * std::max(1.0, V0), max_increase, t_max_increase);
  std::printf("final theta_hat [b0,a2,a1] : %.6f %.6f %.6f  (true %g %g %g)\n", x[THETA_HAT], x[THETA_HAT + 1],
              x[THETA_HAT + 2], sim.plant.b0, sim.plant.a2, sim.plant.a1);
  std::printf("final rho_hat              : %.6f  (true 1/b0 = %g)\n", x[RHO_HAT], 1.0 / sim.plant.b0);
  return 0;
}

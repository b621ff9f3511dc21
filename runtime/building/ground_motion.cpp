#include "building/ground_motion.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>

namespace tfgen::rt {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Index k and offset s = t − k dt of the segment [t_k, t_{k+1}] holding t;
// false outside the record (with 1e-9 dt of slack at both ends, so that
// t = N h for h = dt/2 still reaches the last sample).
bool segment(std::size_t n, double dt, double t, std::size_t& k, double& s) {
  if (n == 0 || !(dt > 0)) return false;
  const double T = (n - 1) * dt, eps = 1e-9 * dt;
  if (t < -eps || t > T + eps) return false;
  t = std::clamp(t, 0.0, T);
  k = std::min(static_cast<std::size_t>(t / dt), n > 1 ? n - 2 : 0);
  s = t - k * dt;
  return true;
}

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& msg) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + msg);
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::vector<std::string> tokens(const std::string& line, const char* seps) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while ((i = line.find_first_not_of(seps, i)) != std::string::npos) {
    std::size_t j = line.find_first_of(seps, i);
    out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// A whole token as a number (Fortran's 'D' exponent and a leading '+' allowed).
bool number(std::string tok, double& v) {
  std::replace(tok.begin(), tok.end(), 'D', 'E');
  std::replace(tok.begin(), tok.end(), 'd', 'e');
  if (!tok.empty() && tok[0] == '+') tok.erase(0, 1);
  if (tok.empty()) return false;
  auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  return ec == std::errc() && p == tok.data() + tok.size() && std::isfinite(v);
}

// The NPTS/DT line in either PEER form; false if it is neither.
bool npts_dt(const std::string& line, long& npts, double& dt) {
  const std::string u = upper(line);
  const auto t = tokens(u, " \t,=");
  double a = 0, b = 0;
  // NGA-West2: NPTS= 5435, DT= .0100 SEC, ...
  if (t.size() >= 4 && t[0] == "NPTS" && number(t[1], a) && t[2] == "DT" && number(t[3], b)) {
    npts = std::lround(a);
    dt = b;
    return a == npts;
  }
  // Older: 7991    0.0050    NPTS, DT
  if (t.size() >= 4 && number(t[0], a) && number(t[1], b) && t[2] == "NPTS" && t[3] == "DT") {
    npts = std::lround(a);
    dt = b;
    return a == npts;
  }
  return false;
}

// The Kanai–Tajimi filter ẍ + 2ζ_g ω_g ẋ + ω_g² x = −w, whose ground
// acceleration a_KT = −2ζ_g ω_g ẋ − ω_g² x then goes through the Clough–
// Penzien high-pass ẍ' + 2ζ_f ω_f ẋ' + ω_f² x' = a_KT, output ẍ'.
struct KTCP {
  double wg = 15.6, zg = 0.6, wf = 1.56, zf = 0.6;
  double kt(const double* x) const { return -2 * zg * wg * x[1] - wg * wg * x[0]; }
  double out(const double* x) const { return kt(x) - 2 * zf * wf * x[3] - wf * wf * x[2]; }
  void rhs(double w, const double* x, double* dx) const {
    dx[0] = x[1];
    dx[1] = -w + kt(x);
    dx[2] = x[3];
    dx[3] = out(x);
  }
};

}  // namespace

double at(const std::vector<double>& x, double dt, double t) {
  std::size_t k;
  double s;
  if (!segment(x.size(), dt, t, k, s)) return 0.0;
  if (x.size() == 1) return x[0];
  return x[k] + (x[k + 1] - x[k]) * (s / dt);
}

double GroundMotion::at(const std::vector<double>& series, double t) const {
  return rt::at(series, dt, t);
}

GroundState GroundMotion::state(double t) const {
  std::size_t k;
  double s;
  GroundState g;
  if (vel.size() != acc.size() || disp.size() != acc.size())
    throw std::logic_error("GroundMotion::state: no vel/disp (call integrate_with_baseline)");
  if (!segment(acc.size(), dt, t, k, s)) return g;
  if (acc.size() == 1) return {acc[0], vel[0], disp[0]};
  const double a0 = acc[k], j = (acc[k + 1] - acc[k]) / dt;  // d̈ = a0 + j s
  g.acc = a0 + j * s;
  g.vel = vel[k] + a0 * s + j * s * s / 2;
  g.disp = disp[k] + vel[k] * s + a0 * s * s / 2 + j * s * s * s / 6;
  return g;
}

void integrate_with_baseline(GroundMotion& g) {
  const std::size_t n = g.acc.size();
  const double h = g.dt;
  auto integrate = [&] {
    g.vel.assign(n, 0.0);
    g.disp.assign(n, 0.0);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      g.vel[k + 1] = g.vel[k] + h * (g.acc[k] + g.acc[k + 1]) / 2;
      g.disp[k + 1] = g.disp[k] + g.vel[k] * h + h * h * (g.acc[k] / 3 + g.acc[k + 1] / 6);
    }
  };
  integrate();
  if (n < 2) return;
  // Solve c0 T + c1 T²/2 = v_N, c0 T²/2 + c1 T³/6 = d_N for the baseline.
  const double T = (n - 1) * h, vN = g.vel.back(), dN = g.disp.back();
  const double c0 = -2 * vN / T + 6 * dN / (T * T);
  const double c1 = 6 * vN / (T * T) - 12 * dN / (T * T * T);
  for (std::size_t k = 0; k < n; ++k) g.acc[k] -= c0 + c1 * (k * h);
  integrate();
}

GroundMotion read_at2(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<std::string> head;
  std::string line;
  std::size_t ln = 0;
  long npts = 0;
  double dt = 0;
  while (head.size() < 4 && std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    head.push_back(line);
    ++ln;
  }
  if (head.size() < 4)
    fail(path, ln, "the file ends inside the 4-line header (text, text, units, NPTS/DT)");
  if (!npts_dt(head[3], npts, dt)) {
    long n2;
    double d2;
    for (int i = 0; i < 3; ++i)
      if (npts_dt(head[i], n2, d2))
        fail(path, 4, "expected the NPTS/DT line here but found it on line " +
                          std::to_string(i + 1) + ": a header line is missing");
    fail(path, 4, "expected 'NPTS= <n>, DT= <dt> SEC' or '<n> <dt> NPTS, DT', got '" + head[3] + "'");
  }
  if (npts <= 0) fail(path, 4, "NPTS must be positive, got " + std::to_string(npts));
  if (!(dt > 0)) fail(path, 4, "DT must be positive");
  // Line 3 names the units ("... IN UNITS OF G"); anything but g is refused.
  const std::string units = upper(head[2]);
  if (const auto u = units.find("UNITS OF"); u != std::string::npos) {
    const auto w = tokens(units.substr(u + 8), " \t.,");
    if (!w.empty() && w[0] != "G")
      fail(path, 3, "only accelerations in units of g are supported: '" + head[2] + "'");
  }

  GroundMotion g;
  g.dt = dt;
  g.name = std::filesystem::path(path).stem().string();
  g.acc.reserve(static_cast<std::size_t>(std::min(npts, 1L << 20)));  // NPTS is the file's claim, checked below
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (const auto& tok : tokens(line, " \t,")) {
      double v;
      if (!number(tok, v)) fail(path, ln, "not a number: '" + tok + "'");
      if (static_cast<long>(g.acc.size()) == npts)
        fail(path, ln, "more values than NPTS = " + std::to_string(npts));
      if (!std::isfinite(v * kGravity)) fail(path, ln, "'" + tok + "' g is not a finite acceleration in m/s^2");
      g.acc.push_back(v * kGravity);
    }
  }
  if (static_cast<long>(g.acc.size()) != npts)
    fail(path, ln, "NPTS = " + std::to_string(npts) + " but the file ends after " +
                       std::to_string(g.acc.size()) + " values");
  integrate_with_baseline(g);
  for (std::size_t k = 0; k < g.acc.size(); ++k)
    if (!std::isfinite(g.vel[k]) || !std::isfinite(g.disp[k]))
      fail(path, ln, "the record's velocity or displacement overflows at sample " + std::to_string(k + 1) +
                         " (accelerations too large to integrate in double)");
  return g;
}

GroundMotion synthetic_record(std::uint64_t seed, double duration, double dt, double pga_g) {
  if (!(dt > 0) || !(duration > 0)) throw std::invalid_argument("synthetic_record: dt, duration > 0");
  const KTCP f;
  const double t1 = 0.1 * duration, t2 = 0.4 * duration;
  const double c = -std::log(0.05) / (duration - t2);
  const std::size_t n = static_cast<std::size_t>(std::llround(duration / dt)) + 1;
  std::mt19937_64 rng(seed);
  auto unit = [&] { return (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53; };  // (0, 1]
  GroundMotion g;
  g.dt = dt;
  g.name = "synthetic KT-CP seed " + std::to_string(seed);
  g.acc.resize(n);
  constexpr int N = 4;
  double x[N] = {0, 0, 0, 0}, k1[N], k2[N], k3[N], k4[N], tmp[N];
  for (std::size_t k = 0; k < n; ++k) {
    const double t = k * dt;
    const double env = t < t1 ? (t / t1) * (t / t1) : t <= t2 ? 1.0 : std::exp(-c * (t - t2));
    g.acc[k] = env * f.out(x);
    // Unit-intensity white noise held over [t, t + dt): N(0, 1)/√dt.
    const double r = std::sqrt(-2 * std::log(unit()));
    const double w = r * std::cos(2 * kPi * unit()) / std::sqrt(dt);
    f.rhs(w, x, k1);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + dt / 2 * k1[i];
    f.rhs(w, tmp, k2);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + dt / 2 * k2[i];
    f.rhs(w, tmp, k3);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + dt * k3[i];
    f.rhs(w, tmp, k4);
    for (int i = 0; i < N; ++i) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  integrate_with_baseline(g);
  double peak = 0;
  for (double a : g.acc) peak = std::max(peak, std::abs(a));
  const double scale = peak > 0 ? pga_g * kGravity / peak : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    g.acc[k] *= scale;
    g.vel[k] *= scale;
    g.disp[k] *= scale;
  }
  return g;
}

}  // namespace tfgen::rt

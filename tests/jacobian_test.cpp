// tfgen --jacobian (issue 14): jacobian(in, par, jac) of the tuning-functions
// controllers n = ρ = 3 and n = ρ = 4 (all four variants), of the robust
// design n = 4, ρ = 2 (C++ double, its only variant) and of two convex
// controllers (Example 6.4 by tfgen sos, the pendulum by tfgen lmi), written
// by the tfgen binary, compiled strictly (C99 -pedantic, C++17, -Wall -Wextra
// -Wconversion -Wshadow -Werror) and loaded, at seeded random points against
//   - the DAG's derivatives ∂out[k]/∂in[i] evaluated in CLN at 50 digits:
//     |J − ref| ≤ 1e-12 · max over the points of |ref| (per entry, as eval_test);
//   - central differences of the generated eval (Ridders' extrapolation):
//     |J − FD| ≤ 1e-6 (1 + |J|), at the points where every |out| ≤ 1e6
//     (n = ρ = 4 exceeds that at seven points in eight, up to 1e27: no
//     difference of doubles resolves such a law, and float overflows);
//   - the manifest's "jacobian": its nonzeros are the entries observed nonzero
//     (none missing), every other entry is exactly 0;
//   - C double = C++ double and C float = C++ float bit for bit; float within
//     1e-5 of double, normwise per output, max_i |Jf − J| ≤ 1e-5 (1 + max_i |J|);
// and the header and manifest with --jacobian are those without it, plus the
// jacobian (eval untouched). --forward-jacobian (n = ρ = 3, and 4 with its
// bodies in part functions): the same CLN bound, exactly 0 outside the
// emitted pattern, within 1e-12 of the emitted jacobian, eval bit for bit.
#include "robust_support.hpp"

#include "emit/dag.hpp"
#include "emit/evaluate.hpp"
#include "emit/from_ginac.hpp"
#include "emit/unit.hpp"
#include "tf/design.hpp"
#include "tf/generate.hpp"
#include "tf/layout.hpp"

#include <catch2/catch.hpp>
#include <cln/dfloat.h>
#include <cln/float.h>
#include <cln/real.h>
#include <dlfcn.h>
#include <ginac/ginac.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace tfgen;
using namespace tfgen_test;
namespace fs = std::filesystem;

namespace {

const cln::float_format_t kDigits50 = cln::float_format(50);
cln::cl_F f50(double x) { return cln::cl_float(cln::cl_DF(x), kDigits50); }

// ---- Files, commands, compilers ------------------------------------------

struct TempDir {
  fs::path path;
  TempDir() {
    static int count = 0;
    path = fs::temp_directory_path() / ("tfgen_jacobian_test_" + std::to_string(::getpid()) + "_" + std::to_string(count++));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void run(const std::string& command) {
  INFO(command);
  REQUIRE(std::system(command.c_str()) == 0);
}

std::string flags_of(const Variant& v) {
  return std::string(v.lang == Lang::C ? " --lang c" : "") + (v.scalar == Scalar::Float ? " --scalar float" : "");
}
std::string id_of(const Variant& v) {
  return std::string(v.lang == Lang::C ? "c" : "cpp") + (v.scalar == Scalar::Float ? "_f" : "_d");
}
const Variant kCppD{Lang::Cpp, Scalar::Double}, kCppF{Lang::Cpp, Scalar::Float};
const Variant kCD{Lang::C, Scalar::Double}, kCF{Lang::C, Scalar::Float};

// One generated controller: `command` (tfgen's arguments but --out) run
// with and without --jacobian into dir/jac and dir/plain; `name` is the
// controller's namespace (C: prefix).
struct Header {
  Variant variant;
  std::string name;
  fs::path dir;
  std::string id;  // prefix of the wrappers ID_eval, ID_jacobian
  fs::path file(const char* which) const {
    return dir / which / (name + (variant.lang == Lang::C ? ".h" : ".hpp"));
  }
  fs::path manifest(const char* which) const { return dir / which / (name + ".json"); }
};

Header generate(const std::string& command, const std::string& name, const Variant& v, const fs::path& root,
                const std::string& case_id) {
  Header h{v, name, root / (case_id + "_" + id_of(v)), case_id + "_" + id_of(v)};
  const std::string tfgen = TFGEN_TFGEN;
  run(tfgen + " " + command + flags_of(v) + " --jacobian --out " + (h.dir / "jac").string() + " > /dev/null");
  run(tfgen + " " + command + flags_of(v) + " --out " + (h.dir / "plain").string() + " > /dev/null");
  return h;
}

// The exported ID_eval and ID_jacobian of a header.
std::string wrapper_source(const Header& h) {
  const std::string T = h.variant.scalar == Scalar::Float ? "float" : "double";
  const std::string sig = "(const " + T + "* in, const " + T + "* par, " + T + "* out)";
  const std::string inc = "#include \"" + h.file("jac").string() + "\"\n";
  if (h.variant.lang == Lang::C)
    return inc + "void " + h.id + "_eval" + sig + ";\nvoid " + h.id + "_jacobian" + sig + ";\n" +
           "void " + h.id + "_eval" + sig + " { " + h.name + "_eval(in, par, out); }\n" +
           "void " + h.id + "_jacobian" + sig + " { " + h.name + "_jacobian(in, par, out); }\n";
  return inc + "extern \"C\" void " + h.id + "_eval" + sig + " { " + h.name + "::eval(in, par, out); }\n" +
         "extern \"C\" void " + h.id + "_jacobian" + sig + " { " + h.name + "::jacobian(in, par, out); }\n";
}

// Every header's wrapper compiled strictly (-O0: the n = ρ = 4 jacobian has
// 10 000 temporaries, which g++ -O1 takes two minutes over), one shared object.
class Library {
 public:
  Library(const std::vector<Header>& headers, const fs::path& dir) {
    const std::string strict = " -O0 -fPIC -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror";
    std::string objects;
    for (const Header& h : headers) {
      const bool c = h.variant.lang == Lang::C;
      const fs::path src = dir / (h.id + (c ? ".c" : ".cpp")), obj = dir / (h.id + ".o");
      std::ofstream(src) << wrapper_source(h);
      run(std::string(c ? TFGEN_TEST_CC " -std=c99" : TFGEN_TEST_CXX " -std=c++17 -fno-exceptions -fno-rtti") + strict +
          " -c " + src.string() + " -o " + obj.string());
      objects += " " + obj.string();
    }
    const fs::path so = dir / "jacobians.so";
    run(std::string(TFGEN_TEST_CXX) + " -shared" + objects + " -lm -o " + so.string());
    so_ = ::dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    REQUIRE(so_ != nullptr);
  }
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  ~Library() { ::dlclose(so_); }

  template <class T>
  using Fn = void (*)(const T*, const T*, T*);
  template <class T>
  Fn<T> fn(const Header& h, const char* what) const {
    const auto f = reinterpret_cast<Fn<T>>(::dlsym(so_, (h.id + "_" + what).c_str()));
    REQUIRE(f != nullptr);
    return f;
  }

 private:
  void* so_ = nullptr;
};

// ---- The problems ------------------------------------------------------------

struct Point {
  std::vector<double> in, par;
};

// A controller and what the test knows of it independently of the code.
struct Problem {
  std::string what;
  std::size_t n_in = 0, n_out = 0;
  std::vector<std::string> in_names, out_names;
  std::function<Point(std::mt19937_64&)> point;
  // ∂out[k]/∂in[i] at k * n_in + i, CLN at 50 digits.
  std::function<std::vector<cln::cl_F>(const Point&)> reference;
  std::vector<Header> headers;  // headers[0]: C++ double
};

// The DAG's Jacobian of `outs`, dense (zero nodes where it is zero).
std::vector<NodeId> dense_jacobian(Dag& dag, const std::vector<NodeId>& outs, std::size_t n_in) {
  std::vector<NodeId> J;
  for (NodeId o : outs)
    for (std::size_t i = 0; i < n_in; ++i) J.push_back(dag.diff(o, static_cast<std::uint32_t>(i)));
  return J;
}

// eval_test's points, but inputs in [-1/2, 1/2], d_i in [0.1, 0.5] and the
// sign of ρ̂ that of b_m; Γ symmetric positive definite.
Point ideal_point(std::mt19937_64& rng, const Layout& L) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), half(-0.5, 0.5), pos(0.5, 1.5), kd(1.0, 3.0), dd(0.1, 0.5);
  Point p{std::vector<double>(L.in.size()), std::vector<double>(L.par.size())};
  for (auto& x : p.in) x = half(rng);
  for (int i = 1; i <= L.n; ++i) p.par[L.slot(L.k(i))] = kd(rng);
  for (int i = 1; i <= L.rho; ++i) p.par[L.slot(L.c(i))] = pos(rng), p.par[L.slot(L.d(i))] = dd(rng);
  std::vector<double> A(static_cast<std::size_t>(L.q * L.q));
  for (auto& a : A) a = u(rng);
  for (int i = 0; i < L.q; ++i)
    for (int j = 0; j < L.q; ++j) {
      double s = i == j ? 1.0 : 0.0;
      for (int k = 0; k < L.q; ++k) s += A[i * L.q + k] * A[j * L.q + k] / L.q;
      p.par[L.slot(L.Gamma(i + 1, j + 1))] = s;
    }
  p.par[L.slot(L.gamma())] = pos(rng);
  p.par[L.slot(L.sgn_b())] = u(rng) < 0 ? -1.0 : 1.0;
  p.in[L.rho_hat()] = p.par[L.slot(L.sgn_b())] * pos(rng);
  return p;
}

// robust_test's points: the σ regions of θ̂ and ρ̂ in turn (‖θ̂‖/M_θ and
// |ρ̂|/M_ρ are 0.77, 1.43 or 2.5: far from the switches at 1 and 2, where J
// is continuous but not differentiable).
Point robust_point(std::mt19937_64& rng, const Layout& L, int trial) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), pos(0.5, 1.5);
  Point p{std::vector<double>(L.in.size()), std::vector<double>(L.par.size())};
  for (auto& x : p.in) x = U(rng);
  p.in[L.rho_hat()] = (trial % 2 ? -1 : 1) * pos(rng);
  for (auto& x : p.par) x = pos(rng);
  for (int i = 0; i < L.q; ++i)
    for (int j = 0; j < L.q; ++j) p.par[L.slot(L.Gamma(i + 1, j + 1))] = i == j ? pos(rng) : 0.0;
  p.par[L.slot(L.sgn_b())] = trial % 3 ? 1.0 : -1.0;
  double s2 = 0;
  for (int j = 1; j <= L.q; ++j) s2 += p.in[L.theta_hat(j)] * p.in[L.theta_hat(j)];
  const double f[3] = {1.3, 0.7, 0.4};
  p.par[L.slot(L.M_theta())] = std::sqrt(s2) * f[trial % 3];
  p.par[L.slot(L.M_rho())] = std::fabs(p.in[L.rho_hat()]) * f[(trial / 3) % 3];
  return p;
}

// tfgen --n N --rho R [--design robust]: the design derived here again, its
// Jacobian on its own DAG, evaluated in CLN (the robust design's σ from its
// definition, robust_support.hpp).
Problem tf_problem(int n, int rho, DesignKind design, const std::vector<Variant>& variants, const fs::path& root) {
  const bool robust = design == DesignKind::Robust;
  const std::string id = "n" + std::to_string(n) + "_rho" + std::to_string(rho) + (robust ? "_robust" : "");
  const std::shared_ptr<Design> d = derive(make_spec(n, rho, "", design, ""));
  const Layout& L = d->layout;
  Problem p;
  p.what = "tfgen --n " + std::to_string(n) + " --rho " + std::to_string(rho) + (robust ? " --design robust" : "");
  p.n_in = L.in.size(), p.n_out = L.out.size();
  p.in_names = L.in, p.out_names = L.out;
  auto trial = std::make_shared<int>(0);
  p.point = [d, robust, trial](std::mt19937_64& rng) {
    return robust ? robust_point(rng, d->layout, (*trial)++) : ideal_point(rng, d->layout);
  };
  const auto J = std::make_shared<std::vector<NodeId>>(dense_jacobian(*d->dag, d->out, L.in.size()));
  p.reference = [d, J](const Point& x) {
    const Layout& L = d->layout;
    std::vector<cln::cl_F> aux;
    if (L.robust) {
      std::vector<F> in, par;
      for (double v : x.in) in.push_back(fl(v));
      for (double v : x.par) par.push_back(fl(v));
      F s2 = fl(0.0);
      for (int j = 1; j <= L.q; ++j) s2 = s2 + in[L.theta_hat(j)] * in[L.theta_hat(j)];
      for (const F& a : aux_values(L, in, par, d->sigma_smoothness, F(cln::sqrt(s2)))) aux.push_back(cln::cl_float(a, kDigits50));
    }
    return evaluate<cln::cl_F>(
        *d->dag, *J,
        [&](std::uint32_t v) {
          if (L.is_input(v)) return f50(x.in[v]);
          if (L.is_aux(v)) return aux[v - L.in.size()];
          return f50(x.par[L.slot(v)]);
        },
        [](const Rational& r) { return cln::cl_float(r, kDigits50); });
  };
  const std::string command = p.what.substr(6) + " --name jac_" + id;
  for (const Variant& v : variants) p.headers.push_back(generate(command, "jac_" + id, v, root, id));
  return p;
}

// tfgen sos|lmi FILE: u from its manifest's exact coefficients (sos: c/a;
// lmi: K_exact x) through from_ginac, its Jacobian on that DAG, in CLN.
Problem convex_problem(const std::string& kind, const std::string& example, const std::vector<Variant>& variants,
                       const fs::path& root) {
  Problem p;
  p.what = "tfgen " + kind + " examples/convex/" + example + ".json";
  const std::string command = kind + " " + TFGEN_SOURCE_DIR + "/examples/convex/" + example + ".json";
  for (const Variant& v : variants) p.headers.push_back(generate(command, example, v, root, example));
  const auto problem = nlohmann::json::parse(read_text(TFGEN_SOURCE_DIR "/examples/convex/" + example + ".json"));
  p.in_names = problem["states"].get<std::vector<std::string>>();
  p.out_names = problem["inputs"].get<std::vector<std::string>>();
  p.n_in = p.in_names.size(), p.n_out = p.out_names.size();
  const auto m = nlohmann::json::parse(read_text(p.headers[0].manifest("jac")));
  REQUIRE(read_text(p.headers[0].file("jac")).find("constexpr int N_PAR = 0;") != std::string::npos);

  GiNaC::symtab table;
  std::vector<std::pair<GiNaC::symbol, std::uint32_t>> vars;
  std::vector<GiNaC::ex> x;
  for (std::size_t i = 0; i < p.n_in; ++i) {
    vars.emplace_back(GiNaC::symbol(p.in_names[i]), static_cast<std::uint32_t>(i));
    table[p.in_names[i]] = vars.back().first;
    x.push_back(vars.back().first);
  }
  GiNaC::parser parse(table, true);
  std::vector<GiNaC::ex> u;
  const auto& ctl = m["controller"];
  for (std::size_t k = 0; k < p.n_out; ++k) {
    GiNaC::ex uk = 0;
    if (kind == "sos") uk = parse(ctl["c"][k].get<std::string>()) / parse(ctl["a"].get<std::string>());
    else
      for (std::size_t i = 0; i < p.n_in; ++i) uk += parse(ctl["K_exact"][k][i].get<std::string>()) * x[i];
    u.push_back(uk);
  }
  const auto dag = std::make_shared<Dag>();
  std::vector<NodeId> outs;
  for (const GiNaC::ex& uk : u) outs.push_back(from_ginac(*dag, uk, vars));
  const auto J = std::make_shared<std::vector<NodeId>>(dense_jacobian(*dag, outs, p.n_in));
  p.point = [n = p.n_in](std::mt19937_64& rng) {
    std::uniform_real_distribution<double> U(-3.0, 3.0);
    Point pt{std::vector<double>(n), {}};
    for (auto& v : pt.in) v = U(rng);
    return pt;
  };
  p.reference = [dag, J](const Point& pt) {
    return evaluate<cln::cl_F>(
        *dag, *J, [&](std::uint32_t v) { return f50(pt.in[v]); },
        [](const Rational& r) { return cln::cl_float(r, kDigits50); });
  };
  return p;
}

// ---- The checks --------------------------------------------------------------

// The header less its jacobian: the block up to the end of the namespace
// (C: of extern "C") and " --jacobian" on the Regenerate line.
std::string without_jacobian(std::string text, const Header& h) {
  const bool c = h.variant.lang == Lang::C;
  const std::size_t a = text.find(c ? "\n/* " + h.name + "_jacobian(in, par, jac) computes"
                                    : std::string("\n// jacobian(in, par, jac) computes"));
  REQUIRE(a != std::string::npos);
  const std::size_t b = text.find(c ? "\n#ifdef __cplusplus\n}" : "\n}  // namespace", a);
  REQUIRE(b != std::string::npos);
  text.erase(a, b - a);
  const std::size_t f = text.find(" --jacobian\n");
  REQUIRE(f != std::string::npos);
  return text.erase(f, std::strlen(" --jacobian"));
}

// The number before " arithmetic operations" in the jacobian's comment.
long header_ops(const std::string& text) {
  const std::size_t at = text.find(" arithmetic operations", text.find("jacobian(in, par, jac) computes"));
  REQUIRE(at != std::string::npos);
  const std::size_t from = text.find_last_not_of("0123456789", at - 1) + 1;
  return std::stol(text.substr(from, at - from));
}

long count(const std::string& text, const std::string& what) {
  long c = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++c;
  return c;
}

using Pattern = std::set<std::pair<std::size_t, std::size_t>>;

// The files with --jacobian are those without, plus the jacobian; the
// manifest's "jacobian" names the slots, counts what the header counts and
// lists what it assigns. Returns the pattern.
Pattern check_files(const Problem& p, const Header& h) {
  INFO(p.what << flags_of(h.variant));
  const std::string text = read_text(h.file("jac"));
  CHECK(without_jacobian(text, h) == read_text(h.file("plain")));
  auto m = nlohmann::json::parse(read_text(h.manifest("jac")));
  REQUIRE(m.contains("jacobian"));
  const nlohmann::json jac = m["jacobian"];
  m.erase("jacobian");
  CHECK(m == nlohmann::json::parse(read_text(h.manifest("plain"))));
  CHECK(jac["rows"].get<std::vector<std::string>>() == p.out_names);
  CHECK(jac["cols"].get<std::vector<std::string>>() == p.in_names);
  CHECK(jac["ops"].get<long>() == header_ops(text));
  Pattern pattern;
  for (const auto& e : jac["nonzeros"]) pattern.emplace(e[0].get<std::size_t>(), e[1].get<std::size_t>());
  CHECK(pattern.size() == jac["nonzeros"].size());
  CHECK(count(text, "\n  jac[") == static_cast<long>(pattern.size()));
  for (const auto& [k, i] : pattern) CHECK((k < p.n_out && i < p.n_in));
  return pattern;
}

template <class T>
std::vector<T> call(Library::Fn<T> f, const std::vector<T>& in, const std::vector<T>& par, std::size_t n) {
  std::vector<T> out(n, std::numeric_limits<T>::quiet_NaN());  // jacobian must zero what it does not assign
  f(in.data(), par.data(), out.data());
  return out;
}

// Central differences of eval, extrapolated to h → 0 by Ridders' method
// (Numerical Recipes, dfridr): steps h_l = 0.01 / 1.4^l, l < 10, the
// Neville tableau of D(h) = (f(x + h) − f(x − h)) / 2h per output, and the
// entry whose error estimate is smallest.
std::vector<double> finite_differences(Library::Fn<double> eval, const Problem& p, const Point& x) {
  constexpr int kLevels = 10;
  constexpr double kShrink = 1.4;
  std::vector<double> fd(p.n_out * p.n_in);
  for (std::size_t i = 0; i < p.n_in; ++i) {
    std::vector<std::vector<double>> D;  // D[l][k]
    for (int l = 0; l < kLevels; ++l) {
      std::vector<double> plus = x.in, minus = x.in;
      const double h = 0.01 / std::pow(kShrink, l);
      plus[i] += h, minus[i] -= h;
      const auto a = call(eval, plus, x.par, p.n_out), b = call(eval, minus, x.par, p.n_out);
      D.emplace_back(p.n_out);
      for (std::size_t k = 0; k < p.n_out; ++k) D[l][k] = (a[k] - b[k]) / (plus[i] - minus[i]);
    }
    for (std::size_t k = 0; k < p.n_out; ++k) {
      std::vector<std::vector<double>> T(kLevels, std::vector<double>(kLevels));
      double best = D[0][k], err = std::numeric_limits<double>::max();
      T[0][0] = D[0][k];
      for (int l = 1; l < kLevels; ++l) {
        T[0][l] = D[l][k];
        double fac = kShrink * kShrink;
        for (int j = 1; j <= l; ++j, fac *= kShrink * kShrink) {
          T[j][l] = (T[j - 1][l] * fac - T[j - 1][l - 1]) / (fac - 1);
          const double e = std::max(std::fabs(T[j][l] - T[j - 1][l]), std::fabs(T[j][l] - T[j - 1][l - 1]));
          if (e <= err) err = e, best = T[j][l];
        }
        if (std::fabs(T[l][l] - T[l - 1][l - 1]) >= 2 * err) break;  // rounding took over
      }
      fd[k * p.n_in + i] = best;
    }
  }
  return fd;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::vector<float> to_float(const std::vector<double>& v) {
  std::vector<float> f;
  for (double x : v) f.push_back(static_cast<float>(x));
  return f;
}
std::vector<double> to_double(const std::vector<float>& v) { return std::vector<double>(v.begin(), v.end()); }

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

void check_problem(const Problem& p, int points) {
  INFO(p.what);
  TempDir build;
  const Library lib(p.headers, build.path);
  std::vector<Pattern> patterns;
  for (const Header& h : p.headers) patterns.push_back(check_files(p, h));
  for (const Pattern& q : patterns) CHECK(q == patterns[0]);  // every variant, one pattern
  const Pattern& pattern = patterns[0];

  const Header& main = p.headers[0];
  REQUIRE((main.variant.lang == Lang::Cpp && main.variant.scalar == Scalar::Double));
  const auto eval = lib.fn<double>(main, "eval"), jacobian = lib.fn<double>(main, "jacobian");
  const std::size_t N = p.n_out * p.n_in;
  std::vector<double> max_ref(N, 0), max_err(N, 0), max_fd(N, 0);
  double worst_fd = 0, worst_float = 0;
  long outside = 0, c_differs = 0, float_c_differs = 0;
  int drawn = 0, moderate = 0;
  std::mt19937_64 rng(20260614);
  while (moderate < points) {
    REQUIRE(drawn < 20 * points);
    ++drawn;
    const Point x = p.point(rng);
    const std::vector<double> J = call(jacobian, x.in, x.par, N), out = call(eval, x.in, x.par, p.n_out);
    const std::vector<cln::cl_F> ref = p.reference(x);
    for (std::size_t e = 0; e < N; ++e) {
      REQUIRE(std::isfinite(J[e]));
      max_ref[e] = std::max(max_ref[e], std::fabs(cln::double_approx(ref[e])));
      max_err[e] = std::max(max_err[e], cln::double_approx(cln::abs(ref[e] - f50(J[e]))));
      if (!pattern.count({e / p.n_in, e % p.n_in}) && J[e] != 0) ++outside;
    }
    for (const Header& h : p.headers)  // C = C++ bit for bit
      if (&h != &main && h.variant.scalar == Scalar::Double) {
        c_differs += !same_bits(call(lib.fn<double>(h, "jacobian"), x.in, x.par, N), J);
        c_differs += !same_bits(call(lib.fn<double>(h, "eval"), x.in, x.par, p.n_out), out);
      }
    // Differences of doubles and float resolve a Jacobian only where the
    // outputs are moderate (n = rho = 4 reaches 1e27 at these points).
    if (max_abs(out) > 1e6) continue;
    ++moderate;
    const std::vector<double> fd = finite_differences(eval, p, x);
    for (std::size_t e = 0; e < N; ++e) {
      max_fd[e] = std::max(max_fd[e], std::fabs(fd[e]));
      worst_fd = std::max(worst_fd, std::fabs(J[e] - fd[e]) / (1 + std::fabs(J[e])));
    }
    // Float at the point rounded to float, against double there.
    const std::vector<float> in_f = to_float(x.in), par_f = to_float(x.par);
    const std::vector<double> J_at_f = call(jacobian, to_double(in_f), to_double(par_f), N);
    std::vector<float> J_cpp_f, J_c_f;
    for (const Header& h : p.headers) {
      if (h.variant.scalar != Scalar::Float) continue;
      const std::vector<float> Jf = call(lib.fn<float>(h, "jacobian"), in_f, par_f, N);
      (h.variant.lang == Lang::C ? J_c_f : J_cpp_f) = Jf;
      for (std::size_t k = 0; k < p.n_out; ++k) {  // normwise per output: max_i |Jf − J| / (1 + max_i |J|)
        double error = 0, size = 0;
        for (std::size_t e = k * p.n_in; e < (k + 1) * p.n_in; ++e)
          error = std::max(error, std::fabs(Jf[e] - J_at_f[e])), size = std::max(size, std::fabs(J_at_f[e]));
        worst_float = std::max(worst_float, error / (1 + size));
      }
    }
    if (!J_c_f.empty() && !J_cpp_f.empty()) float_c_differs += !same_bits(J_c_f, J_cpp_f);
  }
  double worst = 0;
  Pattern observed, observed_fd;
  for (std::size_t e = 0; e < N; ++e) {
    worst = std::max(worst, max_ref[e] > 0 ? max_err[e] / max_ref[e] : max_err[e]);
    if (max_ref[e] > 1e-30) observed.emplace(e / p.n_in, e % p.n_in);
    if (max_fd[e] > 1e-6) observed_fd.emplace(e / p.n_in, e % p.n_in);
  }
  std::printf("jacobian of %s: %zu of %zu entries nonzero; at %d points, worst relative error vs CLN-50 %.2e; at the "
              "%d with |out| <= 1e6, vs central differences %.2e, float vs double %.2e (normwise per output)\n",
              p.what.c_str(), pattern.size(), N, drawn, worst, moderate, worst_fd, worst_float);
  CHECK(worst <= 1e-12);
  CHECK(worst_fd <= 1e-6);
  CHECK(pattern == observed);  // the nonzeros, no more
  CHECK(std::includes(pattern.begin(), pattern.end(), observed_fd.begin(), observed_fd.end()));  // none missing
  CHECK(outside == 0);
  CHECK(c_differs == 0);
  CHECK(float_c_differs == 0);
  CHECK(worst_float <= 1e-5);
}

// ---- By forward mode (--forward-jacobian) -------------------------------------

// tfgen --n N --rho N --forward-jacobian into dir/jac, and without into
// dir/plain, named fwd_ID; `part_lines` > 0: bodies of more than that many
// assignments in part functions of that many (TFGEN_PART_LINES).
Header forward_header(int n, int part_lines, const fs::path& root) {
  const std::string id = "fwd_n" + std::to_string(n);
  Header h{kCppD, id, root / id, id};
  const std::string command = (part_lines > 0 ? "TFGEN_PART_LINES=" + std::to_string(part_lines) + " " : std::string()) +
                              TFGEN_TFGEN + " --n " + std::to_string(n) + " --rho " + std::to_string(n) + " --name " + id;
  run(command + " --forward-jacobian --out " + (h.dir / "jac").string() + " > /dev/null");
  run(command + " --out " + (h.dir / "plain").string() + " > /dev/null");
  return h;
}

// The header less its forward-mode block is the header without a jacobian
// (eval untouched); the manifest adds "jacobian" with its method.
void check_forward_files(const Problem& p, const Header& f) {
  std::string text = read_text(f.file("jac"));
  const std::size_t a = text.find("\n// jacobian(in, par, jac) computes"), b = text.find("\n}  // namespace " + f.name);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  CHECK(text.find("namespace fwd {", a) < b);
  text.erase(a, b - a);
  const std::size_t at = text.find(" --forward-jacobian\n");
  REQUIRE(at != std::string::npos);
  CHECK(text.erase(at, std::strlen(" --forward-jacobian")) == read_text(f.file("plain")));
  auto m = nlohmann::json::parse(read_text(f.manifest("jac")));
  REQUIRE(m.contains("jacobian"));
  const nlohmann::json jac = m["jacobian"];
  m.erase("jacobian");
  CHECK(m == nlohmann::json::parse(read_text(f.manifest("plain"))));
  CHECK(jac["method"] == "forward mode");
  CHECK(jac["rows"].get<std::vector<std::string>>() == p.out_names);
  CHECK(jac["cols"].get<std::vector<std::string>>() == p.in_names);
}

void check_forward(const Problem& p, const Header& f, int points) {
  INFO(p.what << " --forward-jacobian");
  check_forward_files(p, f);
  const Header& emitted = p.headers[0];
  const Pattern pattern = check_files(p, emitted);
  TempDir build;
  const Library lib({emitted, f}, build.path);
  const auto eval = lib.fn<double>(f, "eval"), jacobian = lib.fn<double>(f, "jacobian");
  const auto eval_e = lib.fn<double>(emitted, "eval"), jacobian_e = lib.fn<double>(emitted, "jacobian");
  const std::size_t N = p.n_out * p.n_in;
  std::vector<double> max_ref(N, 0), max_err(N, 0), max_diff(N, 0);
  long outside = 0, eval_differs = 0;
  std::mt19937_64 rng(20261224);
  for (int t = 0; t < points; ++t) {
    const Point x = p.point(rng);
    const std::vector<double> J = call(jacobian, x.in, x.par, N), Je = call(jacobian_e, x.in, x.par, N);
    eval_differs += !same_bits(call(eval, x.in, x.par, p.n_out), call(eval_e, x.in, x.par, p.n_out));
    const std::vector<cln::cl_F> ref = p.reference(x);
    for (std::size_t e = 0; e < N; ++e) {
      REQUIRE(std::isfinite(J[e]));
      max_ref[e] = std::max(max_ref[e], std::fabs(cln::double_approx(ref[e])));
      max_err[e] = std::max(max_err[e], cln::double_approx(cln::abs(ref[e] - f50(J[e]))));
      max_diff[e] = std::max(max_diff[e], std::fabs(J[e] - Je[e]));
      if (!pattern.count({e / p.n_in, e % p.n_in}) && J[e] != 0) ++outside;
    }
  }
  double worst = 0, worst_diff = 0;
  for (std::size_t e = 0; e < N; ++e) {
    worst = std::max(worst, max_ref[e] > 0 ? max_err[e] / max_ref[e] : max_err[e]);
    worst_diff = std::max(worst_diff, max_ref[e] > 0 ? max_diff[e] / max_ref[e] : max_diff[e]);
  }
  std::printf("forward-mode jacobian of %s: at %d points, worst relative error vs CLN-50 %.2e, vs the emitted "
              "jacobian %.2e\n", p.what.c_str(), points, worst, worst_diff);
  CHECK(worst <= 1e-12);
  CHECK(worst_diff <= 1e-12);
  CHECK(outside == 0);
  CHECK(eval_differs == 0);
}

}  // namespace

TEST_CASE("jacobian: n = rho = 3, every variant", "[jacobian]") {
  TempDir gen;
  check_problem(tf_problem(3, 3, DesignKind::Ideal, {kCppD, kCD, kCppF, kCF}, gen.path), 20);
}

TEST_CASE("jacobian: n = rho = 4, every variant", "[jacobian]") {
  TempDir gen;
  check_problem(tf_problem(4, 4, DesignKind::Ideal, {kCppD, kCD, kCppF, kCF}, gen.path), 20);
}

TEST_CASE("jacobian: the robust design, n = 4, rho = 2, in its three sigma regions", "[jacobian]") {
  TempDir gen;
  check_problem(tf_problem(4, 2, DesignKind::Robust, {kCppD}, gen.path), 27);
}

TEST_CASE("jacobian: Example 6.4 (tfgen sos), every variant", "[jacobian]") {
  TempDir gen;
  check_problem(convex_problem("sos", "ex6_4", {kCppD, kCD, kCppF, kCF}, gen.path), 50);
}

TEST_CASE("jacobian: the pendulum (tfgen lmi), C++ and C", "[jacobian]") {
  TempDir gen;
  check_problem(convex_problem("lmi", "pendulum", {kCppD, kCD, kCppF}, gen.path), 50);
}

TEST_CASE("jacobian: by forward mode, n = rho = 3 and 4, against CLN and the emitted one", "[jacobian]") {
  for (int n : {3, 4}) {
    TempDir gen;
    const Problem p = tf_problem(n, n, DesignKind::Ideal, {kCppD}, gen.path);
    // n = 4 in part functions of 200 (its eval, 947 assignments, is one function by default): on duals too.
    const Header f = forward_header(n, n == 4 ? 200 : 0, gen.path);
    CHECK((read_text(f.file("jac")).find("const double* par, Dual* mid, Dual* out)") != std::string::npos) == (n == 4));
    check_forward(p, f, 20);
  }
}

TEST_CASE("jacobian: tfsim's Auto takes forward mode above 500 temporaries of eval", "[jacobian]") {
  OutputOptions opt;
  opt.jacobian = true, opt.jacobian_mode = JacobianMode::Auto;
  const Generated g3 = tfgen::generate(make_spec(3, 3, "", DesignKind::Ideal, ""), opt);
  const Generated g4 = tfgen::generate(make_spec(4, 4, "", DesignKind::Ideal, ""), opt);
  CHECK(g3.temps <= kForwardAboveTemps);
  CHECK(g4.temps > kForwardAboveTemps);
  CHECK(!g3.forward_jacobian);
  CHECK(g3.header.find("namespace fwd {") == std::string::npos);
  CHECK(g3.header.find("Regenerate: tfgen --n 3 --rho 3 --jacobian\n") != std::string::npos);
  CHECK(g4.forward_jacobian);
  CHECK(g4.header.find("namespace fwd {") != std::string::npos);
  CHECK(g4.header.find("Regenerate: tfgen --n 4 --rho 4 --forward-jacobian\n") != std::string::npos);
  CHECK(nlohmann::json::parse(g4.manifest)["jacobian"]["method"] == "forward mode");
}

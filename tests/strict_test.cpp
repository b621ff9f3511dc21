// tfgen strict: the problems cover the issue's ranges; the generated eval of
// every problem in every variant (C++ and C, double and float), compiled
// strictly and loaded, against the DAG of the design evaluated in CLN at 50
// digits at seeded points (relative error <= 1e-12 in double, C = C++ bit for
// bit); jacobian against the DAG's derivatives; the firmware step against
// Euler and RK4 of eval; the plant against the problem through GiNaC; the
// manifest's contract; two runs, same bytes.
#include "emit/evaluate.hpp"
#include "strict/generate.hpp"
#include "strict/plant.hpp"
#include "strict_support.hpp"

#include "strict_cmake_step.hpp"  // tfgen_add_controller(strict_cmake PROBLEM kkk_x1sq.json KIND strict STEP rk4 PLANT)
#include "strict_cmake_plant.hpp"

#include <catch2/catch.hpp>
#include <cln/dfloat.h>
#include <cln/float.h>
#include <dlfcn.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

using namespace tfgen;
using namespace tfgen::strict;
using namespace strict_test;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("tfgen_strict_test_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

void run(const std::string& command) {
  INFO(command);
  REQUIRE(std::system(command.c_str()) == 0);
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

struct VariantId {
  Variant v;
  const char* id;
  const char* flags;
};
const VariantId kVariants[] = {{{Lang::Cpp, Scalar::Double}, "cpp_d", ""},
                               {{Lang::Cpp, Scalar::Float}, "cpp_f", " --scalar float"},
                               {{Lang::C, Scalar::Double}, "c_d", " --lang c"},
                               {{Lang::C, Scalar::Float}, "c_f", " --lang c --scalar float"}};

// The exported wrappers ID_eval, ID_jacobian, ID_step (and for C++ double ID_plant) of one header.
std::string wrapper(const fs::path& dir, const std::string& name, const VariantId& v) {
  const bool c = v.v.lang == Lang::C;
  const std::string T = v.v.scalar == Scalar::Float ? "float" : "double", id = name;
  const std::string sig = "(const " + T + "* in, const " + T + "* par, " + T + "* out)";
  const std::string step_sig = T + " " + id + "_w_step(int rk4, " + T + "* th, const " + T + "* x, const " + T +
                               "* yr, const " + T + "* par, " + T + " dt)";
  std::string s = "#include \"" + (dir / (name + (c ? "_step.h" : "_step.hpp"))).string() + "\"\n";
  if (c) {
    s += "void " + id + "_w_eval" + sig + ";\nvoid " + id + "_w_jacobian" + sig + ";\n" + step_sig + ";\n";
    s += "void " + id + "_w_eval" + sig + " { " + name + "_eval(in, par, out); }\n";
    s += "void " + id + "_w_jacobian" + sig + " { " + name + "_jacobian(in, par, out); }\n";
    s += step_sig + " {\n  " + name + "_state s;\n  " + T + " u;\n  int a;\n  " + name + "_init(&s, th);\n  u = rk4 ? " +
         name + "_step_rk4(&s, x, yr, par, dt) : " + name + "_step_euler(&s, x, yr, par, dt);\n  for (a = 0; a < " +
         name + "_P; ++a) th[a] = s.theta_hat[a];\n  return s.status == " + name + "_STATUS_OK ? u : (" + T +
         ")-12345;\n}\n";
    return s;
  }
  if (v.v.scalar == Scalar::Double)
    s += "#include \"" + (dir / (name + "_plant.hpp")).string() + "\"\nextern \"C\" void " + id + "_w_plant" + sig +
         " { " + name + "_plant::eval(in, par, out); }\n";
  s += "extern \"C\" void " + id + "_w_eval" + sig + " { " + name + "::eval(in, par, out); }\n";
  s += "extern \"C\" void " + id + "_w_jacobian" + sig + " { " + name + "::jacobian(in, par, out); }\n";
  s += "extern \"C\" " + step_sig + " {\n  " + name + "::State s;\n  " + name + "::init(s, th);\n  const " + T +
       " u = rk4 ? " + name + "::step_rk4(s, x, yr, par, dt) : " + name + "::step_euler(s, x, yr, par, dt);\n" +
       "  for (int a = 0; a < " + name + "::P; ++a) th[a] = s.theta_hat[a];\n  return s.status == " + name +
       "::STATUS_OK ? u : " + T + "(-12345);\n}\n";
  return s;
}

// Every problem in every variant (with --step rk4 --jacobian --plant), one shared object.
class Library {
 public:
  explicit Library(const fs::path& dir) {
    const std::string strict = " -O0 -fPIC -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror";
    std::string objects;
    for (std::size_t k = 0; k < kProblems.size(); ++k)
      for (const auto& v : kVariants) {
        const std::string name = "s" + std::to_string(k) + "_" + v.id;
        const fs::path out = dir / name;
        run(std::string(TFGEN_TFGEN) + " strict " + TFGEN_SOURCE_DIR + "/" + kProblems[k] + " --name " + name +
            v.flags + " --step rk4 --jacobian --plant --out " + out.string());
        const bool c = v.v.lang == Lang::C;
        const fs::path src = dir / (name + (c ? ".c" : ".cpp")), obj = dir / (name + ".o");
        std::ofstream(src) << wrapper(out, name, v);
        run(std::string(c ? TFGEN_TEST_CC " -std=c99" : TFGEN_TEST_CXX " -std=c++17 -fno-exceptions -fno-rtti") +
            strict + " -c " + src.string() + " -o " + obj.string());
        objects += " " + obj.string();
      }
    const fs::path so = dir / "strict.so";
    run(std::string(TFGEN_TEST_CXX) + " -shared" + objects + " -lm -o " + so.string());
    so_ = ::dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    REQUIRE(so_ != nullptr);
  }
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  ~Library() { ::dlclose(so_); }

  template <class F>
  F fn(std::size_t k, const char* variant, const char* what) const {
    const std::string sym = "s" + std::to_string(k) + "_" + variant + "_" + what;
    const auto f = reinterpret_cast<F>(::dlsym(so_, sym.c_str()));
    INFO(sym);
    REQUIRE(f != nullptr);
    return f;
  }

 private:
  void* so_ = nullptr;
};

const Library& library() {
  static TempDir dir;
  static Library lib(dir.path);
  return lib;
}

template <class T>
using EvalFn = void (*)(const T*, const T*, T*);
template <class T>
using StepFn = T (*)(int, T*, const T*, const T*, const T*, T);

// A seeded double point: x in [-1/2, 1/2], yr in [-1, 1], theta_hat in [-1, 1],
// c in [1, 3], kappa in [0, 1], Gamma = A A' / 2 + I/2.
struct Point {
  std::vector<double> in, par;
};
Point point(std::mt19937_64& rng, const Design& d) {
  std::uniform_real_distribution<double> half(-0.5, 0.5), one(-1, 1), c(1, 3), kappa(0, 1);
  Point pt;
  for (std::size_t i = 0; i < d.n; ++i) pt.in.push_back(half(rng));
  for (std::size_t j = 0; j <= d.n; ++j) pt.in.push_back(one(rng));
  for (std::size_t a = 0; a < d.p; ++a) pt.in.push_back(one(rng));
  for (std::size_t i = 0; i < d.n; ++i) pt.par.push_back(c(rng));
  for (std::size_t i = 0; i < d.kappa.size(); ++i) pt.par.push_back(kappa(rng));
  std::vector<double> A(d.p * d.p);
  for (auto& a : A) a = one(rng);
  for (std::size_t a = 0; a < d.p; ++a)
    for (std::size_t b = 0; b < d.p; ++b) {
      double s = a == b ? 0.5 : 0.0;
      for (std::size_t k = 0; k < d.p; ++k) s += A[a * d.p + k] * A[b * d.p + k] / 2;
      pt.par.push_back(s);
    }
  return pt;
}

const cln::float_format_t kDigits50 = cln::float_format(50);
cln::cl_F f50(double x) { return cln::cl_float(cln::cl_DF(x), kDigits50); }

// The roots at the point, CLN 50 digits.
std::vector<double> reference(Design& d, const std::vector<NodeId>& roots, const Point& pt) {
  const std::size_t n_in = d.unit.slots().in.size();
  const auto leaf = [&](std::uint32_t v) { return v < n_in ? f50(pt.in[v]) : f50(pt.par[v - Slots::kParamBase]); };
  const auto rat = [](const Rational& r) { return cln::cl_float(r, kDigits50); };
  std::vector<double> out;
  for (const auto& x : evaluate<cln::cl_F>(d.unit.dag(), roots, leaf, rat)) out.push_back(cln::double_approx(x));
  return out;
}

// max_k |got - ref| / max over points |ref| per output (eval_test's measure).
struct Errors {
  std::vector<double> err, scale;
  void add(const std::vector<double>& got, const std::vector<double>& ref) {
    err.resize(ref.size(), 0.0);
    scale.resize(ref.size(), 0.0);
    for (std::size_t k = 0; k < ref.size(); ++k) {
      err[k] = std::max(err[k], std::fabs(got[k] - ref[k]));
      scale[k] = std::max(scale[k], std::fabs(ref[k]));
    }
  }
  double worst() const {
    double w = 0;
    for (std::size_t k = 0; k < err.size(); ++k)
      if (scale[k] > 0) w = std::max(w, err[k] / scale[k]);
      else if (err[k] > 0) w = std::max(w, double(INFINITY));
    return w;
  }
};

template <class T>
std::vector<T> cast(const std::vector<double>& x) {
  return std::vector<T>(x.begin(), x.end());
}

template <class T>
std::vector<double> call(EvalFn<T> f, const std::vector<double>& in, const std::vector<double>& par, std::size_t n_out) {
  std::vector<T> i = cast<T>(in), p = cast<T>(par), o(n_out);
  f(i.data(), p.data(), o.data());
  return std::vector<double>(o.begin(), o.end());
}

}  // namespace

TEST_CASE("strict: the problems cover n = 1..5, p = 1..3, functions, drift, beta(x), damping", "[strict]") {
  std::set<std::size_t> ns, ps;
  std::set<bool> damping, rational;
  bool drift = false, beta_x = false;
  for (const auto& file : kProblems) {
    const Problem pr = load(file);
    ns.insert(pr.n());
    ps.insert(pr.p());
    damping.insert(pr.damping);
    rational.insert(is_rational(pr));
    for (const auto& f : pr.f) drift = drift || !f.is_zero();
    for (const auto& s : pr.x) beta_x = beta_x || pr.beta.has(s);
  }
  CHECK(ns == std::set<std::size_t>{1, 2, 3, 4, 5});
  CHECK(ps == std::set<std::size_t>{1, 2, 3});
  CHECK(damping == std::set<bool>{false, true});
  CHECK(rational == std::set<bool>{false, true});
  CHECK(drift);
  CHECK(beta_x);
}

TEST_CASE("strict: generated eval against the DAG in CLN-50, every problem and variant", "[strict][eval]") {
  const Library& lib = library();
  std::mt19937_64 rng(1515);
  for (std::size_t k = 0; k < kProblems.size(); ++k) {
    Design d = design(load(kProblems[k]));
    const std::size_t n_out = d.unit.slots().out.size();
    Errors dbl, flt;
    bool c_is_cpp = true;
    for (int t = 0; t < 30; ++t) {
      const Point pt = point(rng, d);
      const std::vector<double> ref = reference(d, d.unit.outputs(), pt);
      const auto cpp_d = call<double>(lib.fn<EvalFn<double>>(k, "cpp_d", "w_eval"), pt.in, pt.par, n_out);
      const auto c_d = call<double>(lib.fn<EvalFn<double>>(k, "c_d", "w_eval"), pt.in, pt.par, n_out);
      const auto cpp_f = call<float>(lib.fn<EvalFn<float>>(k, "cpp_f", "w_eval"), pt.in, pt.par, n_out);
      const auto c_f = call<float>(lib.fn<EvalFn<float>>(k, "c_f", "w_eval"), pt.in, pt.par, n_out);
      c_is_cpp = c_is_cpp && cpp_d == c_d && cpp_f == c_f;
      dbl.add(cpp_d, ref);
      // float: against the reference at the float-rounded point.
      const std::vector<float> in_f = cast<float>(pt.in), par_f = cast<float>(pt.par);
      const Point ptf{{in_f.begin(), in_f.end()}, {par_f.begin(), par_f.end()}};
      flt.add(cpp_f, reference(d, d.unit.outputs(), ptf));
    }
    std::printf("eval vs CLN-50: %-36s double %.3e, float %.3e, C == C++: %s\n", kProblems[k].c_str(), dbl.worst(),
                flt.worst(), c_is_cpp ? "yes" : "no");
    INFO(kProblems[k]);
    CHECK(dbl.worst() <= 1e-12);
    CHECK(flt.worst() <= 1e-5);
    CHECK(c_is_cpp);
  }
}

TEST_CASE("strict: jacobian against the DAG's derivatives in CLN-50", "[strict][eval]") {
  const Library& lib = library();
  std::mt19937_64 rng(151);
  for (std::size_t k = 0; k < kProblems.size(); ++k) {
    Design d = design(load(kProblems[k]));
    const std::size_t n_in = d.unit.slots().in.size(), n_out = d.unit.slots().out.size();
    std::vector<NodeId> J;
    for (NodeId o : d.unit.outputs())
      for (std::size_t i = 0; i < n_in; ++i) J.push_back(d.unit.dag().diff(o, static_cast<std::uint32_t>(i)));
    Errors e;
    for (int t = 0; t < 10; ++t) {
      const Point pt = point(rng, d);
      e.add(call<double>(lib.fn<EvalFn<double>>(k, "cpp_d", "w_jacobian"), pt.in, pt.par, n_out * n_in),
            reference(d, J, pt));
    }
    std::printf("jacobian vs CLN-50: %-36s %.3e\n", kProblems[k].c_str(), e.worst());
    INFO(kProblems[k]);
    CHECK(e.worst() <= 1e-12);
  }
}

// step_euler: theta_hat + dt theta_hat_dot; step_rk4: RK4 in theta_hat with x, yr held, both through eval.
TEST_CASE("strict: the firmware step integrates theta_hat by Euler and RK4 of eval", "[strict][step]") {
  const Library& lib = library();
  std::mt19937_64 rng(7);
  for (std::size_t k = 0; k < kProblems.size(); ++k) {
    Design d = design(load(kProblems[k]));
    const std::size_t n = d.n, p = d.p, n_out = d.unit.slots().out.size(), th0 = 2 * n + 1;
    const auto eval = lib.fn<EvalFn<double>>(k, "cpp_d", "w_eval");
    const Point pt = point(rng, d);
    const std::vector<double> x(pt.in.begin(), pt.in.begin() + static_cast<long>(n)),
        yr(pt.in.begin() + static_cast<long>(n), pt.in.begin() + static_cast<long>(th0)),
        th(pt.in.begin() + static_cast<long>(th0), pt.in.end());
    const auto rate = [&](const std::vector<double>& t) {
      std::vector<double> in(pt.in);
      std::copy(t.begin(), t.end(), in.begin() + static_cast<long>(th0));
      const auto out = call<double>(eval, in, pt.par, n_out);
      return std::vector<double>(out.begin() + 1, out.begin() + 1 + static_cast<long>(p));
    };
    const auto plus = [&](const std::vector<double>& a, double h, const std::vector<double>& b) {
      std::vector<double> r(a);
      for (std::size_t i = 0; i < r.size(); ++i) r[i] += h * b[i];
      return r;
    };
    const std::vector<double> k1 = rate(th);
    double fastest = 0;  // a period short against theta_hat's rate (large at the n = 5 points)
    for (double r : k1) fastest = std::max(fastest, std::fabs(r));
    const double dt = 0.01 / (1 + fastest);
    const auto k2 = rate(plus(th, dt / 2, k1)), k3 = rate(plus(th, dt / 2, k2)), k4 = rate(plus(th, dt, k3));
    const double u = call<double>(eval, pt.in, pt.par, n_out)[0];
    for (const char* v : {"cpp_d", "c_d"}) {
      const auto step = lib.fn<StepFn<double>>(k, v, "w_step");
      std::vector<double> te(th), tr(th);
      CHECK(step(0, te.data(), x.data(), yr.data(), pt.par.data(), dt) == u);
      CHECK(step(1, tr.data(), x.data(), yr.data(), pt.par.data(), dt) == u);
      for (std::size_t a = 0; a < p; ++a) {
        CHECK(te[a] == Approx(th[a] + dt * k1[a]).epsilon(1e-15));
        CHECK(tr[a] == Approx(th[a] + dt / 6 * (k1[a] + 2 * (k2[a] + k3[a]) + k4[a])).epsilon(1e-14));
      }
      std::vector<double> bad(x);
      bad[0] = NAN;
      CHECK(step(0, te.data(), bad.data(), yr.data(), pt.par.data(), dt) == -12345);
    }
    // float: Euler in float arithmetic through the float eval, C = C++.
    const auto eval_f = lib.fn<EvalFn<float>>(k, "cpp_f", "w_eval");
    const auto out_f = call<float>(eval_f, pt.in, pt.par, n_out);
    const std::vector<float> xf = cast<float>(x), yrf = cast<float>(yr), parf = cast<float>(pt.par);
    std::vector<float> te_cpp = cast<float>(th), te_c = te_cpp;
    const float dtf = static_cast<float>(dt);
    CHECK(lib.fn<StepFn<float>>(k, "cpp_f", "w_step")(0, te_cpp.data(), xf.data(), yrf.data(), parf.data(), dtf) ==
          static_cast<float>(out_f[0]));
    lib.fn<StepFn<float>>(k, "c_f", "w_step")(0, te_c.data(), xf.data(), yrf.data(), parf.data(), dtf);
    CHECK(te_c == te_cpp);
    for (std::size_t a = 0; a < p; ++a)
      CHECK(te_cpp[a] == static_cast<float>(th[a]) + dtf * static_cast<float>(out_f[1 + a]));
  }
}

// NAME_plant.hpp against the problem's f, phi, beta through GiNaC (spec section 1).
TEST_CASE("strict: the plant header is x_dot of spec section 1", "[strict][plant]") {
  const Library& lib = library();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> half(-0.5, 0.5), two(-2, 2);
  for (std::size_t k = 0; k < kProblems.size(); ++k) {
    const Problem pr = load(kProblems[k]);
    const auto plant = lib.fn<EvalFn<double>>(k, "cpp_d", "w_plant");
    double worst = 0;
    for (int t = 0; t < 20; ++t) {
      std::vector<double> in, theta;
      GiNaC::exmap at;
      for (std::size_t i = 0; i < pr.n(); ++i) in.push_back(half(rng)), at[pr.x[i]] = in.back();
      in.push_back(two(rng));  // u
      for (std::size_t a = 0; a < pr.p(); ++a) theta.push_back(two(rng));
      const auto got = call<double>(plant, in, theta, pr.n());
      for (std::size_t i = 0; i < pr.n(); ++i) {
        GiNaC::ex e = (i + 1 < pr.n() ? GiNaC::ex(in[i + 1]) : pr.beta * in[pr.n()]) + pr.f[i];
        for (std::size_t a = 0; a < pr.p(); ++a) e += pr.phi[i][a] * theta[a];
        const double ref = GiNaC::ex_to<GiNaC::numeric>(e.subs(at).evalf()).to_double();
        worst = std::max(worst, std::fabs(got[i] - ref) / (1 + std::fabs(ref)));
      }
    }
    INFO(kProblems[k]);
    CHECK(worst <= 1e-14);
  }
}

TEST_CASE("strict: the manifest follows the contract; two runs give the same bytes", "[strict][manifest]") {
  TempDir dir;
  const std::string file = std::string(TFGEN_SOURCE_DIR) + "/tests/strict/n2_poly_damped.json";
  for (const char* sub : {"a", "b"})
    run(std::string(TFGEN_TFGEN) + " strict " + file + " --step euler --jacobian --plant --out " + (dir.path / sub).string());
  for (const char* f : {"n2_poly_damped.hpp", "n2_poly_damped.json", "n2_poly_damped_step.hpp", "n2_poly_damped_plant.hpp"}) {
    INFO(f);
    CHECK(!read_text(dir.path / "a" / f).empty());
    CHECK(read_text(dir.path / "a" / f) == read_text(dir.path / "b" / f));
  }
  const auto m = nlohmann::json::parse(read_text(dir.path / "a" / "n2_poly_damped.json"));
  CHECK(m["design"] == "strict-feedback");
  CHECK(m["name"] == "n2_poly_damped");
  CHECK(m["n"] == 2);
  CHECK(m["p"] == 2);
  CHECK(m["damping"] == true);
  CHECK(m["states"] == nlohmann::json({"x1", "x2"}));
  CHECK(m["theta"] == nlohmann::json({"t1", "t2"}));
  CHECK(m["in"] == nlohmann::json({"x[1]", "x[2]", "yr[0]", "yr[1]", "yr[2]", "theta_hat[1]", "theta_hat[2]"}));
  CHECK(m["par"] == nlohmann::json({"c[1]", "c[2]", "kappa[1]", "kappa[2]", "Gamma[1][1]", "Gamma[1][2]",
                                    "Gamma[2][1]", "Gamma[2][2]"}));
  CHECK(m["out"] == nlohmann::json({"u", "theta_hat_dot[1]", "theta_hat_dot[2]", "z[1]", "z[2]"}));
  CHECK(m["problem"]["beta"] == "1 + x1^2 + x2^2");
  CHECK(m["problem"]["design"] == "strict-feedback");
  CHECK(m["stats"]["ops"]["total"].get<int>() > 0);
  CHECK(m.contains("jacobian"));
  // f defaults to zeros, beta to 1, damping to false: filled in "problem".
  const Problem pr = parse_problem(nlohmann::ordered_json::parse(
      R"({"name": "d", "states": ["x1"], "theta": ["t"], "phi": [["x1"]]})"));
  CHECK(pr.raw["f"].dump() == R"(["0"])");
  CHECK(pr.raw["beta"] == "1");
  CHECK(pr.raw["damping"] == false);
  // The library call of the contract: the same plant header as --plant writes.
  Problem named = load("tests/strict/n2_poly_damped.json");
  const PlantCode pc = plant_code(named);
  CHECK(pc.name == "n2_poly_damped_plant");
  CHECK(pc.header == read_text(dir.path / "a" / "n2_poly_damped_plant.hpp"));
}

// tfgen_add_controller(strict_cmake PROBLEM examples/strict/kkk_x1sq.json KIND strict STEP rk4 PLANT):
// the same code as tfgen strict writes for the file (problem 0, C++ double), its step and plant linked in.
TEST_CASE("strict: tfgen_add_controller with a strict PROBLEM file", "[strict][cmake]") {
  const Library& lib = library();
  static_assert(strict_cmake::N == 3 && strict_cmake::P == 1 && strict_cmake::N_IN == 8, "kkk_x1sq's slots");
  CHECK(std::string(TFGEN_STRICT_CMAKE_PLANT).find("strict_cmake_plant.hpp") != std::string::npos);
  Design d = design(load(kProblems[0]));
  std::mt19937_64 rng(3);
  for (int t = 0; t < 10; ++t) {
    const Point pt = point(rng, d);
    std::vector<double> out(strict_cmake::N_OUT);
    strict_cmake::eval(pt.in.data(), pt.par.data(), out.data());
    CHECK(out == call<double>(lib.fn<EvalFn<double>>(0, "cpp_d", "w_eval"), pt.in, pt.par, out.size()));
    std::vector<double> xdot(3), plant_in(pt.in.begin(), pt.in.begin() + 3);
    plant_in.push_back(out[0]);
    strict_cmake_plant::eval(plant_in.data(), pt.in.data() + 7, xdot.data());  // theta = theta_hat here
    CHECK(xdot == call<double>(lib.fn<EvalFn<double>>(0, "cpp_d", "w_plant"), plant_in, {pt.in[7]}, 3));
    strict_cmake::State s;
    strict_cmake::init(s, pt.in.data() + 7);
    CHECK(strict_cmake::step(s, pt.in.data(), pt.in.data() + 3, pt.par.data(), 1e-3) == out[0]);
    CHECK(s.status == strict_cmake::STATUS_OK);
  }
}

// Elementary functions in the emission core: Func nodes (hash-consing, the
// exact simplifications), the chain rule of Dag::diff against GiNaC's diff
// (doubles to 1e-12, CLN at 50 digits to 1e-40), from_ginac → DAG → to_ginac,
// the errors of from_ginac, and the emitted code in all four variants,
// compiled and run against the DAG evaluated in doubles.
#include "emit/dag.hpp"
#include "emit/evaluate.hpp"
#include "emit/from_ginac.hpp"
#include "emit/numbers.hpp"
#include "emit/render.hpp"
#include "emit/slots.hpp"
#include "emit/to_ginac.hpp"
#include "emit/unit.hpp"

#include <catch2/catch.hpp>
#include <cln/float_io.h>
#include <cln/real.h>
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

using namespace tfgen;
namespace fs = std::filesystem;

namespace {

// x1, x2 are inputs (DAG variables 0, 1), p a parameter.
const GiNaC::symbol x1("x1"), x2("x2"), p("p");
const std::vector<std::pair<GiNaC::symbol, std::uint32_t>> kVars = {
    {x1, 0}, {x2, 1}, {p, Slots::kParamBase}};

GiNaC::ex half(int n) { return GiNaC::numeric(n, 2); }

// The fixed list, then seeded random expressions.
std::vector<GiNaC::ex> fixed_expressions() {
  using GiNaC::pow;
  return {sin(x1) * pow(x2, 2) / (2 + cos(x1)),
          exp(-pow(x1, 2)) * tanh(x2),
          sqrt(1 + pow(x1, 2)),
          pow(1 + pow(x2, 2), half(3)),
          log(2 + x1 * x2),
          p * pow(1 + pow(x1, 2), GiNaC::numeric(1, 3)) - cos(p * x2),
          exp(x1) * log(1 + pow(x2, 2)) / sqrt(2 + sin(x1 * x2)),
          pow(3 + x1, GiNaC::numeric(-2, 3)) + pow(2 + cos(x2), -2) * GiNaC::numeric(5, 7)};
}

// Random expressions, defined on all of R^3: log, sqrt and rational powers
// take 1 + a², exp takes a/(1 + a²), division is by 2 + cos b.
GiNaC::ex random_ex(std::mt19937_64& rng, int depth) {
  const auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); };
  const auto leaf = [&]() -> GiNaC::ex {
    switch (pick(4)) {
      case 0: return x1;
      case 1: return x2;
      case 2: return p;
      default: {
        const int num = pick(7) - 3;
        return GiNaC::numeric(num, pick(3) + 1);
      }
    }
  };
  if (depth == 0) return leaf();
  const auto sub = [&] { return random_ex(rng, depth - 1); };
  const GiNaC::ex a = sub();
  const GiNaC::ex positive = 1 + GiNaC::pow(a, 2);
  const GiNaC::numeric powers[] = {{1, 3}, {-2, 3}, {3, 2}, {-1, 2}, {5, 4}, {-7, 3}};
  switch (pick(13)) {
    case 0: return a + sub();
    case 1: return a * sub();
    case 2: {
      const GiNaC::numeric c(pick(5) + 1, 2);
      return a - c * sub();
    }
    case 3: return GiNaC::pow(a, pick(2) + 2);
    case 4: return a / (2 + GiNaC::cos(sub()));
    case 5: return GiNaC::sin(a);
    case 6: return GiNaC::cos(a);
    case 7: return GiNaC::exp(a / positive);
    case 8: return GiNaC::tanh(a);
    case 9: return GiNaC::log(positive);
    case 10: return GiNaC::sqrt(positive);
    case 11: return GiNaC::pow(positive, powers[pick(6)]);
    default: return leaf();
  }
}

std::vector<GiNaC::ex> random_expressions(std::uint64_t seed, int count, int depth) {
  std::mt19937_64 rng(seed);
  std::vector<GiNaC::ex> es;
  for (int k = 0; k < count; ++k) es.push_back(random_ex(rng, depth));
  return es;
}

std::vector<GiNaC::ex> test_expressions() {
  std::vector<GiNaC::ex> es = fixed_expressions();
  for (const GiNaC::ex& e : random_expressions(20260611, 40, 3)) es.push_back(e);
  return es;
}

// Seeded points in [-1.5, 1.5]^3: x1, x2, p.
std::vector<std::array<double, 3>> points(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<std::array<double, 3>> ps;
  for (int k = 0; k < count; ++k) ps.push_back({u(rng), u(rng), u(rng)});
  return ps;
}

double coordinate(const std::array<double, 3>& q, std::uint32_t v) {
  return v == Slots::kParamBase ? q[2] : q[v];
}

// e at q, exactly substituted, evaluated by GiNaC at `digits`, as a CLN real.
cln::cl_R ginac_value(const GiNaC::ex& e, const std::array<double, 3>& q, int digits) {
  const auto exact = [](double d) { return GiNaC::numeric(cln::rational(cln::cl_DF(d))); };
  const long saved = GiNaC::Digits;
  GiNaC::Digits = digits;
  const GiNaC::ex v = e.subs(GiNaC::lst{x1 == exact(q[0]), x2 == exact(q[1]), p == exact(q[2])}).evalf();
  GiNaC::Digits = saved;
  REQUIRE(GiNaC::is_a<GiNaC::numeric>(v));
  const cln::cl_N z = GiNaC::ex_to<GiNaC::numeric>(v).to_cl_N();
  REQUIRE(cln::zerop(cln::imagpart(z)));
  return cln::realpart(z);
}

std::vector<double> dag_doubles(const Dag& g, const std::vector<NodeId>& roots, const std::array<double, 3>& q) {
  return evaluate<double>(
      g, roots, [&](std::uint32_t v) { return coordinate(q, v); },
      [](const Rational& r) { return cln::double_approx(r); });
}

std::vector<cln::cl_F> dag_cln(const Dag& g, const std::vector<NodeId>& roots, const std::array<double, 3>& q,
                               cln::float_format_t prec) {
  return evaluate<cln::cl_F>(
      g, roots, [&](std::uint32_t v) { return cln::cl_float(cln::cl_DF(coordinate(q, v)), prec); },
      [&](const Rational& r) { return cln::cl_float(r, prec); });
}

// |a − b| / |b| (|a − b| when b = 0).
double relative(double a, double b) { return std::fabs(a - b) / (b == 0 ? 1.0 : std::fabs(b)); }
// |a − b| / max(|b|, 1): relative, absolute below 1 (two double evaluations in
// different orders differ by their rounding, which cancellation makes large
// relative to a small result).
double mixed(double a, double b) { return std::fabs(a - b) / std::max(1.0, std::fabs(b)); }
double relative(const cln::cl_R& a, const cln::cl_R& b) {
  const cln::cl_R d = cln::abs(a - b);
  return cln::double_approx(cln::zerop(b) ? d : d / cln::abs(b));
}

GiNaC::ex symbol_of(std::uint32_t v) {
  return v == 0 ? GiNaC::ex(x1) : v == 1 ? GiNaC::ex(x2) : GiNaC::ex(p);
}

}  // namespace

TEST_CASE("function nodes are hash-consed and simplified only where exact", "[func]") {
  Dag g;
  const Ex x{&g, g.var(0)}, y{&g, g.var(1)}, k{&g, g.var(Slots::kParamBase)};
  const Ex zero{&g, g.zero()}, one{&g, g.one()};
  CHECK(sin(x).id() == sin(x).id());
  CHECK(sin(x).id() != cos(x).id());
  CHECK(sin(x + y).id() == sin(y + x).id());
  CHECK(g.node(tanh(x * y).id()).deps == 3);
  CHECK(g.node(exp(k).id()).deps == 0);
  CHECK(exp(k).diff(0).is_zero());
  CHECK(sin(zero).is_zero());
  CHECK(cos(zero).id() == g.one());
  CHECK(exp(zero).id() == g.one());
  CHECK(log(one).is_zero());
  CHECK(sqrt(zero).is_zero());
  CHECK(sqrt(one).id() == g.one());
  CHECK(g.node(sin(one).id()).kind == Kind::Func);  // sin 1 stays
  CHECK(pow(x, 1).id() == x.id());
  CHECK(pow(x, 0).id() == g.one());
  CHECK(pow(x, 2).id() == x.pow(2).id());
  CHECK(pow(x, -3).id() == x.pow(-3).id());
  CHECK(pow(x, Rational(1) / 2).id() == sqrt(x).id());
  CHECK(pow(x, Rational(-1) / 2).id() == sqrt(x).pow(-1).id());
  CHECK(pow(x, Rational(3) / 2).id() == sqrt(x).pow(3).id());
  const Node& cube_root = g.node(pow(x, Rational(1) / 3).id());
  CHECK((cube_root.kind == Kind::Func && cube_root.fn == Fn::Pow && cube_root.arg == x.id()));
  CHECK(cube_root.coef == Rational(1) / 3);
  CHECK(pow(one, Rational(2) / 3).id() == g.one());
  CHECK(pow(zero, Rational(2) / 3).is_zero());
  CHECK_THROWS_AS(g.func(Fn::Pow, x.id()), std::invalid_argument);
}

TEST_CASE("the chain rule of each function, exactly", "[func]") {
  Dag g;
  const Ex x{&g, g.var(0)}, y{&g, g.var(1)};
  const Ex a = x * y + x;  // ∂a/∂x = y + 1
  const Ex da = y + Ex{&g, g.one()};
  CHECK(sin(a).diff(0).id() == (cos(a) * da).id());
  CHECK(cos(a).diff(0).id() == (-(sin(a) * da)).id());
  CHECK(exp(x).diff(0).id() == exp(x).id());  // the same node
  CHECK(log(a).diff(0).id() == (a.pow(-1) * da).id());
  CHECK(tanh(x).diff(0).id() == (Ex{&g, g.one()} - tanh(x).pow(2)).id());
  CHECK(sqrt(a).diff(0).id() == (Rational(1) / 2 * sqrt(a).pow(-1) * da).id());
  CHECK(pow(a, Rational(1) / 3).diff(0).id() == (Rational(1) / 3 * pow(a, Rational(-2) / 3) * da).id());
  CHECK(pow(a, Rational(3) / 2).diff(1).id() == (Rational(3) / 2 * sqrt(a) * x).id());
  const std::size_t before = g.size();
  (void)sin(a).diff(0);
  CHECK(g.size() == before);  // memoised
}

TEST_CASE("from_ginac then to_ginac gives back the expression", "[func]") {
  const cln::float_format_t prec = cln::float_format(50);
  const auto ps = points(7, 4);
  for (const GiNaC::ex& e : test_expressions()) {
    INFO("e = " << e);
    Dag g;
    const NodeId id = from_ginac(g, e, kVars);
    ToGinac G(g, symbol_of);
    CHECK(GiNaC::normal(G(id) - e).is_zero());
    for (const auto& q : ps) CHECK(relative(dag_cln(g, {id}, q, prec)[0], ginac_value(e, q, 60)) < 1e-40);
  }
}

TEST_CASE("Dag::diff agrees with GiNaC's diff in doubles and in 50-digit CLN", "[func]") {
  const cln::float_format_t prec = cln::float_format(50);
  const auto ps = points(11, 5);
  double worst_double = 0, worst_cln = 0;
  for (const GiNaC::ex& e : test_expressions()) {
    Dag g;
    const NodeId id = from_ginac(g, e, kVars);
    for (std::uint32_t v : {0u, 1u}) {
      INFO("e = " << e << ", d/d" << symbol_of(v));
      const NodeId d = g.diff(id, v);
      const GiNaC::ex reference = e.diff(GiNaC::ex_to<GiNaC::symbol>(symbol_of(v)));
      for (const auto& q : ps) {
        const cln::cl_R want = ginac_value(reference, q, 60);
        const double rd = relative(dag_doubles(g, {d}, q)[0], cln::double_approx(want));
        const double rc = relative(dag_cln(g, {d}, q, prec)[0], want);
        CHECK(rd < 1e-12);
        CHECK(rc < 1e-40);
        worst_double = std::max(worst_double, rd);
        worst_cln = std::max(worst_cln, rc);
      }
    }
  }
  std::printf("Dag::diff vs GiNaC: worst relative error %.2e (double), %.2e (CLN-50)\n", worst_double, worst_cln);
}

TEST_CASE("evaluate throws for functions in an arithmetic without them", "[func]") {
  Dag g;
  const Ex x{&g, g.var(0)};
  const auto exact = [&](const Ex& e) {
    return evaluate<Rational>(g, {e.id()}, [](std::uint32_t) { return Rational(2); },
                              [](const Rational& r) { return r; })[0];
  };
  CHECK(exact(x.pow(-2) + x) == Rational(9) / 4);  // exact rationals divide
  CHECK_THROWS_WITH(exact(sin(x)), Catch::Contains("sin"));
  CHECK_THROWS_WITH(exact(pow(x, Rational(1) / 3)), Catch::Contains("pow"));
  // CLN reals: exact leaves, floats of the given precision out.
  const Elementary<cln::cl_R> at_40{cln::float_format(40)};
  const cln::cl_R r = evaluate<cln::cl_R>(
      g, {log(x).id()}, [](std::uint32_t) { return cln::cl_R(2); }, [](const Rational& q) { return cln::cl_R(q); },
      at_40)[0];
  CHECK(r == cln::ln(cln::cl_float(Rational(2), cln::float_format(40))));
  CHECK(cln::double_approx(r) == std::log(2.0));
}

TEST_CASE("from_ginac refuses what the DAG cannot hold, naming it", "[func]") {
  using Catch::Contains;
  const GiNaC::symbol z("z");
  const auto convert = [](const GiNaC::ex& e) {
    Dag g;
    return from_ginac(g, e, kVars);
  };
  CHECK_THROWS_AS(convert(GiNaC::asin(x1)), InputError);
  CHECK_THROWS_WITH(convert(1 + GiNaC::asin(x1)), Contains("asin(x1)"));
  CHECK_THROWS_WITH(convert(GiNaC::ex(0.5) * x1), Contains("0.5"));
  CHECK_THROWS_WITH(convert(x1 + sin(z)), Contains("symbol z"));
  CHECK_THROWS_WITH(convert(GiNaC::pow(x1, x2)), Contains("x1^x2"));
  CHECK_THROWS_AS(convert(GiNaC::Pi * x1), InputError);
  CHECK_NOTHROW(convert(GiNaC::numeric(1, 2) * x1));
}

TEST_CASE("from_ginac is deterministic", "[func]") {
  const auto build = [](Dag& g) {
    std::vector<NodeId> ids;
    for (const GiNaC::ex& e : test_expressions()) ids.push_back(from_ginac(g, e, kVars));
    return ids;
  };
  Dag a, b;
  const auto ia = build(a), ib = build(b);
  CHECK(ia == ib);
  CHECK(a.size() == b.size());
  CHECK(build(a) == ia);  // and converting again adds nothing
}

TEST_CASE("from_ginac does not depend on GiNaC's order of terms", "[func]") {
  // GiNaC orders the operands of sums and products by hashes that vary from
  // process to process; symbols made later, in another order, reorder them
  // within one process.
  const GiNaC::symbol q("p"), y2("x2"), y1("x1");
  const std::vector<std::pair<GiNaC::symbol, std::uint32_t>> renamed = {{y1, 0}, {y2, 1}, {q, Slots::kParamBase}};
  const auto code = [](const GiNaC::ex& e, const std::vector<std::pair<GiNaC::symbol, std::uint32_t>>& vars) {
    Unit unit;
    unit.input("x[1]"), unit.input("x[2]"), unit.parameter("p");
    const Ex f{&unit.dag(), from_ginac(unit.dag(), e, vars)};
    unit.output("f", f);
    unit.output("df", f.diff(0));
    const Emitted em = emit(unit, {});
    return em.body.temps + em.body.outs;
  };
  std::vector<GiNaC::ex> es = test_expressions();
  for (int depth : {3, 4})
    for (const GiNaC::ex& e : random_expressions(99 + depth, 1000, depth)) es.push_back(e);
  for (const GiNaC::ex& e : es) {
    INFO("e = " << e);
    CHECK(code(e, kVars) == code(e.subs(GiNaC::lst{x1 == y1, x2 == y2, p == q}), renamed));
  }
}

namespace {

// All seven functions, once each: what the float variant of C prints.
Unit seven_functions() {
  Unit unit;
  const Ex a = unit.input("x[1]"), b = unit.input("x[2]");
  const Ex one = unit.constant(1);
  unit.output("y", sin(a) + cos(a) + exp(a) + log(one + a * a) + tanh(b) + sqrt(one + b * b) +
                       pow(one + a * a, Rational(1) / 3));
  return unit;
}

}  // namespace

TEST_CASE("the variants print their own library calls", "[func]") {
  {
    Unit unit = seven_functions();
    const Emitted e = emit(unit, {Lang::C, Scalar::Float});
    const std::string body = e.body.temps + e.body.outs;
    INFO(body);
    for (const char* f : {"sinf(", "cosf(", "expf(", "logf(", "tanhf(", "sqrtf(", "powf("})
      CHECK(body.find(f) != std::string::npos);
    for (const char* f : {"sin(", "cos(", "exp(", "log(", "tanh(", "sqrt(", "pow(", "std::"})
      CHECK(body.find(f) == std::string::npos);
    CHECK(body.find("0.33333334f)") != std::string::npos);
    CHECK(e.body.ops.funcs == 7);
    CHECK(e.body.ops.total() == e.body.ops.adds + e.body.ops.muls + e.body.ops.divs + e.body.ops.pows + 7);
  }
  {
    Unit unit = seven_functions();
    const Emitted e = emit(unit, {Lang::C, Scalar::Double});
    CHECK((e.body.temps + e.body.outs).find("tanh(x_2)") != std::string::npos);
    CHECK((e.body.temps + e.body.outs).find("pow(") != std::string::npos);
  }
  Unit unit;
  const Ex a = unit.input("x[1]"), b = unit.input("x[2]");
  // Nodes made one statement at a time: the order of evaluation of an expression's operands is
  // unspecified (g++ and clang++ differ), and the temporaries follow the order nodes were made.
  const Ex b2 = b.pow(2);
  const Ex sa = sin(a);
  const Ex ca = cos(a);
  const Ex den = (unit.constant(2) + ca).pow(-1);
  unit.output("f", sa * b2 * den);
  unit.output("g", pow(unit.constant(1) + b * b, Rational(1) / 3));
  const Emitted e = emit(unit, {});
  CHECK(e.body.temps ==
        "  const double t0 = x_2*x_2;\n"
        "  const double t1 = std::sin(x_1);\n"
        "  const double t2 = std::cos(x_1);\n"
        "  const double t3 = std::pow(t0 + 1.0, 0.3333333333333333);\n");
  CHECK(e.body.outs ==  // the denominator is one division
        "  out[0] = t0*t1/(t2 + 2.0);  // f\n"
        "  out[1] = t3;  // g\n");
  CHECK(e.body.ops.funcs == 3);
}

namespace {

// A temporary directory, removed at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("tfgen_func_test_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

constexpr const char* kCpp = R"(#include <cmath>
namespace {{name}} {
{{parts}}inline void eval(const {{scalar}}* in, const {{scalar}}* par, {{scalar}}* out) noexcept {
{{reads}}{{body}}{{outs}}}
}  // namespace {{name}}
extern "C" void {{name}}_eval(const {{scalar}}* in, const {{scalar}}* par, {{scalar}}* out) {
  {{name}}::eval(in, par, out);
}
)";

constexpr const char* kC = R"(#include <math.h>
{{parts}}void {{name}}_eval(const {{scalar}}* in, const {{scalar}}* par, {{scalar}}* out);
void {{name}}_eval(const {{scalar}}* in, const {{scalar}}* par, {{scalar}}* out) {
{{reads}}{{body}}{{outs}}}
)";

void write_text(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

void run(const std::string& command) {
  INFO(command);
  REQUIRE(std::system(command.c_str()) == 0);
}

}  // namespace

TEST_CASE("emitted code with functions compiles cleanly and agrees with the DAG", "[func]") {
  // Every test expression and its two derivatives, on one DAG (shared CSE).
  Unit unit;
  const Ex in1 = unit.input("x[1]"), in2 = unit.input("x[2]"), par = unit.parameter("p");
  REQUIRE((in1.id() == unit.dag().var(0) && in2.id() == unit.dag().var(1) &&
           par.id() == unit.dag().var(Slots::kParamBase)));
  const auto es = test_expressions();
  for (std::size_t i = 0; i < es.size(); ++i) {
    const Ex f{&unit.dag(), from_ginac(unit.dag(), es[i], kVars)};
    unit.output("f[" + std::to_string(i) + "]", f);
    unit.output("df[" + std::to_string(i) + "][1]", f.diff(0));
    unit.output("df[" + std::to_string(i) + "][2]", f.diff(1));
  }
  const std::vector<NodeId> outputs = unit.outputs();  // before lowering adds nodes

  TempDir dir;
  std::string cpp, c;
  for (const auto& [name, variant] : {std::pair{"cpp_d", Variant{Lang::Cpp, Scalar::Double}},
                                      std::pair{"cpp_f", Variant{Lang::Cpp, Scalar::Float}}}) {
    auto v = values(unit.slots(), emit(unit, variant));
    v["name"] = name;
    cpp += render(kCpp, v);
  }
  for (const auto& [name, variant] : {std::pair{"c_d", Variant{Lang::C, Scalar::Double}},
                                      std::pair{"c_f", Variant{Lang::C, Scalar::Float}}}) {
    auto v = values(unit.slots(), emit(unit, variant));
    v["name"] = name;
    c += render(kC, v);
  }
  write_text(dir.path / "cpp.cpp", cpp);
  write_text(dir.path / "c.c", c);
  const std::string strict = " -O1 -fPIC -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror";
  const std::string d = dir.path.string() + "/";
  run(std::string(TFGEN_TEST_CC) + " -std=c99" + strict + " -c " + d + "c.c -o " + d + "c.o");
  run(std::string(TFGEN_TEST_CXX) + " -std=c++17" + strict + " -shared " + d + "cpp.cpp " + d + "c.o -lm -o " +
      d + "funcs.so");

  void* so = ::dlopen((d + "funcs.so").c_str(), RTLD_NOW | RTLD_LOCAL);
  REQUIRE(so != nullptr);
  using EvalD = void (*)(const double*, const double*, double*);
  using EvalF = void (*)(const float*, const float*, float*);
  const auto cpp_d = reinterpret_cast<EvalD>(::dlsym(so, "cpp_d_eval"));
  const auto c_d = reinterpret_cast<EvalD>(::dlsym(so, "c_d_eval"));
  const auto cpp_f = reinterpret_cast<EvalF>(::dlsym(so, "cpp_f_eval"));
  const auto c_f = reinterpret_cast<EvalF>(::dlsym(so, "c_f_eval"));
  REQUIRE((cpp_d && c_d && cpp_f && c_f));

  const std::size_t n = outputs.size();
  double worst = 0, worst_float = 0;
  for (const auto& q : points(13, 20)) {
    const double in[2] = {q[0], q[1]}, pr[1] = {q[2]};
    const float in_f[2] = {static_cast<float>(q[0]), static_cast<float>(q[1])}, pr_f[1] = {static_cast<float>(q[2])};
    std::vector<double> od(n), ocd(n);
    std::vector<float> of(n), ocf(n);
    cpp_d(in, pr, od.data());
    c_d(in, pr, ocd.data());
    cpp_f(in_f, pr_f, of.data());
    c_f(in_f, pr_f, ocf.data());
    const std::vector<double> want = dag_doubles(unit.dag(), outputs, q);
    const std::vector<double> want_f = dag_doubles(unit.dag(), outputs, {in_f[0], in_f[1], pr_f[0]});
    for (std::size_t i = 0; i < n; ++i) {
      INFO("output " << unit.slots().out[i]);
      CHECK(mixed(od[i], want[i]) < 1e-12);
      CHECK(std::memcmp(&od[i], &ocd[i], sizeof(double)) == 0);  // C = C++ bit for bit
      CHECK(std::memcmp(&of[i], &ocf[i], sizeof(float)) == 0);
      const double float_error = mixed(of[i], want_f[i]);
      CHECK(float_error < 1e-4);
      worst = std::max(worst, mixed(od[i], want[i]));
      worst_float = std::max(worst_float, float_error);
    }
  }
  std::printf("emitted code with functions: %zu outputs, worst error %.2e (double), %.2e (float)\n", n,
              worst, worst_float);
}

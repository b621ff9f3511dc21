// The emission core on its own: a controller that is not a tuning-functions
// controller, u = −k_1 x_1 − k_2 x_2³ (and w = ½ x_1 x_2³, which shares x_2³),
// with inputs x[1], x[2] and parameters k[1], k[2], emitted through emit/
// only: no Spec, no Layout, no design. cubic_controller is the whole of
// what a new front end writes to emit a controller header; its Jacobian
// comes the same way (emit_jacobian, values_jacobian, jacobian_json).
#include "emit/manifest.hpp"
#include "emit/mex.hpp"
#include "emit/render.hpp"
#include "emit/unit.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace tfgen;

namespace {

// The front end's own template; the core fills the slots and the body.
constexpr const char* kTemplate =
    R"(// {{name}}: u = -k1 x1 - k2 x2^3. {{ops}} operations, {{temps}} temporaries.
// in: {{in_list}}; par: {{par_list}}; out: {{out_list}}
constexpr int N_IN = {{n_in}}, N_PAR = {{n_par}}, N_OUT = {{n_out}};
inline void eval(const {{scalar}}* in, const {{scalar}}* par, {{scalar}}* out) noexcept {
{{reads}}{{body}}{{outs}}}
)";

std::string cubic_controller(const Variant& variant) {
  Unit unit;
  const Ex x1 = unit.input("x[1]"), x2 = unit.input("x[2]");
  const Ex k1 = unit.parameter("k[1]"), k2 = unit.parameter("k[2]");
  // One node per statement: the order of construction fixes the output.
  const Ex x2_cubed = x2.pow(3);
  const Ex k1_x1 = k1 * x1, k2_x2_cubed = k2 * x2_cubed;
  unit.output("u", -k1_x1 - k2_x2_cubed);
  const Ex x1_x2_cubed = x1 * x2_cubed;
  unit.output("w", Rational(1) / 2 * x1_x2_cubed);
  const Emitted e = emit(unit, variant);
  std::map<std::string, std::string> v = values(unit.slots(), e);
  v["name"] = "cubic";
  return render(kTemplate, v);
}

}  // namespace

TEST_CASE("the emission core emits a controller without the tuning-functions front end", "[emit]") {
  CHECK(cubic_controller({}) ==
        "// cubic: u = -k1 x1 - k2 x2^3. 7 operations, 1 temporaries.\n"
        "// in: x[1], x[2]; par: k[1], k[2]; out: u, w\n"
        "constexpr int N_IN = 2, N_PAR = 2, N_OUT = 2;\n"
        "inline void eval(const double* in, const double* par, double* out) noexcept {\n"
        "  const double x_1 = in[0];  // x[1]\n"
        "  const double x_2 = in[1];  // x[2]\n"
        "  const double k_1 = par[0];  // k[1]\n"
        "  const double k_2 = par[1];  // k[2]\n"
        "  const double t0 = x_2*x_2*x_2;\n"
        "  out[0] = -x_1*k_1 - k_2*t0;  // u\n"
        "  out[1] = 0.5*x_1*t0;  // w\n"
        "}\n");
}

TEST_CASE("the emission core prints the float variant with float literals", "[emit]") {
  CHECK(cubic_controller({Lang::C, Scalar::Float}) ==
        "// cubic: u = -k1 x1 - k2 x2^3. 7 operations, 1 temporaries.\n"
        "// in: x[1], x[2]; par: k[1], k[2]; out: u, w\n"
        "constexpr int N_IN = 2, N_PAR = 2, N_OUT = 2;\n"
        "inline void eval(const float* in, const float* par, float* out) noexcept {\n"
        "  const float x_1 = in[0];  // x[1]\n"
        "  const float x_2 = in[1];  // x[2]\n"
        "  const float k_1 = par[0];  // k[1]\n"
        "  const float k_2 = par[1];  // k[2]\n"
        "  const float t0 = x_2*x_2*x_2;\n"
        "  out[0] = -x_1*k_1 - k_2*t0;  // u\n"
        "  out[1] = 0.5f*x_1*t0;  // w\n"
        "}\n");
}

namespace {

// u = −k_1 x_1 − k_2 x_2³ and v = k_1 sin x_1: ∂v/∂x_2 = 0.
Unit cubic_and_sine() {
  Unit unit;
  const Ex x1 = unit.input("x[1]"), x2 = unit.input("x[2]");
  const Ex k1 = unit.parameter("k[1]"), k2 = unit.parameter("k[2]");
  const Ex x2_cubed = x2.pow(3);
  unit.output("u", -(k1 * x1) - k2 * x2_cubed);
  unit.output("v", k1 * sin(x1));
  return unit;
}

constexpr const char* kJacobianTemplate =
    R"(// {{jac_nonzeros}} of {{n_jac}} entries, {{jac_ops}} operations, {{jac_temps}} temporaries.
inline void jacobian(const {{scalar}}* in, const {{scalar}}* par, {{scalar}}* jac) noexcept {
{{jac_reads}}{{jac_body}}{{jac_outs}}}
)";

}  // namespace

TEST_CASE("the emission core emits the Jacobian d out[k] / d in[i], nonzero entries only", "[emit]") {
  Unit unit = cubic_and_sine();
  const Emitted eval = emit(unit, {});
  const Emitted jac = emit_jacobian(unit, {});
  CHECK(jac.nonzeros == std::vector<std::pair<std::size_t, std::size_t>>{{0, 0}, {0, 1}, {1, 0}});
  std::map<std::string, std::string> v = values_jacobian(unit.slots(), jac);
  v["scalar"] = jac.scalar;
  CHECK(render(kJacobianTemplate, v) ==
        "// 3 of 4 entries, 5 operations, 1 temporaries.\n"
        "inline void jacobian(const double* in, const double* par, double* jac) noexcept {\n"
        "  const double x_1 = in[0];  // x[1]\n"
        "  const double x_2 = in[1];  // x[2]\n"
        "  const double k_1 = par[0];  // k[1]\n"
        "  const double k_2 = par[1];  // k[2]\n"
        "  const double t0 = std::cos(x_1);\n"
        "  jac[0] = -k_1;  // d u / d x[1]\n"
        "  jac[1] = -3.0*k_2*(x_2*x_2);  // d u / d x[2]\n"
        "  jac[2] = k_1*t0;  // d v / d x[1]\n"
        "}\n");
  CHECK(jacobian_json(unit.slots(), jac).dump() ==
        R"({"rows":["u","v"],"cols":["x[1]","x[2]"],"nonzeros":[[0,0],[0,1],[1,0]],"ops":5})");
  // eval is printed as without the Jacobian, which only adds nodes after it.
  Unit again = cubic_and_sine();
  const Emitted alone = emit(again, {});
  CHECK(eval.body.reads + eval.body.temps + eval.body.outs == alone.body.reads + alone.body.temps + alone.body.outs);
  CHECK(emit_jacobian(again, {Lang::C, Scalar::Float}).body.outs ==
        "  jac[0] = -k_1;  // d u / d x[1]\n"
        "  jac[1] = -3.0f*k_2*(x_2*x_2);  // d u / d x[2]\n"
        "  jac[2] = k_1*t0;  // d v / d x[1]\n");
}

// The MEX gateway is the core's, generic over the slots (issue 16,
// docs/matlab.md): the outputs grouped by base name in slot order, the
// group table and the checks in NAME_mex.c, the names in NAME_slots.m.
TEST_CASE("emit: the MEX gateway of any slots", "[emit][mex]") {
  const std::vector<OutputGroup> g = output_groups({"u", "theta_hat_dot[1]", "theta_hat_dot[2]", "rho_hat_dot", "z[1]"});
  REQUIRE(g.size() == 4);
  CHECK((g[1].name == "theta_hat_dot" && g[1].first == 1 && g[1].count == 2));
  CHECK((g[3].name == "z" && g[3].first == 4 && g[3].count == 1));
  CHECK_THROWS_AS(output_groups({"u[1]", "w", "u[2]"}), std::logic_error);  // two outputs named u

  Slots s;
  s.in = {"x[1]", "x[2]"};
  s.out = {"u[1]", "u[2]", "w"};
  const auto files = mex_files({"cubic", "cubic.h", "tfgen test", "tfgen test --lang mex"}, s);
  REQUIRE(files.size() == 2);
  CHECK(files[0].first == "cubic_mex.c");
  const std::string& c = files[0].second;
  CHECK(c.find("#include \"cubic.h\"") != std::string::npos);
  CHECK(c.find("static const int cubic_mex_first[cubic_MEX_GROUPS] = {0, 2};") != std::string::npos);
  CHECK(c.find("static const int cubic_mex_count[cubic_MEX_GROUPS] = {2, 1};") != std::string::npos);
  for (const char* id : {"cubic:nargin", "cubic:nargout", "cubic:notDouble", "cubic:complex", "cubic:sparse", "cubic:numel"})
    CHECK(c.find(std::string("mexErrMsgIdAndTxt(\"") + id + "\"") != std::string::npos);
  CHECK(c.find("{{") == std::string::npos);
  CHECK(files[1].first == "cubic_slots.m");
  const std::string& m = files[1].second;
  CHECK(m.rfind("function s = cubic_slots()\n", 0) == 0);
  CHECK(m.find("s.in = {'x[1]', 'x[2]'};\ns.par = {};\ns.out = {'u[1]', 'u[2]', 'w'};\ns.groups = {'u', 'w'};\n") !=
        std::string::npos);
  CHECK(mex_files({"cubic", "cubic.h", "tfgen test", "tfgen test --lang mex"}, s) == files);  // deterministic
}

// Unit tests of codegen/roa (docs/roa.md): the exact Lyapunov solve of the
// default V, the rounding of gamma, the degrees of (R1), the checker on a
// hand-written certificate of x' = -x (V = x^2, gamma = 1: (R1) with d = 1 is
// x^2 (x^2 - 1) + lambda (-2 x^2), lambda = -1/2: x^4, z = x^2, G = 1).
#include <catch2/catch.hpp>

#include "roa/certificate.hpp"
#include "roa/closed_loop.hpp"
#include "roa/level.hpp"

#include <nlohmann/json.hpp>

namespace {

tfgen::roa::ClosedLoop loop(const std::string& f1, const std::string& f2) {
  const auto pr = tfgen::convex::parse_problem(nlohmann::ordered_json::parse(
      R"({"name": "t", "states": ["x1", "x2"], "f": [")" + f1 + R"(", ")" + f2 + R"("]})"));
  return tfgen::roa::closed_loop(pr, "", "");
}

nlohmann::ordered_json one_state(const std::string& gamma, const std::string& lambda, const std::string& gram) {
  return nlohmann::ordered_json::parse(R"({"kind": "region_of_attraction", "states": ["x"], "parameters": [],
    "parameter_boxes": {}, "inputs": [], "u": [], "F": ["-x"], "V": "x^2", "gamma": ")" + gamma +
    R"(", "d": 1, "lambda": ")" + lambda + R"(", "blocks": [{"weight": "1", "basis": ["x^2"], "gram": [[")" + gram +
    R"("]]}], "V_positive": {"basis": ["x"], "gram": [["1"]]}, "Vdot_local": {"degree": 2, "basis": ["x"], "gram": [["2"]]}})");
}

}  // namespace

TEST_CASE("roa: the default V solves A'P + PA = -I exactly") {
  const auto cl = loop("-x2", "x1 - x2 + x1^2*x2");  // Van der Pol in reversed time: A = [[0, -1], [1, -1]]
  const GiNaC::ex V = tfgen::roa::default_V(cl);
  const auto& x = cl.pr.x;
  CHECK(GiNaC::expand(V - (GiNaC::numeric(3, 2) * x[0] * x[0] - x[0] * x[1] + x[1] * x[1])).is_zero());
  const GiNaC::ex Vd = tfgen::roa::vdot(V, cl.F, cl.x());
  CHECK(GiNaC::expand(tfgen::roa::homogeneous_part(Vd, cl.x(), 2) + x[0] * x[0] + x[1] * x[1]).is_zero());
  CHECK(tfgen::roa::default_d(cl, V) == 1);
}

TEST_CASE("roa: an unstable linearisation is refused naming the eigenvalue") {
  const auto cl = loop("x1 + x2", "-x2");
  CHECK_THROWS_WITH(tfgen::roa::default_V(cl), Catch::Contains("not Hurwitz (eigenvalue 1+0i)"));
}

TEST_CASE("roa: gamma is rounded down") {
  CHECK(tfgen::roa::floor_sig(2.30447, 5) == tfgen::convex::Rational(5761) / 2500);
  CHECK(tfgen::roa::floor_sig(0.76980036, 4) == tfgen::convex::Rational(3849) / 5000);
  CHECK(tfgen::roa::floor_sig(-1.00001, 3) == tfgen::convex::Rational(-101) / 100);
}

TEST_CASE("roa: the checker on a hand-written certificate of x' = -x") {
  const auto good = tfgen::roa::check_certificate(one_state("1", "-1/2", "1"));
  CHECK(good.ok);
  CHECK_THAT(good.claim, Catch::Contains("{V < 1}"));
  CHECK(!tfgen::roa::check_certificate(one_state("2", "-1/2", "1")).ok);       // the identity fails
  CHECK(!tfgen::roa::check_certificate(one_state("1", "-1/2", "-1")).ok);      // not PSD
  CHECK(!tfgen::roa::check_certificate(one_state("1", "-1/3", "1")).ok);       // the identity fails
  CHECK(!tfgen::roa::check_certificate(one_state("0", "-1/2", "1")).ok);       // gamma not positive
  CHECK_THROWS(tfgen::roa::check_certificate(one_state("1", "-1/2", "one")));  // malformed: bad input
}

// Exact-structure tests of the DAG and the printer on small pieces.
#include "emit/dag.hpp"
#include "tf/layout.hpp"
#include "emit/lower.hpp"
#include "emit/printer.hpp"
#include "tf/spec.hpp"

#include <catch2/catch.hpp>

using namespace tfgen;

TEST_CASE("hash-consing gives one node per distinct expression", "[dag]") {
  Dag g;
  const Ex x{&g, g.var(0)}, y{&g, g.var(1)};
  CHECK((x + y).id() == (y + x).id());
  CHECK((x * y).id() == (y * x).id());
  CHECK((x - x).is_zero());
  CHECK(((x + y) - y).id() == x.id());
  CHECK((x * x).id() == x.pow(2).id());
  CHECK((Rational(2) * x + Rational(3) * x).id() == (Rational(5) * x).id());
}

TEST_CASE("derivatives are exact and memoised", "[dag]") {
  Dag g;
  const Ex x{&g, g.var(0)}, y{&g, g.var(1)};
  const Ex f = x.pow(3) * y + x * y;
  CHECK(f.diff(0).id() == (Rational(3) * x.pow(2) * y + y).id());
  CHECK(f.diff(1).id() == (x.pow(3) + x).id());
  const std::size_t before = g.size();
  CHECK(f.diff(0).id() == f.diff(0).id());
  CHECK(g.size() == before);
  const Ex p{&g, g.var(Layout::kParamBase)};
  CHECK((p * x).diff(0).id() == p.id());
}

TEST_CASE("literals round-trip and integers print as doubles", "[printer]") {
  const ScalarStyle s;
  CHECK(literal(Rational(2), s) == "2.0");
  CHECK(literal(Rational(-1) / 2, s) == "-0.5");
  CHECK(std::stod(literal(Rational(1) / 3, s)) == 1.0 / 3.0);
  CHECK(local_name("Gamma[1][2]") == "Gamma_1_2");
  CHECK(local_name("gamma") == "gamma_rho");
}

TEST_CASE("shared nodes become one temporary each", "[printer]") {
  const Spec spec = make_spec(1, 1, "", DesignKind::Ideal, "");
  const Layout L(spec);
  Dag g;
  const Ex y{&g, g.var(L.y())}, r{&g, g.var(L.yr(0))};
  const Ex e = y - r;
  const Program p = lower(g, {(e * e).id(), (e + y).id()});
  const PrintedBody b = print_body(p, L, ScalarStyle{});
  CHECK(b.temps == "  const double t0 = y - yr_0;\n");
  CHECK(b.outs == "  out[0] = t0*t0;  // u\n  out[1] = 2.0*y - yr_0;  // theta_hat_dot[1]\n");
}

TEST_CASE("rational parsing accepts decimals, exponents and fractions", "[spec]") {
  CHECK(parse_rational("2") == 2);
  CHECK(parse_rational("-1.5") == Rational(-3) / 2);
  CHECK(parse_rational("1e-3") == Rational(1) / 1000);
  CHECK(parse_rational("3/4") == Rational(3) / 4);
  CHECK_THROWS_AS(parse_rational("1.2.3"), SpecError);
  CHECK_THROWS_AS(parse_rational("x"), SpecError);
  CHECK_THROWS_AS(parse_rational(""), SpecError);
}

TEST_CASE("lowering: powers by squaring, shared sub-sums, common factors", "[printer]") {
  const Spec spec = make_spec(1, 1, "", DesignKind::Ideal, "");
  const Layout L(spec);
  Dag g;
  const Ex x{&g, g.var(0)}, y{&g, g.var(1)}, z{&g, g.var(2)}, w{&g, g.var(3)};
  const Ex a{&g, g.var(Layout::kParamBase)}, b{&g, g.var(Layout::kParamBase + 1)};
  const auto ops = [&](const std::vector<NodeId>& outs) { return print_body(lower(g, outs), L, ScalarStyle{}).ops; };
  // x^5 = x2·x2·x: 3 multiplications; x^-3 one division of 1 by x·x·x.
  CHECK(ops({x.pow(5).id()}).muls == 3);
  const OpCount inv = ops({(y * x.pow(-3)).id()});
  CHECK(inv.divs == 1);
  CHECK(inv.muls == 2);
  // x + 2y shared by two sums of three terms: 1 + 1 (x + 2y), then 1 add each.
  CHECK(ops({(x + Rational(2) * y + z).id(), (x + Rational(2) * y + w).id()}).total() == 4);
  // a·x·y + b·x·z = x·(a·y + b·z): 3 multiplications, 1 addition.
  const OpCount f = ops({(a * x * y + b * x * z).id()});
  CHECK(f.muls == 3);
  CHECK(f.adds == 1);
}

TEST_CASE("lowering: a pair made by sharing is counted and shared again", "[printer]") {
  const Spec spec = make_spec(1, 1, "", DesignKind::Ideal, "");
  const Layout L(spec);
  Dag g;
  const Ex x{&g, g.var(0)}, y{&g, g.var(1)}, z{&g, g.var(2)}, w{&g, g.var(3)};
  const Ex a{&g, g.var(Layout::kParamBase)}, b{&g, g.var(Layout::kParamBase + 1)};
  const auto ops = [&](const std::vector<NodeId>& outs) { return print_body(lower(g, outs), L, ScalarStyle{}).ops; };
  // x·y in three products, then (x·y)·z in two: x·y, (x·y)·z, ·a, ·b, (x·y)·w.
  CHECK(ops({(x * y * z * a).id(), (x * y * z * b).id(), (x * y * w).id()}).muls == 5);
  // The same for sums: x + 2y, then (x + 2y) + z, + a, + b, (x + 2y) + w.
  const Ex t = x + Rational(2) * y;
  CHECK(ops({(t + z + a).id(), (t + z + b).id(), (t + w).id()}).adds == 5);
  // The same DAG gives the same program twice.
  const std::vector<NodeId> outs{(x * y * z * a + t * w).id(), (x * y * z * b + t * z).id()};
  const PrintedBody first = print_body(lower(g, outs), L, ScalarStyle{});
  const PrintedBody second = print_body(lower(g, outs), L, ScalarStyle{});
  CHECK(first.temps + first.outs == second.temps + second.outs);
}

TEST_CASE("lowering: single-use sub-sums, least powers, coefficient groups, coefficients as factors", "[printer]") {
  const Spec spec = make_spec(1, 1, "", DesignKind::Ideal, "");
  const Layout L(spec);
  Dag g;
  const Ex x{&g, g.var(0)}, y{&g, g.var(1)}, z{&g, g.var(2)}, w{&g, g.var(3)};
  const Ex a{&g, g.var(Layout::kParamBase)}, b{&g, g.var(Layout::kParamBase + 1)};
  const auto ops = [&](const std::vector<NodeId>& outs) { return print_body(lower(g, outs), L, ScalarStyle{}).ops; };
  // (x + y + z) − x + w: the three-term sum is the DAG's own node, used
  // once, so its terms join the outer sum and x cancels: y + z + w.
  const OpCount flat = ops({((x + y + z) - x + w).id()});
  CHECK(flat.adds == 2);
  CHECK(flat.muls == 0);
  // 2x − 2y + 3z = 2·(x − y) + 3z: two multiplications, not three.
  const OpCount group = ops({(Rational(2) * x - Rational(2) * y + Rational(3) * z).id()});
  CHECK(group.muls == 2);
  CHECK(group.adds == 2);
  // 2·x·y + z and 2·x·w + y share 2·x: 2x, ·y, ·w and two additions.
  CHECK(ops({(Rational(2) * x * y + z).id(), (Rational(2) * x * w + y).id()}).total() == 5);
  // a·x³·y + b·x⁴·z = x³·(a·y + b·x·z) with x³ = x·x·x shared with x³·w:
  // 2 + 1 + 1 + 2 for the first, 1 for the second.
  const OpCount least = ops({(a * x.pow(3) * y + b * x.pow(4) * z).id(), (x.pow(3) * w).id()});
  CHECK(least.muls == 7);
  CHECK(least.adds == 1);
}

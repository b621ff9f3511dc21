#include "strict/plant.hpp"

#include "emit/from_ginac.hpp"
#include "emit/render.hpp"
#include "emit/unit.hpp"
#include "strict/templates.hpp"
#include "version.hpp"

#include <fmt/format.h>

#include <cctype>

namespace tfgen::strict {

PlantCode plant_code(const Problem& pr) {
  PlantCode pc;
  pc.name = pr.name + "_plant";
  Unit unit;
  std::vector<std::pair<GiNaC::symbol, std::uint32_t>> vars;
  std::vector<Ex> x, theta;
  for (std::size_t i = 0; i < pr.n(); ++i) {
    x.push_back(unit.input(fmt::format("x[{}]", i + 1)));
    vars.emplace_back(pr.x[i], static_cast<std::uint32_t>(i));
  }
  const Ex u = unit.input("u");
  for (std::size_t a = 0; a < pr.p(); ++a) theta.push_back(unit.parameter(fmt::format("theta[{}]", a + 1)));
  const auto node = [&](const GiNaC::ex& e) { return Ex(&unit.dag(), from_ginac(unit.dag(), e, vars)); };
  for (std::size_t i = 0; i < pr.n(); ++i) {  // x_i' = x_{i+1} + f_i + phi_i' theta; x_n' = beta u + f_n + phi_n' theta
    Ex xdot = (i + 1 < pr.n() ? x[i + 1] : node(pr.beta) * u) + node(pr.f[i]);
    for (std::size_t a = 0; a < pr.p(); ++a) xdot += node(pr.phi[i][a]) * theta[a];
    unit.output(fmt::format("x_dot[{}]", i + 1), xdot);
  }
  const Emitted em = emit(unit, Variant{});
  std::map<std::string, std::string> v = values(unit.slots(), em);
  const std::string guard = include_guard(pc.name, "_HPP");
  v.insert({{"name", pc.name}, {"problem", pr.name}, {"version", TFGEN_VERSION}, {"guard", guard}});
  pc.header = render(strict_template_text("strict_plant.hpp.in"), v);
  return pc;
}

}  // namespace tfgen::strict

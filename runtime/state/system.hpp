// The closed loop of a Part II problem (thesis Chapters 6, 7):
// x' = f(x, p) + g(x, p) u with u = controller(x), from two generated
// evals: the plant of the problem file (codegen/convex/plant.hpp: in = x, u;
// par = p; out = x', then the certificate columns) and the synthesised
// controller (in = x, out = u). A system without inputs has no controller.
#pragma once

#include "sim/controller.hpp"

#include <optional>
#include <string>
#include <vector>

namespace tfgen::rt::state {

struct ParameterBox {
  std::string name;
  double lo = 0, hi = 0;  // (7.5): the box the certificate covers
};

// What the runtime needs of the problem file.
struct Problem {
  std::string name;
  std::vector<std::string> states, inputs;
  std::vector<ParameterBox> parameters;
};

class System {
 public:
  // Checks that the plant and the controller have the problem's slots:
  // BadInput (sim/parse.hpp) naming the mismatch.
  System(Problem problem, Controller plant, std::optional<Controller> controller);

  const Problem& problem() const { return pb_; }
  int n() const { return static_cast<int>(pb_.states.size()); }
  int m() const { return static_cast<int>(pb_.inputs.size()); }
  int q() const { return static_cast<int>(pb_.parameters.size()); }
  // The certificate columns of the plant: {"G"}, {"V", "Vdot"} or none.
  const std::vector<std::string>& certificate() const { return cert_; }

  // u = controller(x) (m values; none without inputs).
  void input(const double* x, double* u) const;
  // x' for the state x and the input u = controller(x).
  void rhs(const double* x, const double* p, double* dx) const;
  // u, x' and the certificate columns at x: out has m + n + certificate().size() values.
  void observe(const double* x, const double* p, double* u, double* dx, double* cert) const;

 private:
  Problem pb_;
  Controller plant_;
  std::optional<Controller> ctl_;
  std::vector<std::string> cert_;
};

}  // namespace tfgen::rt::state

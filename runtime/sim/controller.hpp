// A generated controller as the runtime sees it: the sizes and slot names of
// the spec section 7 contract and a pointer to its eval (and jacobian). The controller comes
// either from a shared object compiled and loaded at run time (compile.hpp)
// or from a header linked at build time (TFGEN_LINKED_CONTROLLER below).
#pragma once

#include <string>
#include <vector>

namespace tfgen::rt {

using EvalFn = void (*)(const double* in, const double* par, double* out);

struct Controller {
  std::string name;  // the header's namespace, e.g. "tf_n3_m0"
  int n = 0, m = 0, rho = 0, q = 0;
  std::vector<std::string> in, par, out;  // slot names, in slot order
  EvalFn eval = nullptr;
  // jacobian(in, par, jac) of a header generated with --jacobian:
  // jac[k * in.size() + i] = d out[k] / d in[i]; null when the header has none.
  EvalFn jacobian = nullptr;

  // Index of a slot by name; throws std::runtime_error naming the slot.
  int in_slot(const std::string& slot) const;
  int par_slot(const std::string& slot) const;
  int out_slot(const std::string& slot) const;
  // -1 when absent.
  int find_in(const std::string& slot) const;
};

namespace detail {
template <int K>
std::vector<std::string> names(const char* const (&a)[K]) {
  return std::vector<std::string>(a, a + K);
}
}  // namespace detail

}  // namespace tfgen::rt

// Builds a Controller from a generated header included in this translation
// unit, e.g. `#include "tf_n3_m0_a0.hpp"` then
// `tfgen::rt::Controller c = TFGEN_LINKED_CONTROLLER(tf_n3_m0_a0);`
// (jacobian left null).
#define TFGEN_LINKED_CONTROLLER(NS)                                                              \
  ::tfgen::rt::Controller {                                                                      \
    #NS, NS::N, NS::M, NS::RHO, NS::Q, ::tfgen::rt::detail::names(NS::IN_NAMES),                 \
        ::tfgen::rt::detail::names(NS::PAR_NAMES), ::tfgen::rt::detail::names(NS::OUT_NAMES),   \
        [](const double* i, const double* p, double* o) { NS::eval(i, p, o); }                   \
  }

// The same for a header generated with --jacobian: jacobian set too.
#define TFGEN_LINKED_CONTROLLER_WITH_JACOBIAN(NS)                                                 \
  [] {                                                                                            \
    ::tfgen::rt::Controller c = TFGEN_LINKED_CONTROLLER(NS);                                      \
    c.jacobian = [](const double* i, const double* p, double* j) { NS::jacobian(i, p, j); };     \
    return c;                                                                                     \
  }()

/* See embedded_c_wrappers.h. Compiled with -std=c99 -Wall -Wextra -Wpedantic -Werror. */
#include "embedded_c_wrappers.h"

#define TFGEN_TEST_DEFINE(NAME, T)                                                                   \
  void c_##NAME##_eval(const T* in, const T* par, T* out) { NAME##_eval(in, par, out); }             \
  void c_##NAME##_init(NAME##_state* s, const T* theta_hat0, T rho_hat0) {                           \
    NAME##_init(s, theta_hat0, rho_hat0);                                                            \
  }                                                                                                  \
  T c_##NAME##_step_euler(NAME##_state* s, T y, const T* yr, const T* par, T dt) {                   \
    return NAME##_step_euler(s, y, yr, par, dt);                                                     \
  }                                                                                                  \
  T c_##NAME##_step_rk4(NAME##_state* s, T y, const T* yr, const T* par, T dt) {                     \
    return NAME##_step_rk4(s, y, yr, par, dt);                                                       \
  }                                                                                                  \
  T c_##NAME##_step(NAME##_state* s, T y, const T* yr, const T* par, T dt) { return NAME##_step(s, y, yr, par, dt); }

TFGEN_TEST_DEFINE(emb_c_d, double)
TFGEN_TEST_DEFINE(emb_c_f, float)
TFGEN_TEST_DEFINE(emb4_c_d, double)
TFGEN_TEST_DEFINE(emb2_c_d, double)

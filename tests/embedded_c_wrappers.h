/* The C variants of tests/embedded_test.cpp, compiled as C99 by the C
 * compiler (embedded_c_wrappers.c) and called from C++: one external
 * function per entry point, so that the test compares what gcc -std=c99
 * made of the C header with what g++ made of the C++ header. The state
 * types come from the C headers themselves (they are valid C++ too). */
#ifndef TFGEN_TEST_EMBEDDED_C_WRAPPERS_H
#define TFGEN_TEST_EMBEDDED_C_WRAPPERS_H

#include "emb_c_d_step.h"
#include "emb_c_f_step.h"
#include "emb4_c_d_step.h"
#include "emb2_c_d_step.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TFGEN_TEST_DECLARE(NAME, T)                                                  \
  void c_##NAME##_eval(const T* in, const T* par, T* out);                           \
  void c_##NAME##_init(NAME##_state* s, const T* theta_hat0, T rho_hat0);            \
  T c_##NAME##_step_euler(NAME##_state* s, T y, const T* yr, const T* par, T dt);    \
  T c_##NAME##_step_rk4(NAME##_state* s, T y, const T* yr, const T* par, T dt);      \
  T c_##NAME##_step(NAME##_state* s, T y, const T* yr, const T* par, T dt);

TFGEN_TEST_DECLARE(emb_c_d, double)
TFGEN_TEST_DECLARE(emb_c_f, float)
TFGEN_TEST_DECLARE(emb4_c_d, double)
TFGEN_TEST_DECLARE(emb2_c_d, double)

#ifdef __cplusplus
}
#endif

#endif

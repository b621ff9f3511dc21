/* The C variants for bench/embedded_bench.cpp, compiled as C99 at -O2:
 * external entry points so that the C compiler's code is what is timed. */
#include "bench_emb_c_d_step.h"
#include "bench_emb_c_f_step.h"

double bench_c_d_euler(bench_emb_c_d_state* s, double y, const double* yr, const double* par, double dt);
double bench_c_d_rk4(bench_emb_c_d_state* s, double y, const double* yr, const double* par, double dt);
float bench_c_f_euler(bench_emb_c_f_state* s, float y, const float* yr, const float* par, float dt);
float bench_c_f_rk4(bench_emb_c_f_state* s, float y, const float* yr, const float* par, float dt);

double bench_c_d_euler(bench_emb_c_d_state* s, double y, const double* yr, const double* par, double dt) {
  return bench_emb_c_d_step_euler(s, y, yr, par, dt);
}
double bench_c_d_rk4(bench_emb_c_d_state* s, double y, const double* yr, const double* par, double dt) {
  return bench_emb_c_d_step_rk4(s, y, yr, par, dt);
}
float bench_c_f_euler(bench_emb_c_f_state* s, float y, const float* yr, const float* par, float dt) {
  return bench_emb_c_f_step_euler(s, y, yr, par, dt);
}
float bench_c_f_rk4(bench_emb_c_f_state* s, float y, const float* yr, const float* par, float dt) {
  return bench_emb_c_f_step_rk4(s, y, yr, par, dt);
}

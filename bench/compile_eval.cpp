// Times eval and jacobian of a controller tfsim compiled (a NAME.so of its
// compile cache, through the shim's extern "C" entry points): the best of 5
// rounds, microseconds per call, printed as "EVAL_US JACOBIAN_US".
// Usage: compile_eval SO [CALLS]   (bench/compile.sh builds and runs it)
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

using Fn = void (*)(const double*, const double*, double*);

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  void* h = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!h) return std::fprintf(stderr, "compile_eval: %s\n", dlerror()), 2;
  const auto eval = reinterpret_cast<Fn>(dlsym(h, "tfgen_rt_eval"));
  const auto jac = reinterpret_cast<Fn>(dlsym(h, "tfgen_rt_jacobian"));
  const auto sizes = reinterpret_cast<void (*)(int*)>(dlsym(h, "tfgen_rt_sizes"));
  if (!eval || !jac || !sizes) return std::fprintf(stderr, "compile_eval: no eval/jacobian in %s\n", argv[1]), 2;
  int s[7];
  sizes(s);
  const int calls = argc > 2 ? std::atoi(argv[2]) : 200;
  std::vector<double> in(s[4]), par(s[5]), out(s[6]), j(static_cast<std::size_t>(s[6]) * s[4]);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = 0.1 + 0.01 * static_cast<double>(i);
  for (std::size_t i = 0; i < par.size(); ++i) par[i] = 0.5 + 0.01 * static_cast<double>(i);
  double best_e = 1e300, best_j = 1e300, sink = 0;
  using clock = std::chrono::steady_clock;
  for (int round = 0; round < 5; ++round) {
    const auto t0 = clock::now();
    for (int k = 0; k < 10 * calls; ++k) in[0] += 1e-12, eval(in.data(), par.data(), out.data()), sink += out[0];
    const auto t1 = clock::now();
    for (int k = 0; k < calls; ++k) in[0] += 1e-12, jac(in.data(), par.data(), j.data()), sink += j[0];
    const auto t2 = clock::now();
    best_e = std::min(best_e, std::chrono::duration<double, std::micro>(t1 - t0).count() / (10 * calls));
    best_j = std::min(best_j, std::chrono::duration<double, std::micro>(t2 - t1).count() / calls);
  }
  std::printf("%.2f %.2f\n", best_e, best_j);
  return sink == 12345.678 ? 1 : 0;  // keeps the calls
}

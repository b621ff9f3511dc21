// The C++ side of CTest `mex` (tests/mex.sh, docs/matlab.md): seeded points
// and the C++ eval's results at them, as raw doubles, for check_bits.m to
// compare with the MEX function bit for bit. Compiled against any generated
// NAME.hpp:  g++ -std=c++17 -include NAME.hpp -DTFGEN_NS=NAME driver.cpp
//   driver FILE POINTS SEED
// FILE: N_IN, N_PAR, N_OUT, POINTS, then per point in[], par[], out[].
// Point 0 has in = 0 (the branch 1/||theta_hat|| = 0 of the robust design);
// the others draw every slot uniformly from [-2, 2], which puts the robust
// design's ||theta_hat|| and |rho_hat| in all three regions of sigma.
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#ifndef TFGEN_NS
#error "compile with -include NAME.hpp -DTFGEN_NS=NAME"
#endif

int main(int argc, char** argv) {
  namespace C = TFGEN_NS;
  if (argc != 4) {
    std::fprintf(stderr, "usage: driver FILE POINTS SEED\n");
    return 2;
  }
  const int points = std::atoi(argv[2]);
  std::mt19937_64 rng(std::strtoull(argv[3], nullptr, 10));
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  std::FILE* f = std::fopen(argv[1], "wb");
  if (!f) {
    std::fprintf(stderr, "driver: cannot write %s\n", argv[1]);
    return 2;
  }
  const double head[4] = {C::N_IN, C::N_PAR, C::N_OUT, static_cast<double>(points)};
  std::fwrite(head, sizeof(double), 4, f);
  std::vector<double> in(C::N_IN), par(C::N_PAR + 1), out(C::N_OUT);  // +1: N_PAR may be 0
  for (int p = 0; p < points; ++p) {
    for (double& x : in) x = p == 0 ? 0.0 : uniform(rng);
    for (int j = 0; j < C::N_PAR; ++j) par[j] = uniform(rng);
    C::eval(in.data(), par.data(), out.data());
    std::fwrite(in.data(), sizeof(double), in.size(), f);
    std::fwrite(par.data(), sizeof(double), C::N_PAR, f);
    std::fwrite(out.data(), sizeof(double), out.size(), f);
  }
  return std::fclose(f) == 0 ? 0 : 1;
}

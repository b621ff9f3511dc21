// The C++ side of bench/python.sh (docs/benchmarks.md "Python"): the loop of
// tfgen_py_eval (python/native.cpp) written in a C++ program, over the same
// controller loaded through the same compile cache and the same points.
//   python_loop HEADER POINTS.bin ROUNDS
// POINTS.bin: N, N_IN, N_PAR as doubles, then x (N x N_IN), then par (N_PAR).
// Prints one JSON line {"n": N, "s": the fastest round, "checksum": sum of out}.
#include "sim/compile.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: python_loop HEADER POINTS.bin ROUNDS\n");
    return 2;
  }
  try {
    const tfgen::rt::Controller c = tfgen::rt::load_controller(argv[1]).controller;
    std::FILE* f = std::fopen(argv[2], "rb");
    double head[3];
    if (!f || std::fread(head, sizeof(double), 3, f) != 3) throw std::runtime_error("cannot read points");
    const long long n = static_cast<long long>(head[0]), ni = static_cast<long long>(head[1]),
                    np = static_cast<long long>(head[2]), no = static_cast<long long>(c.out.size());
    if (ni != static_cast<long long>(c.in.size()) || np != static_cast<long long>(c.par.size()))
      throw std::runtime_error("points of another controller");
    std::vector<double> x(static_cast<std::size_t>(n * ni)), par(static_cast<std::size_t>(np)),
        out(static_cast<std::size_t>(n * no));
    if (std::fread(x.data(), sizeof(double), x.size(), f) != x.size() ||
        std::fread(par.data(), sizeof(double), par.size(), f) != par.size())
      throw std::runtime_error("points file too short");
    std::fclose(f);
    double best = 1e300;
    for (int r = 0; r < std::atoi(argv[3]); ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      for (long long p = 0; p < n; ++p) c.eval(x.data() + p * ni, par.data(), out.data() + p * no);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    double sum = 0;
    for (double v : out) sum += v;
    std::printf("{\"n\": %lld, \"s\": %.6g, \"checksum\": %.17g}\n", n, best, sum);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "python_loop: %s\n", e.what());
    return 1;
  }
}

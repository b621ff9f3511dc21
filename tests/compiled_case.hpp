#pragma once
namespace tfgen_test {
struct CompiledCase {
  const char* id;
  int n, rho;
  const char* known;
  void (*eval)(const double*, const double*, double*) noexcept;
  int n_in, n_par, n_out;
};
}  // namespace tfgen_test

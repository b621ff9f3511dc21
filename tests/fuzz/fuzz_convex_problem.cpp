// Convex problem files (spec convex-synthesis.md section 7): read_problem,
// then the checks density synthesis runs before any solver (check_density).
#include "fuzz_support.hpp"

#include "convex/problem.hpp"
#include "emit/numbers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tfgen_fuzz::input_file(data, size, "problem.json");
  TFGEN_FUZZ_RUN(tfgen::InputError, {
    const tfgen::convex::Problem pr = tfgen::convex::read_problem(path);
    if (pr.density) tfgen::convex::check_density(pr);
  });
  return 0;
}

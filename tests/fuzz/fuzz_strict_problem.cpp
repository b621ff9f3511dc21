// Strict-feedback problem files (spec strict-feedback.md sections 1 and 4).
#include "fuzz_support.hpp"

#include "emit/numbers.hpp"
#include "strict/problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tfgen_fuzz::input_file(data, size, "problem.json");
  TFGEN_FUZZ_RUN(tfgen::InputError, {
    const tfgen::strict::Problem pr = tfgen::strict::read_problem(path);
    (void)tfgen::strict::is_rational(pr);
  });
  return 0;
}

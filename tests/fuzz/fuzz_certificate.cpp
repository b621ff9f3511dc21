// Certificate files (NAME.certificate.json, spec convex-synthesis.md
// section 6) as `tfgen sos --certificate` reads them: JSON, then the exact
// checker; a rejection (CheckResult.ok false) is an outcome like any other.
#include "fuzz_support.hpp"

#include "convex/certificate.hpp"
#include "emit/numbers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(data, data + size);
  } catch (const nlohmann::json::exception&) {  // parse_error, or out_of_range 406 (1e400)
    return 0;  // not JSON: the command line's one line ("is not valid JSON")
  }
  TFGEN_FUZZ_RUN(tfgen::InputError, {
    const tfgen::convex::CheckResult r = tfgen::convex::check_certificate(j);
    if (!r.ok && (r.why.empty() || r.why.find('\n') != std::string::npos))
      tfgen_fuzz::finding("rejection not one line", r.why);
  });
  return 0;
}

// PEER .AT2 ground-motion records (runtime/building/ground_motion.hpp):
// read_at2 refuses a malformed file with std::runtime_error("PATH:LINE:
// message"); any other exception, or a message not naming the file, is a
// finding, and an accepted record must be finite with dt > 0.
#include "fuzz_support.hpp"

#include "building/ground_motion.hpp"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tfgen_fuzz::input_file(data, size, "record.AT2");
  TFGEN_FUZZ_RUN(std::runtime_error, {
    try {
      const tfgen::rt::GroundMotion g = tfgen::rt::read_at2(path);
      if (!(g.dt > 0) || !std::isfinite(g.dt)) tfgen_fuzz::finding("accepted record", "dt not finite and > 0");
      for (std::size_t k = 0; k < g.acc.size(); ++k)
        if (!std::isfinite(g.acc[k]) || !std::isfinite(g.vel[k]) || !std::isfinite(g.disp[k]))
          tfgen_fuzz::finding("accepted record", "a sample is not finite");
    } catch (const std::runtime_error& e) {
      if (std::string(e.what()).rfind(path, 0) != 0) tfgen_fuzz::finding("refusal without the file", e.what());
      throw;
    }
  });
  return 0;
}

#include "strict/step.hpp"

#include "emit/render.hpp"
#include "strict/templates.hpp"
#include "version.hpp"

#include <cctype>
#include <map>

namespace tfgen::strict {

std::string render_step(const Problem& pr, const Options& o) {
  const bool c = o.variant.lang == Lang::C;
  const ScalarStyle style = scalar_style(o.variant);
  std::string guard = "TFGEN_" + pr.name + (c ? "_STEP_H" : "_STEP_HPP");
  for (auto& ch : guard) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::map<std::string, std::string> v = {
      {"name", pr.name},
      {"version", TFGEN_VERSION},
      {"command", o.command},
      {"method", o.step && *o.step == StepMethod::Euler ? "euler" : "rk4"},
      {"T", style.type},
      {"f", style.literal_suffix},
      {"include", pr.name + (c ? ".h" : ".hpp")},
      {"guard", guard},
  };
  return render(strict_template_text(c ? "strict_step.h.in" : "strict_step.hpp.in"), v);
}

}  // namespace tfgen::strict

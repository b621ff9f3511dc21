#include "strict/step.hpp"

#include "emit/render.hpp"
#include "strict/templates.hpp"
#include "version.hpp"

#include <fmt/format.h>

#include <cctype>
#include <map>

namespace tfgen::strict {

std::string render_step(const Problem& pr, const Options& o) {
  const bool c = o.variant.lang == Lang::C;
  const ScalarStyle style = scalar_style(o.variant);
  const std::string guard = include_guard(pr.name, c ? "_STEP_H" : "_STEP_HPP");
  // The copies, element by element (compilers turn copy loops into memcpy calls).
  const std::string st = c ? "s->" : "s.";
  const std::size_t n = pr.n(), p = pr.p(), th = 2 * n + 1;
  std::string load, stage_copy, commit;
  for (std::size_t i = 0; i < n; ++i) load += fmt::format("  in[{}] = x[{}];\n", i, i);
  for (std::size_t j = 0; j <= n; ++j) load += fmt::format("  in[{}] = yr[{}];\n", n + j, j);
  for (std::size_t a = 0; a < p; ++a) load += fmt::format("  in[{}] = {}theta_hat[{}];\n", th + a, st, a);
  for (std::size_t i = 0; i < th; ++i) stage_copy += fmt::format("  stage[{}] = in[{}];\n", i, i);
  for (std::size_t a = 0; a < p; ++a) commit += fmt::format("  {0}theta_hat[{1}] = th[{1}];\n  {0}carry[{1}] = carry[{1}];\n", st, a);
  for (std::size_t i = 0; i < n; ++i) commit += fmt::format("  {}z[{}] = out[{}];\n", st, i, 1 + p + i);
  const std::map<std::string, std::string> v = {
      {"load", load},
      {"stage_copy", stage_copy},
      {"commit", commit},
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

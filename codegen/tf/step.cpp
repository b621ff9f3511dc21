#include "tf/step.hpp"

#include "emit/render.hpp"
#include "tf/templates.hpp"
#include "version.hpp"

#include <fmt/format.h>

#include <cctype>
#include <map>
#include <stdexcept>

namespace tfgen {
namespace {

std::size_t slot_index(const std::vector<std::string>& slots, const std::string& name) {
  for (std::size_t i = 0; i < slots.size(); ++i)
    if (slots[i] == name) return i;
  throw std::logic_error("no slot " + name);
}

}  // namespace

// The integrated vector x = [eta, lambda, theta_hat, rho_hat] is contiguous
// in the input slots, starting at eta[1], and the filter gains k[1..n] are
// contiguous in the parameters; both are checked here.
std::string render_step(const Design& d, const OutputOptions& opt) {
  const ScalarStyle style = scalar_style(opt);
  const Spec& spec = d.spec;
  const Layout& L = d.layout;
  const std::size_t in_x = slot_index(L.in, "eta[1]");
  std::vector<std::string> x_slots;
  for (int i = 1; i <= L.n; ++i) x_slots.push_back(fmt::format("eta[{}]", i));
  for (int i = 1; i <= L.n; ++i) x_slots.push_back(fmt::format("lambda[{}]", i));
  for (int i = 1; i <= L.q; ++i) x_slots.push_back(fmt::format("theta_hat[{}]", i));
  x_slots.push_back("rho_hat");
  for (std::size_t i = 0; i < x_slots.size(); ++i)
    if (slot_index(L.in, x_slots[i]) != in_x + i) throw std::logic_error("state slots are not contiguous");
  const std::size_t in_yr = slot_index(L.in, "yr[0]");
  for (int j = 0; j <= L.rho; ++j)
    if (slot_index(L.in, fmt::format("yr[{}]", j)) != in_yr + static_cast<std::size_t>(j))
      throw std::logic_error("reference slots are not contiguous");
  const std::size_t par_k = slot_index(L.par, "k[1]");
  for (int i = 1; i <= L.n; ++i)
    if (slot_index(L.par, fmt::format("k[{}]", i)) != par_k + static_cast<std::size_t>(i - 1))
      throw std::logic_error("filter gain slots are not contiguous");
  const std::size_t out_th = slot_index(L.out, "theta_hat_dot[1]");
  for (int i = 1; i <= L.q; ++i)
    if (slot_index(L.out, fmt::format("theta_hat_dot[{}]", i)) != out_th + static_cast<std::size_t>(i - 1))
      throw std::logic_error("update law slots are not contiguous");
  const std::size_t out_z = slot_index(L.out, "z[1]");
  for (int i = 1; i <= L.rho; ++i)
    if (slot_index(L.out, fmt::format("z[{}]", i)) != out_z + static_cast<std::size_t>(i - 1))
      throw std::logic_error("z slots are not contiguous");

  const bool c = opt.lang == Lang::C;
  const std::string method = opt.step == StepMethod::Euler ? "euler" : "rk4";
  // The element-by-element copies (compilers turn copy and fill loops into
  // memcpy and memset calls, which the object must not need).
  const std::string st = c ? "s->" : "s.", fin = c ? "isfinite" : "std::isfinite";
  std::vector<std::string> fields;  // the state field of each entry of x
  for (int i = 0; i < L.n; ++i) fields.push_back(fmt::format("eta[{}]", i));
  for (int i = 0; i < L.n; ++i) fields.push_back(fmt::format("lambda[{}]", i));
  for (int i = 0; i < L.q; ++i) fields.push_back(fmt::format("theta_hat[{}]", i));
  fields.push_back("rho_hat");
  std::string init, load, yr_ok, save_z, stage_copy, commit, rates_copy;
  // init stores `zero`, read from a volatile: a run of constant stores
  // becomes a memset call (clang), a value unknown at compile time does not.
  for (int i = 0; i < L.n; ++i) init += fmt::format("  {}eta[{}] = zero;\n", st, i);
  for (int i = 0; i < L.n; ++i) init += fmt::format("  {}lambda[{}] = zero;\n", st, i);
  for (int i = 0; i < L.q; ++i) init += fmt::format("  {}theta_hat[{}] = theta_hat0 ? theta_hat0[{}] : zero;\n", st, i, i);
  for (int i = 0; i < L.rho; ++i) init += fmt::format("  {}z[{}] = zero;\n", st, i);
  for (std::size_t i = 0; i < fields.size(); ++i) init += fmt::format("  {}carry[{}] = zero;\n", st, i);
  for (int i = 0; i < L.q; ++i)
    rates_copy += fmt::format("  dx[{}] = out[{}];\n", 2 * L.n + i, out_th + static_cast<std::size_t>(i));
  rates_copy += fmt::format("  dx[{}] = out[{}];\n", 2 * L.n + L.q, slot_index(L.out, "rho_hat_dot"));
  for (int j = 0; j <= L.rho; ++j) {
    load += fmt::format("  in[{}] = yr[{}];\n", in_yr + static_cast<std::size_t>(j), j);
    yr_ok += fmt::format(" && {}(yr[{}])", fin, j);
  }
  for (std::size_t i = 0; i < fields.size(); ++i) load += fmt::format("  in[{}] = {}{};\n", in_x + i, st, fields[i]);
  for (int i = 0; i < L.rho; ++i) save_z += fmt::format("  z[{}] = out[{}];\n", i, out_z + static_cast<std::size_t>(i));
  for (std::size_t j = 0; j < in_x; ++j) stage_copy += fmt::format("  stage[{}] = in[{}];\n", j, j);
  for (std::size_t i = 0; i < fields.size(); ++i) commit += fmt::format("  {}{} = x1[{}];\n", st, fields[i], i);
  for (std::size_t i = 0; i < fields.size(); ++i) commit += fmt::format("  {}carry[{}] = c1[{}];\n", st, i, i);
  for (int i = 0; i < L.rho; ++i) commit += fmt::format("  {}z[{}] = z[{}];\n", st, i, i);
  const std::map<std::string, std::string> v = {
      {"name", spec.name},
      {"version", TFGEN_VERSION},
      {"command", canonical_command(spec, opt, true)},
      {"method", method},
      {"T", style.type},
      {"f", style.literal_suffix},
      {"include", spec.name + (c ? ".h" : ".hpp")},
      {"guard", include_guard(spec.name, c ? "_STEP_H" : "_STEP_HPP")},
      {"in_y", std::to_string(slot_index(L.in, "y"))},
      {"in_x", std::to_string(in_x)},
      {"par_k", std::to_string(par_k)},
      {"out_u", std::to_string(slot_index(L.out, "u"))},
      {"init_arrays", init},
      {"load", load},
      {"yr_ok", yr_ok},
      {"save_z", save_z},
      {"stage_copy", stage_copy},
      {"commit", commit},
      {"rates_copy", rates_copy},
      {"sampling", sampling_banner(opt.sampling ? &*opt.sampling : nullptr, c)},
  };
  return render(template_text(c ? "step.h.in" : "step.hpp.in"), v);
}

}  // namespace tfgen

#include "tf/sampling_from.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <set>

namespace tfgen {
namespace {

using nlohmann::json;

SpecError bad(const std::string& path, const std::string& why) {
  return SpecError("--sampling-from " + path + ": " + why);
}

std::string numbers(const json& a) {
  std::string s;
  for (const auto& v : a) s += fmt::format("{}{}", s.empty() ? "" : ",", v.get<double>());
  return s;
}

// "b0=1,a2=1,a1=5,a0=0" of the run's θ, in the summary's order.
std::string plant_text(const json& theta) {
  std::string s;
  for (const auto& [name, v] : theta.items()) s += fmt::format("{}{}={}", s.empty() ? "" : ",", name, v.get<double>());
  return s;
}

std::string gains_text(const json& g) {
  if (g.contains("kappa") && g["kappa"].is_number()) return fmt::format("kappa = {}", g["kappa"].get<double>());
  return fmt::format("c = {}, d = {}, gamma = {}", numbers(g["c"]), numbers(g["d"]), g["gamma"].get<double>());
}

// The run's controller is this spec's: n, rho and the names of the known coefficients.
void check_same_controller(const json& s, const Spec& spec, const std::string& path) {
  const json& c = s["controller"];
  if (c["n"].get<int>() != spec.n || c["rho"].get<int>() != spec.rho())
    throw bad(path, fmt::format("the run's controller has n = {}, rho = {}, not n = {}, rho = {}", c["n"].get<int>(),
                                c["rho"].get<int>(), spec.n, spec.rho()));
  std::set<std::string> run_known, ours;
  for (const auto& [name, v] : s["plant"]["known"].items()) run_known.insert(name);
  for (const auto& [i, v] : spec.known) ours.insert(spec.theta_name(i));
  if (run_known != ours) throw bad(path, "the run's controller has other known coefficients (--known)");
}

}  // namespace

SamplingLimits read_sampling_limits(const std::string& path, const Spec& spec) {
  std::ifstream f(path);
  if (!f) throw bad(path, "cannot read the file");
  json s;
  try {
    s = json::parse(f);
  } catch (const json::exception&) {
    throw bad(path, "not a JSON file");
  }
  try {
    if (!s.is_object() || !s.contains("controller") || !s.contains("sampling_limits"))
      throw bad(path, "not a tfsim summary.json (no \"controller\" and \"sampling_limits\")");
    check_same_controller(s, spec, path);
    const json& lim = s["sampling_limits"];
    if (!lim.is_object())
      throw bad(path, fmt::format("the run has no sampling limits (status '{}': it did not finish)",
                                  s["status"].get<std::string>()));
    SamplingLimits out;
    out.step_euler = lim["step_euler"].get<double>();
    out.step_rk4 = lim["step_rk4"].get<double>();
    out.source = path;
    out.setting = fmt::format("plant {}; gains {}, k = {}; t in [0, {}] s", plant_text(s["plant"]["theta"]),
                              gains_text(s["gains"]), numbers(s["gains"]["k"]), s["run"]["t_stop"].get<double>());
    return out;
  } catch (const json::exception&) {
    throw bad(path, "not a tfsim summary.json (a field is missing or of the wrong type)");
  }
}

std::string sampling_banner(const SamplingLimits* l, bool c_comment) {
  const char* p = c_comment ? " *" : "//";
  if (!l)
    return fmt::format(
        "{0} Sampling limit: the largest stable dt depends on the plant and the gains, which\n"
        "{0} the generator does not know: tfsim reports it for a run (summary.json\n"
        "{0} \"sampling_limits\"), and --sampling-from RUN/summary.json quotes it here.\n",
        p);
  return fmt::format(
      "{0} Sampling limit, from the tfsim run {1}:\n"
      "{0}   {2}.\n"
      "{0} Along that run the loop stays stable with step_euler for dt <= {3:.4g} s and\n"
      "{0} with step_rk4 for dt <= {4:.4g} s (the one-period map of each step at the run's\n"
      "{0} states; docs/embedded.md). Another plant, other gains or a longer run can need less.\n",
      p, l->source, l->setting, l->step_euler, l->step_rk4);
}

}  // namespace tfgen

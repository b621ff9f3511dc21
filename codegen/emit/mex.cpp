#include "emit/mex.hpp"

#include "emit/names.hpp"
#include "emit/render.hpp"
#include "emit/templates.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <stdexcept>

namespace tfgen {
namespace {

std::string base_name(const std::string& slot) { return slot.substr(0, slot.find('[')); }

// 'a', 'b', ... as a MATLAB cell array's body, eight names a line.
std::string cell_body(const std::vector<std::string>& xs) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (i > 0) s += i % 8 == 0 ? ", ...\n    " : ", ";
    s += "'" + xs[i] + "'";
  }
  return s;
}

template <class F>
std::string join(const std::vector<OutputGroup>& gs, const char* sep, F f) {
  std::string s;
  for (std::size_t k = 0; k < gs.size(); ++k) s += (k ? sep : "") + f(gs[k]);
  return s;
}

std::string join(const std::vector<std::string>& xs) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? ", " : "") + xs[i];
  return s.empty() ? "(none)" : s;
}

// " *   theta_hat_dot  out[1..3], theta_hat_dot[1], ..." lines of the gateway's banner.
std::string group_doc(const std::vector<OutputGroup>& gs, const std::vector<std::string>& out) {
  std::size_t width = 0;
  for (const auto& g : gs) width = std::max(width, g.name.size());
  std::string s;
  for (std::size_t k = 0; k < gs.size(); ++k) {
    const OutputGroup& g = gs[k];
    const std::string range = g.count == 1 ? "out[" + std::to_string(g.first) + "]"
                                           : "out[" + std::to_string(g.first) + ".." +
                                                 std::to_string(g.first + g.count - 1) + "]";
    s += " *   " + std::to_string(k + 1) + ". " + g.name + std::string(width - g.name.size(), ' ') + "  " +
         std::to_string(g.count) + "x1, " + range + " = " + out[g.first] +
         (g.count > 1 ? " .. " + out[g.first + g.count - 1] : "") + "\n";
  }
  return s;
}

}  // namespace

std::vector<OutputGroup> output_groups(const std::vector<std::string>& out) {
  std::vector<OutputGroup> gs;
  std::set<std::string> seen;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::string b = base_name(out[k]);
    if (!gs.empty() && gs.back().name == b) {
      ++gs.back().count;
      continue;
    }
    if (!seen.insert(b).second) throw std::logic_error("output slots of '" + b + "' are not consecutive");
    gs.push_back({b, k, 1});
  }
  return gs;
}

std::vector<std::pair<std::string, std::string>> mex_files(const MexRequest& r, const Slots& slots) {
  check_name("name", r.name, NameRole::Controller, true);  // every front end: a MATLAB/Octave function
  const std::vector<OutputGroup> gs = output_groups(slots.out);
  std::vector<std::string> group_names;
  for (const auto& g : gs) group_names.push_back(g.name);
  const std::map<std::string, std::string> v = {
      {"name", r.name},
      {"upper_name", upper(r.name)},
      {"header", r.header},
      {"generator", r.generator},
      {"command", r.command},
      {"in_list", join(slots.in)},
      {"par_list", join(slots.par)},
      {"n_in", std::to_string(slots.in.size())},
      {"n_par", std::to_string(slots.par.size())},
      {"n_out", std::to_string(slots.out.size())},
      {"n_groups", std::to_string(gs.size())},
      {"nargin_text", slots.par.empty() ? "1 or 2 arguments (in[, par])" : "2 arguments (in, par)"},
      {"group_list", join(gs, ", ", [](const OutputGroup& g) { return g.name; })},
      {"group_first", join(gs, ", ", [](const OutputGroup& g) { return std::to_string(g.first); })},
      {"group_count", join(gs, ", ", [](const OutputGroup& g) { return std::to_string(g.count); })},
      {"group_doc", group_doc(gs, slots.out)},
      {"first_in", slots.in.empty() ? "" : slots.in[0]},
      {"in_cell", cell_body(slots.in)},
      {"par_cell", cell_body(slots.par)},
      {"out_cell", cell_body(slots.out)},
      {"group_cell", cell_body(group_names)},
  };
  return {{r.name + "_mex.c", render(emit_template_text("mex.c.in"), v)},
          {r.name + "_slots.m", render(emit_template_text("slots.m.in"), v)}};
}

}  // namespace tfgen

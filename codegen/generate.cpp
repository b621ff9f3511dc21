#include "generate.hpp"

#include "lower.hpp"
#include "render.hpp"
#include "version.hpp"

#include <cln/real.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tfgen {
namespace {

std::string join_quoted(const std::vector<std::string>& xs) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? ", \"" : "\"") + xs[i] + "\"";
  return s;
}

std::string join(const std::vector<std::string>& xs) {
  std::string s;
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? ", " : "") + xs[i];
  return s;
}

std::string known_list(const Spec& spec, const std::string& sep) {
  std::string s;
  for (const auto& [i, text] : spec.known_text) s += (s.empty() ? "" : sep) + spec.theta_name(i) + "=" + text;
  return s;
}

}  // namespace

std::string canonical_command(const Spec& spec) {
  std::string cmd = fmt::format("tfgen --n {} --rho {}", spec.n, spec.rho());
  if (!spec.known.empty()) cmd += " --known " + known_list(spec, ",");
  if (spec.design == DesignKind::Robust) cmd += " --design robust";
  if (spec.name != spec.default_name()) cmd += " --name " + spec.name;
  return cmd;
}

Generated generate(const Spec& spec) { return generate(*derive(spec)); }

Generated generate(const Design& d) {
  const Spec& spec = d.spec;
  const Layout& L = d.layout;
  const Program prog = lower(*d.dag, d.out);  // adds sub-product nodes to the DAG
  const ScalarStyle style = ScalarStyle::cpp_double();
  const PrintedBody body = print_body(prog, L, style);

  Generated g;
  g.header_file = spec.name + ".hpp";
  g.manifest_file = spec.name + ".json";
  g.dag_nodes = d.dag->size();
  g.reachable_nodes = d.dag->reachable(d.out).size();  // before lowering
  g.temps = body.temp_count;
  g.ops = body.ops;

  std::string guard = "TFGEN_" + spec.name + "_HPP";
  for (auto& ch : guard) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::string design = spec.design == DesignKind::Robust ? "robust" : "ideal";
  const std::map<std::string, std::string> hv = {
      {"name", spec.name},
      {"version", TFGEN_VERSION},
      {"design", design},
      {"n", std::to_string(L.n)},
      {"m", std::to_string(L.m)},
      {"rho", std::to_string(L.rho)},
      {"q", std::to_string(L.q)},
      {"known", spec.known.empty() ? "none" : known_list(spec, ", ")},
      {"command", canonical_command(spec)},
      {"in_list", join(L.in)},
      {"par_list", join(L.par)},
      {"out_list", join(L.out)},
      {"guard", guard},
      {"n_in", std::to_string(L.in.size())},
      {"n_par", std::to_string(L.par.size())},
      {"n_out", std::to_string(L.out.size())},
      {"in_names", join_quoted(L.in)},
      {"par_names", join_quoted(L.par)},
      {"out_names", join_quoted(L.out)},
      {"ops", std::to_string(body.ops.total())},
      {"temps", std::to_string(body.temp_count)},
      {"scalar", style.type},
      {"reads", body.reads},
      {"body", body.temps},
      {"outs", body.outs},
  };
  g.header = render(template_text("controller.hpp.in"), hv);

  using nlohmann::ordered_json;
  ordered_json theta = ordered_json::array();
  for (int i = 0; i < spec.theta_size(); ++i) {
    ordered_json e;
    e["name"] = spec.theta_name(i);
    const auto it = spec.known.find(i);
    e["known"] = it != spec.known.end();
    e["value"] = it != spec.known.end() ? ordered_json(cln::double_approx(it->second)) : ordered_json(nullptr);
    theta.push_back(e);
  }
  ordered_json stats;
  stats["dag_nodes"] = g.reachable_nodes;
  stats["temporaries"] = g.temps;
  stats["ops"] = {{"add", body.ops.adds}, {"mul", body.ops.muls}, {"div", body.ops.divs},
                  {"pow", body.ops.pows}, {"total", body.ops.total()}};
  const auto dump = [](const ordered_json& j) { return j.dump(); };
  const std::map<std::string, std::string> mv = {
      {"name", dump(spec.name)},
      {"generator", dump(std::string("tfgen ") + TFGEN_VERSION)},
      {"n", std::to_string(L.n)},
      {"m", std::to_string(L.m)},
      {"rho", std::to_string(L.rho)},
      {"q", std::to_string(L.q)},
      {"design", dump(design)},
      {"theta", dump(theta)},
      {"in", dump(L.in)},
      {"par", dump(L.par)},
      {"out", dump(L.out)},
      {"stats", dump(stats)},
  };
  g.manifest = render(template_text("manifest.json.in"), mv);
  return g;
}

OpCount control_op_count(const Spec& spec) {
  const auto d = derive(spec);
  const std::size_t q = static_cast<std::size_t>(d->layout.q);
  const std::vector<NodeId> outs(d->out.begin(), d->out.begin() + static_cast<long>(q + 2));
  return print_body(lower(*d->dag, outs), d->layout, ScalarStyle::cpp_double()).ops;
}

void write_atomically(const std::string& dir, const Generated& g) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error("cannot create output directory '" + dir + "'" +
                             (ec ? ": " + ec.message() : std::string()));
  const std::vector<std::pair<std::string, const std::string*>> files = {
      {g.header_file, &g.header}, {g.manifest_file, &g.manifest}};
  std::vector<std::pair<fs::path, fs::path>> staged;
  const auto cleanup = [&] {
    for (const auto& [tmp, dst] : staged) fs::remove(tmp, ec);
  };
  for (const auto& [name, text] : files) {
    const fs::path dst = fs::path(dir) / name;
    const fs::path tmp = fs::path(dir) / ("." + name + ".tmp");
    std::ofstream os(tmp, std::ios::binary);
    if (os) os << *text;
    if (os) os.close();
    if (!os) {
      fs::remove(tmp, ec);
      cleanup();
      throw std::runtime_error("cannot write '" + dst.string() + "'");
    }
    staged.emplace_back(tmp, dst);
  }
  for (const auto& [tmp, dst] : staged) {
    fs::rename(tmp, dst, ec);
    if (ec) {
      cleanup();
      throw std::runtime_error("cannot write '" + dst.string() + "': " + ec.message());
    }
  }
}

}  // namespace tfgen

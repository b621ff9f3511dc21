#include "emit/manifest.hpp"

namespace tfgen {

std::map<std::string, std::string> manifest_values(const Slots& slots, const Emitted& e) {
  using nlohmann::ordered_json;
  const OpCount& ops = e.body.ops;
  ordered_json stats;
  stats["dag_nodes"] = e.reachable_nodes;
  stats["temporaries"] = e.body.temp_count;
  stats["ops"] = {{"add", ops.adds}, {"mul", ops.muls}, {"div", ops.divs}, {"pow", ops.pows}};
  if (ops.funcs > 0) stats["ops"]["func"] = ops.funcs;  // absent when zero: older manifests unchanged
  stats["ops"]["total"] = ops.total();
  const auto dump = [](const ordered_json& j) { return j.dump(); };
  return {{"in", dump(slots.in)}, {"par", dump(slots.par)}, {"out", dump(slots.out)}, {"stats", dump(stats)}};
}

nlohmann::ordered_json jacobian_json(const Slots& slots, const Emitted& j) {
  nlohmann::ordered_json nonzeros = nlohmann::ordered_json::array();
  for (const auto& [k, i] : j.nonzeros) nonzeros.push_back({k, i});
  return {{"rows", slots.out}, {"cols", slots.in}, {"nonzeros", nonzeros}, {"ops", j.body.ops.total()}};
}

}  // namespace tfgen

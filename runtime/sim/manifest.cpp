#include "sim/manifest.hpp"

#include "sim/parse.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <vector>

namespace tfgen::rt {

namespace fs = std::filesystem;
using nlohmann::json;

json read_manifest(const std::string& header) {
  const fs::path man = fs::path(header).replace_extension(".json");
  std::ifstream f(man);
  if (!f) throw BadInput("--header: no manifest " + man.string() + " beside the header");
  try {
    return json::parse(f);
  } catch (const json::exception& e) {
    throw BadInput("--header: manifest " + man.string() + " is not valid JSON");
  }
}

namespace {

// The quoted names of `constexpr const char* WHAT_NAMES[...] = {...};`, or
// nullopt when the header has no such array.
std::optional<std::vector<std::string>> slot_names(const std::string& text, const std::string& what) {
  const std::regex array("constexpr const char\\* " + what + "_NAMES\\[[^\\]]*\\] = \\{([^}]*)\\};");
  std::smatch m;
  if (!std::regex_search(text, m, array)) return std::nullopt;
  std::vector<std::string> names;
  const std::string body = m[1];
  const std::regex quoted("\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), quoted); it != std::sregex_iterator(); ++it)
    names.push_back((*it)[1]);
  return names;
}

std::string first_match(const std::string& text, const std::regex& re) {
  std::smatch m;
  return std::regex_search(text, m, re) ? std::string(m[1]) : std::string();
}

}  // namespace

void check_header_manifest(const std::string& header, const json& man, const std::string& option) {
  std::ifstream f(header);
  if (!f) throw BadInput(fmt::format("{}: cannot read {}", option, header));
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const std::string man_path = fs::path(header).replace_extension(".json").string();
  auto differ = [&](const std::string& field, const std::string& in_header, const std::string& in_manifest) {
    throw BadInput(fmt::format("{} {} does not match its manifest {}: {} is {} in the header, {} in the manifest "
                               "(regenerate both with tfgen)",
                               option, header, man_path, field, in_header, in_manifest));
  };
  const std::string ns = first_match(text, std::regex("namespace ([A-Za-z_][A-Za-z0-9_]*) \\{"));
  if (man.contains("name") && man["name"].is_string() && !ns.empty() && ns != man["name"].get<std::string>())
    differ("the name", ns, man["name"].get<std::string>());
  const std::string design = first_match(text, std::regex("\\(([a-z-]+) design\\)"));
  if (!design.empty()) {
    const std::string md = man.contains("design") && man["design"].is_string() ? man["design"].get<std::string>() : "ideal";
    if (design != md) differ("the design", design, md);
  }
  for (const auto& [what, key] : {std::pair<const char*, const char*>{"IN", "in"}, {"PAR", "par"}, {"OUT", "out"}}) {
    const auto names = slot_names(text, what);
    if (!names || !man.contains(key) || !man[key].is_array()) continue;
    std::vector<std::string> listed;
    for (const json& s : man[key]) listed.push_back(s.is_string() ? s.get<std::string>() : s.dump());
    if (listed.size() != names->size())
      differ(fmt::format("the number of {} slots", key), std::to_string(names->size()), std::to_string(listed.size()));
    for (std::size_t i = 0; i < listed.size(); ++i)
      if (listed[i] != (*names)[i]) differ(fmt::format("{} slot {}", key, i + 1), (*names)[i], listed[i]);
  }
}

}  // namespace tfgen::rt

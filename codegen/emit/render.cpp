#include "emit/render.hpp"

#include <cctype>
#include <stdexcept>

namespace tfgen {

std::string render(const std::string& tpl, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = tpl.find("{{", pos);
    if (open == std::string::npos) break;
    // "{{{x}}}" renders as "{" + x + "}": the key starts at the last "{{".
    std::size_t key_start = open + 2;
    std::size_t lead = open;
    while (key_start < tpl.size() && tpl[key_start] == '{') ++key_start, ++lead;
    const std::size_t close = tpl.find("}}", key_start);
    if (close == std::string::npos) throw std::logic_error("unterminated {{ in template");
    const std::string key = tpl.substr(key_start, close - key_start);
    const auto it = values.find(key);
    if (it == values.end()) throw std::logic_error("template key '" + key + "' has no value");
    out.append(tpl, pos, lead - pos);
    out += it->second;
    pos = close + 2;
  }
  out.append(tpl, pos, std::string::npos);
  return out;
}

std::string upper(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

std::string include_guard(const std::string& name, const std::string& suffix) { return upper("TFGEN_" + name + suffix); }

}  // namespace tfgen

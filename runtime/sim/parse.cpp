#include "sim/parse.hpp"

#include <cmath>
#include <sstream>

namespace tfgen::rt {

// The runtime does not link the generator (its installed component stands
// alone), so this is the runtime's copy of tfgen::one_line (emit/numbers).
std::string one_line(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c < 0x20 || c == 0x7f) out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
    else out += ch;
  }
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> v;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) v.push_back(cur);
  if (!s.empty() && s.back() == sep) v.push_back("");
  return v;
}

std::pair<std::string, std::string> key_value(const std::string& item, const std::string& what) {
  const auto eq = item.find('=');
  if (eq == std::string::npos || eq == 0)
    throw BadInput(what + ": expected NAME=VALUE, got '" + item + "'");
  return {item.substr(0, eq), item.substr(eq + 1)};
}

double parse_number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(v))
    throw BadInput(what + ": '" + text + "' is not a finite number");
  return v;
}

std::string command_line(const std::string& prog, int argc, char** argv) {
  std::string c = prog;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const bool plain = !s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./=,:+-") ==
                                         std::string::npos;
    c += " " + (plain ? s : "'" + s + "'");
  }
  return c;
}

}  // namespace tfgen::rt

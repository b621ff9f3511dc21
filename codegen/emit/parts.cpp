#include "emit/parts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstdint>
#include <map>
#include <set>

namespace tfgen {
namespace {

// What one assignment (or a part) reads: temporaries and variables.
struct Uses {
  std::set<std::size_t> temps;
  std::set<std::uint32_t> vars;
};

// The temporaries and variables the printed expression of `id` names: the
// printer's recursion (printer.cpp), stopping at temporaries. `root`: id is
// the temporary being defined, printed by its expression.
void collect(const Program& p, NodeId id, bool root, Uses& u) {
  if (!root)
    if (const auto it = p.temp_of.find(id); it != p.temp_of.end()) {
      u.temps.insert(it->second);
      return;
    }
  const Node& n = p.dag->node(id);
  switch (n.kind) {
    case Kind::Const: return;
    case Kind::Var: u.vars.insert(n.var); return;
    case Kind::Add:
      for (const auto& term : p.terms(id)) collect(p, term.first, false, u);
      return;
    case Kind::Mul:
      for (const auto& factor : p.factors(id)) collect(p, factor.first, false, u);
      return;
    case Kind::Func: collect(p, n.arg, false, u); return;
  }
}

struct Part {
  std::size_t begin = 0, end = 0;  // lines [begin, end)
  Uses uses;
  std::vector<std::size_t> imports, exports;  // temporaries read from / written to mid
  bool writes_array = false;                  // assigns an output
};

// mid's slots: the function variables used by any part first (written by
// the caller, never freed), then the temporaries a later part reads, each
// from before the part that defines it until after its last reader.
struct MidLayout {
  std::map<std::uint32_t, std::size_t> aux;   // variable -> slot
  std::map<std::size_t, std::size_t> temp;    // temporary -> slot
  std::size_t size = 0;
};

MidLayout layout_mid(const std::vector<Part>& parts, const Slots& slots, const std::vector<std::size_t>& last_use) {
  MidLayout m;
  for (const Part& part : parts)
    for (std::uint32_t v : part.uses.vars)
      if (slots.is_aux(v) && !m.aux.count(v)) m.aux.emplace(v, m.aux.size());
  m.size = m.aux.size();
  std::vector<std::size_t> free;  // reused last-freed first
  for (std::size_t c = 0; c < parts.size(); ++c) {
    for (std::size_t t : parts[c].exports) {
      std::size_t slot = m.size;
      if (!free.empty()) slot = free.back(), free.pop_back();
      else ++m.size;
      m.temp.emplace(t, slot);
    }
    for (std::size_t t : parts[c].imports)
      if (last_use[t] == c) free.push_back(m.temp.at(t));
  }
  return m;
}

// The lines cut into parts of at most `length`, with what each reads and
// passes on; last_use[t]: the last part that reads temporary t.
std::vector<Part> cut(const Program& p, const std::vector<BodyLine>& lines, std::size_t length,
                      std::vector<std::size_t>& last_use) {
  std::vector<Part> parts;
  std::vector<std::size_t> def(p.temps.size(), 0);
  last_use.assign(p.temps.size(), 0);
  for (std::size_t begin = 0; begin < lines.size(); begin += length) {
    Part part;
    part.begin = begin, part.end = std::min(lines.size(), begin + length);
    for (std::size_t i = part.begin; i < part.end; ++i) {
      const BodyLine& l = lines[i];
      collect(p, l.node, l.temp != BodyLine::kNoTemp, part.uses);
      if (l.temp != BodyLine::kNoTemp) def[l.temp] = parts.size();
      else part.writes_array = true;
    }
    for (std::size_t t : part.uses.temps) {
      last_use[t] = std::max(last_use[t], parts.size());
      if (def[t] < parts.size()) part.imports.push_back(t);
    }
    parts.push_back(std::move(part));
  }
  for (std::size_t c = 0; c < parts.size(); ++c)
    for (std::size_t i = parts[c].begin; i < parts[c].end; ++i)
      if (const std::size_t t = lines[i].temp; t != BodyLine::kNoTemp && last_use[t] > c) parts[c].exports.push_back(t);
  return parts;
}

// FNV-1a, 64 bits: the parts' names are unique to their text and length.
std::string text_hash(const std::vector<BodyLine>& lines, const std::string& salt) {
  std::uint64_t h = 1469598103934665603ull;
  const auto add = [&h](const std::string& s) {
    for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
    h = (h ^ 0xffu) * 1099511628211ull;
  };
  add(salt);
  for (const BodyLine& l : lines) add(l.text);
  return fmt::format("{:012x}", h >> 16);
}

struct PartPrinter {
  const Program& p;
  const Slots& slots;
  const ScalarStyle& style;
  const std::vector<BodyLine>& lines;
  const std::string& array;
  const std::string& indent;
  const MidLayout& mid;
  std::string name;  // tfgen_<hash>_part; part c is name + c

  std::string function(const Part& part, std::size_t c, std::size_t count) const {
    const std::string &T = style.type, &L = style.local_t();
    std::string reads, unused;
    bool reads_in = false, reads_par = false;
    for (std::uint32_t v : part.uses.vars) {
      const std::string local = local_name(slots.name(v));
      if (slots.is_aux(v))
        reads += fmt::format("{}const {} {} = mid[{}];  // {}\n", indent, L, local, mid.aux.at(v), slots.name(v));
      else
        reads += fmt::format("{}const {} {} = {}[{}];  // {}\n", indent, L, local, slots.is_input(v) ? "in" : "par",
                             slots.slot(v), slots.name(v));
      (slots.is_input(v) ? reads_in : reads_par) |= !slots.is_aux(v);
    }
    for (std::size_t t : part.imports) reads += fmt::format("{}const {} t{} = mid[{}];\n", indent, L, t, mid.temp.at(t));
    const bool uses_mid = !part.imports.empty() || !part.exports.empty() ||
                          std::any_of(part.uses.vars.begin(), part.uses.vars.end(), [&](std::uint32_t v) { return slots.is_aux(v); });
    for (const auto& [used, what] : {std::pair{reads_in, "in"}, {reads_par, "par"}, {uses_mid, "mid"}, {part.writes_array, array.c_str()}})
      if (!used) unused += fmt::format("{}(void){};\n", indent, what);
    std::string body;
    for (std::size_t i = part.begin; i < part.end; ++i) body += lines[i].text;
    for (std::size_t t : part.exports) body += fmt::format("{}mid[{}] = t{};\n", indent, mid.temp.at(t), t);
    const std::string what = fmt::format("Part {} of {} of the function below.", c + 1, count);
    return fmt::format("{}\n{} void {}{}(const {}* in, const {}* par, {}* mid, {}* {}){} {{\n{}{}{}}}\n",
                       style.c ? "/* " + what + " */" : "// " + what, style.c ? "static inline" : "inline", name, c, T, style.par_t(), T, T, array,
                       style.c ? "" : " noexcept", unused, reads, body);
  }

  // The caller's body: mid, the function variables into it, the calls.
  std::string calls(std::size_t count) const {
    std::string s = fmt::format("{}{} mid[{}];  // the values a part passes to a later one\n", indent, style.type,
                                std::max<std::size_t>(mid.size, 1));
    for (const auto& [v, slot] : mid.aux) s += fmt::format("{}mid[{}] = {};\n", indent, slot, local_name(slots.name(v)));
    for (std::size_t c = 0; c < count; ++c) s += fmt::format("{}{}{}(in, par, mid, {});\n", indent, name, c, array);
    return s;
  }
};

}  // namespace

PartRule part_rule() {
  static const PartRule rule = [] {
    const char* v = std::getenv("TFGEN_PART_LINES");
    if (!v || !*v) return PartRule{kSplitAbove, kPartLines};
    const auto n = static_cast<std::size_t>(std::strtoul(v, nullptr, 10));
    return PartRule{n, n};
  }();
  return rule;
}

void split_into_parts(const Program& program, const Slots& slots, const ScalarStyle& style,
                      const std::vector<BodyLine>& lines, const std::string& array, const std::string& indent,
                      PrintedBody& b) {
  const PartRule rule = part_rule();
  const std::size_t length = rule.length;
  if (length == 0 || lines.size() <= rule.above) return;
  std::vector<std::size_t> last_use;
  const std::vector<Part> parts = cut(program, lines, length, last_use);
  const MidLayout mid = layout_mid(parts, slots, last_use);
  const std::string hash = text_hash(lines, array + " " + style.type + " " + std::to_string(length));
  const PartPrinter pp{program, slots, style, lines, array, indent, mid, "tfgen_" + hash + "_part"};
  // In C, two headers with the same body share its parts (the names are
  // file-scope); in C++ each namespace has its own.
  const std::string guard = "TFGEN_PARTS_" + hash;
  std::string text = style.c ? "#ifndef " + guard + "\n#define " + guard + "\n" : "";
  for (std::size_t c = 0; c < parts.size(); ++c) text += pp.function(parts[c], c, parts.size());
  if (style.c) text += "#endif /* " + guard + " */\n";
  b.parts = text;
  b.temps = pp.calls(parts.size());
  b.reads.clear();
  b.outs.clear();
}

}  // namespace tfgen

#include "sim/shard.hpp"

#include "sim/hash.hpp"
#include "sim/parse.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace tfgen::rt {

namespace fs = std::filesystem;
using nlohmann::json;

Shard parse_shard(const std::string& text) {
  const std::string why = "--shard: expected I/N with 1 <= I <= N (e.g. 2/4), got '" + text + "'";
  const auto slash = text.find('/');
  if (slash == std::string::npos) throw BadInput(why);
  auto whole = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) throw BadInput(why);
    return std::stoi(s);
  };
  Shard s;
  s.index = whole(text.substr(0, slash));
  s.count = whole(text.substr(slash + 1));
  s.given = true;
  if (s.index < 1 || s.index > s.count) throw BadInput(why);
  return s;
}

namespace {

// A value that names an existing file or directory, as its canonical path
// (./build and build, relative and absolute: one path); else as given.
std::string canonical_if_path(const std::string& v) {
  std::error_code ec;
  if (v.empty() || !fs::exists(v, ec)) return v;
  const fs::path c = fs::canonical(v, ec);
  return ec ? v : c.string();
}

bool is_option(const std::string& a) { return a.size() > 2 && a.rfind("--", 0) == 0; }

}  // namespace

std::vector<Setting> normalised_settings(const std::vector<std::string>& argv, int out_at) {
  std::vector<Setting> opts, args;
  for (std::size_t i = 1; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    const bool out_value = static_cast<int>(i) == out_at;
    if (out_value || (a == "--out" && static_cast<int>(i) + 1 == out_at)) continue;
    if (!is_option(a)) {
      args.push_back({"", canonical_if_path(a)});
    } else if (const auto eq = a.find('='); eq != std::string::npos) {
      opts.push_back({a.substr(0, eq), canonical_if_path(a.substr(eq + 1))});
    } else if (i + 1 < argv.size() && !is_option(argv[i + 1]) && static_cast<int>(i) + 1 != out_at) {
      opts.push_back({a, canonical_if_path(argv[++i])});
    } else {
      opts.push_back({a});
    }
  }
  // By name; a repeated option (--plant A --plant B) keeps its order, which numbers the items.
  std::stable_sort(opts.begin(), opts.end(), [](const Setting& x, const Setting& y) { return x[0] < y[0]; });
  args.insert(args.end(), opts.begin(), opts.end());
  return args;
}

SweepCommand sweep_command(const std::string& kind, int argc, char** argv) {
  SweepCommand c;
  c.kind = kind;
  c.version = "tfsim " TFGEN_VERSION;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (i > 0 && a == "--shard") {
      ++i;  // and its value
      continue;
    }
    if (i > 0 && a.rfind("--shard=", 0) == 0) continue;
    if (i > 0 && a.rfind("--out=", 0) == 0) c.out_at = static_cast<int>(c.argv.size());
    if (i > 1 && std::string(argv[i - 1]) == "--out") c.out_at = static_cast<int>(c.argv.size());
    c.argv.push_back(a);
  }
  c.settings = normalised_settings(c.argv, c.out_at);
  return c;
}

std::string SweepCommand::identity() const {
  Fnv1a h;
  h.field(version);
  h.field(kind);
  for (const Setting& s : settings) {
    h.field(std::to_string(s.size()));
    for (const std::string& v : s) h.field(v);
  }
  return h.hex();
}

std::vector<std::string> SweepCommand::with_out(const std::string& out) const {
  std::vector<std::string> v = argv;
  if (out_at >= 0) v[static_cast<std::size_t>(out_at)] = v[static_cast<std::size_t>(out_at)].rfind("--out=", 0) == 0 ? "--out=" + out : out;
  return v;
}

void write_shard(const std::string& out, const SweepCommand& cmd, const Shard& s, const json& items) {
  json j;
  j["sweep"] = cmd.kind;
  j["identity"] = cmd.identity();
  j["tfsim"] = cmd.version;
  j["argv"] = cmd.argv;
  j["out_at"] = cmd.out_at;
  j["settings"] = cmd.settings;
  j["shard"] = s.index;
  j["shards"] = s.count;
  j["items"] = items;
  fs::create_directories(out);
  const fs::path path = fs::path(out) / "shard.json";
  const fs::path tmp = fs::path(out) / fmt::format(".shard.json.{}", ::getpid());
  {
    std::ofstream f(tmp);
    f << j.dump(1) << "\n";
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

namespace {

// One shard file as read and checked.
struct ShardFile {
  std::string dir, path;
  SweepCommand cmd;
  std::string identity;
  int shard = 0, shards = 0;
  std::vector<std::pair<long long, json>> items;
};

[[noreturn]] void bad_key(const ShardFile& f, const std::string& key, const std::string& why) {
  throw BadInput(fmt::format("merge: {}: \"{}\" {} (not a shard file as --shard writes it)", f.path, key, why));
}

const json& member(const ShardFile& f, const json& j, const char* key, bool (json::*is)() const noexcept,
                   const char* what) {
  const auto it = j.find(key);
  if (it == j.end()) bad_key(f, key, "is missing");
  if (!((*it).*is)()) bad_key(f, key, std::string("is not ") + what);
  return *it;
}

int whole_in(const ShardFile& f, const json& j, const char* key, long long lo, long long hi) {
  const json& v = member(f, j, key, &json::is_number_integer, "a whole number");
  const long long x = v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi)
                          ? hi + 1 : v.get<long long>();
  if (x < lo || x > hi) bad_key(f, key, fmt::format("is not in {}..{}", lo, hi));
  return static_cast<int>(x);
}

std::vector<std::string> strings(const ShardFile& f, const json& a, const std::string& key) {
  std::vector<std::string> v;
  for (const json& s : a) {
    if (!s.is_string()) bad_key(f, key, "has an entry that is not a string");
    v.push_back(s.get<std::string>());
  }
  return v;
}

void read_command(ShardFile& f, const json& j) {
  const std::string kind = member(f, j, "sweep", &json::is_string, "a string").get<std::string>();
  if (kind != "sensitivity" && kind != "building" && kind != "basin")
    bad_key(f, "sweep", "is not one of sensitivity, building, basin");
  f.cmd.kind = kind;
  f.identity = member(f, j, "identity", &json::is_string, "a string").get<std::string>();
  f.cmd.version = member(f, j, "tfsim", &json::is_string, "a string").get<std::string>();
  f.cmd.argv = strings(f, member(f, j, "argv", &json::is_array, "a list"), "argv");
  if (f.cmd.argv.empty()) bad_key(f, "argv", "is empty");
  f.cmd.out_at = whole_in(f, j, "out_at", -1, static_cast<long long>(f.cmd.argv.size()) - 1);
  for (const json& s : member(f, j, "settings", &json::is_array, "a list")) {
    if (!s.is_array() || s.empty() || s.size() > 2) bad_key(f, "settings", "has an entry that is not [OPTION] or [OPTION, VALUE]");
    f.cmd.settings.push_back(strings(f, s, "settings"));
  }
  if (f.cmd.identity() != f.identity) bad_key(f, "identity", "does not match its settings (the file was edited)");
}

// What the sweep's merge reads of an item's result (the writers:
// sample_json in cli/state_cli.cpp, draw_json in cli/building_cli.cpp, a
// sensitivity run's {"exit_status", "run"} in cli/tfsim.cpp): the shape,
// so that an edited file is refused here, naming the key, and not met as
// a JSON type error after merge has begun writing.
bool numbers(const json& v, std::size_t n) {  // n numbers or nulls (n = 0: any count >= 1)
  if (!v.is_array() || (n ? v.size() != n : v.empty())) return false;
  return std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number() || x.is_null(); });
}

std::string bad_result(const std::string& kind, const json& r) {  // the key that is wrong, or ""
  if (kind == "basin") {
    if (!r.is_object()) return "";
    if (!r.contains("x0") || !numbers(r["x0"], 0) || !std::all_of(r["x0"].begin(), r["x0"].end(), [](const json& x) { return x.is_number(); }))
      return ".x0";
    if (!r.contains("outcome") || !r["outcome"].is_number_integer() || r["outcome"].get<long long>() < 0 ||
        r["outcome"].get<long long>() > 2)
      return ".outcome";
    if (!r.contains("stats") || !numbers(r["stats"], 7)) return ".stats";
    if (!r.contains("steps") || !r["steps"].is_number_integer()) return ".steps";
    return "-";
  }
  if (kind == "building") {
    if (!r.is_array()) return "";
    for (std::size_t i = 0; i < r.size(); ++i) {
      const json& e = r[i];
      const std::string at = fmt::format("[{}]", i);
      if (!e.is_object()) return at;
      if (!e.contains("coords") || (e["coords"] != "relative" && e["coords"] != "absolute")) return at + ".coords";
      if (!e.contains("gain") || !e["gain"].is_number()) return at + ".gain";
      if (!e.contains("ok") || !e["ok"].is_boolean()) return at + ".ok";
      for (const char* k : {"peak", "rms"})
        if (!e.contains(k) || !numbers(e[k], 14)) return at + "." + k;
    }
    return "-";
  }
  if (!r.is_object()) return "";
  if (!r.contains("exit_status") || !r["exit_status"].is_number_unsigned() || r["exit_status"].get<unsigned long long>() > 3)
    return ".exit_status";
  if (!r.contains("run") || !r["run"].is_object()) return ".run";
  return "-";
}

void read_items(ShardFile& f, const json& j, std::size_t& dim) {  // dim: the basin samples' x0 size, 0 before the first
  const json& items = member(f, j, "items", &json::is_array, "a list");
  std::set<long long> seen;
  for (std::size_t n = 0; n < items.size(); ++n) {
    const std::string key = fmt::format("items[{}]", n);
    const json& it = items[n];
    if (!it.is_object() || !it.contains("result")) bad_key(f, key, "is not {\"index\": K, \"result\": ...}");
    const auto k = it.find("index");
    if (k == it.end() || !k->is_number_unsigned() || k->get<unsigned long long>() > (1ull << 62))
      bad_key(f, key + ".index", "is not a whole number >= 0");
    const long long index = k->get<long long>();
    if (index % f.shards != f.shard - 1) bad_key(f, key + ".index", fmt::format("{} is not an item of shard {}/{}", index, f.shard, f.shards));
    if (!seen.insert(index).second) bad_key(f, key + ".index", fmt::format("{} comes twice", index));
    if (const std::string r = bad_result(f.cmd.kind, it["result"]); r != "-")
      bad_key(f, key + ".result" + r, fmt::format("is not what a {} sweep writes", f.cmd.kind));
    if (f.cmd.kind == "basin") {
      const std::size_t d = it["result"]["x0"].size();
      if (dim && d != dim) bad_key(f, key + ".result.x0", fmt::format("has {} values, the other samples {}", d, dim));
      dim = d;
    }
    f.items.emplace_back(index, it["result"]);
  }
}

ShardFile read_shard(const std::string& dir, std::size_t& dim) {
  ShardFile f;
  f.dir = dir;
  f.path = (fs::path(dir) / "shard.json").string();
  std::ifstream is(f.path);
  std::error_code ec;
  if (!is || fs::is_directory(f.path, ec))
    throw BadInput(fmt::format("merge: {} has no shard.json (not the --out of a --shard run, or it has not finished)", dir));
  json j;
  try {
    j = json::parse(is);
  } catch (const json::parse_error& e) {
    throw BadInput(fmt::format("merge: {} is not a shard file: not valid JSON (at byte {})", f.path, e.byte));
  } catch (const json::exception&) {  // out_of_range 406: a number beyond double's range (1e400)
    throw BadInput(fmt::format("merge: {} is not a shard file: a number out of a double's range", f.path));
  }
  if (!j.is_object()) throw BadInput(fmt::format("merge: {} is not a shard file: not a JSON object", f.path));
  read_command(f, j);
  f.shards = whole_in(f, j, "shards", 1, 1000000000);
  f.shard = whole_in(f, j, "shard", 1, f.shards);
  read_items(f, j, dim);
  return f;
}

std::string shown(const std::vector<const Setting*>& v) {
  if (v.empty()) return "not given";
  std::vector<std::string> s;
  for (const Setting* x : v) s.push_back(x->size() > 1 ? "'" + (*x)[1] + "'" : "given");
  return fmt::format("{}", fmt::join(s, ", "));
}

// Why the sweep of a shard (a) differs from the one of B (b): the first field that differs.
std::string difference(const SweepCommand& a, const SweepCommand& b, const std::string& B) {
  if (a.version != b.version) return fmt::format("written by {} there, by {} in {}", a.version, b.version, B);
  if (a.kind != b.kind) return fmt::format("a {} sweep there, a {} sweep in {}", a.kind, b.kind, B);
  std::set<std::string> names;
  std::map<std::string, std::vector<const Setting*>> av, bv;
  for (const Setting& s : a.settings) names.insert(s[0]), av[s[0]].push_back(&s);
  for (const Setting& s : b.settings) names.insert(s[0]), bv[s[0]].push_back(&s);
  for (const std::string& n : names) {
    const auto& x = av[n];
    const auto& y = bv[n];
    const bool same = x.size() == y.size() && std::equal(x.begin(), x.end(), y.begin(), [](auto* p, auto* q) { return *p == *q; });
    if (!same) return fmt::format("{} {} there, {} in {}", n.empty() ? "arguments" : n, shown(x), shown(y), B);
  }
  return "another identity";
}

}  // namespace

ShardSet load_shards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw BadInput("merge: give the shard directories (the --out of every --shard run)");
  ShardSet set;
  std::string identity, first;
  std::map<int, std::string> seen;  // shard number → its directory
  std::size_t dim = 0;
  for (const std::string& dir : dirs) {
    ShardFile f = read_shard(dir, dim);
    const int i = f.shard, n = f.shards;
    if (identity.empty()) {
      identity = f.identity, first = dir, set.count = n, set.cmd = f.cmd;
    } else if (f.identity != identity) {
      throw BadInput(fmt::format("merge: {} is a shard of another sweep than {}: {}", dir, first,
                                 difference(f.cmd, set.cmd, first)));
    } else if (n != set.count) {
      throw BadInput(fmt::format("merge: {} is shard {}/{}, but {} is of {} shards", dir, i, n, first, set.count));
    }
    if (const auto at = seen.find(i); at != seen.end())
      throw BadInput(fmt::format("merge: shard {}/{} given twice ({} and {})", i, n, at->second, dir));
    seen[i] = dir;
    for (auto& [k, result] : f.items) set.items[k] = {std::move(result), dir};
  }
  std::vector<std::string> missing;
  for (int i = 1; i <= set.count && missing.size() < 8; ++i)
    if (!seen.count(i)) missing.push_back(fmt::format("{}/{}", i, set.count));
  if (!missing.empty())
    throw BadInput(fmt::format("merge: shard{} {}{} missing (every one of the {} shards is needed once)",
                               missing.size() > 1 ? "s" : "", fmt::join(missing, ", "),
                               set.count - static_cast<int>(seen.size()) > static_cast<int>(missing.size()) ? ", ..." : "",
                               set.count));
  return set;
}

const MergedItem& ShardSet::at(long long item) const {
  const auto it = items.find(item);
  if (it == items.end()) throw BadInput(fmt::format("merge: no shard has item {} of the sweep", item));
  return it->second;
}

json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double num_or_nan(const json& v) { return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>(); }

}  // namespace tfgen::rt

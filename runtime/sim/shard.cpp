#include "sim/shard.hpp"

#include "sim/hash.hpp"
#include "sim/parse.hpp"

#include <fmt/format.h>

#include <unistd.h>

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

SweepCommand sweep_command(const std::string& kind, int argc, char** argv) {
  SweepCommand c;
  c.kind = kind;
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
  return c;
}

std::string SweepCommand::identity() const {
  Fnv1a h;
  h.field("tfsim " TFGEN_VERSION);
  h.field(kind);
  for (std::size_t i = 1; i < argv.size(); ++i)
    if (static_cast<int>(i) != out_at) h.field(argv[i]);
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
  j["tfsim"] = "tfsim " TFGEN_VERSION;
  j["argv"] = cmd.argv;
  j["out_at"] = cmd.out_at;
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

json read_shard(const std::string& dir) {
  const fs::path path = fs::path(dir) / "shard.json";
  std::ifstream f(path);
  if (!f) throw BadInput(fmt::format("merge: {} has no shard.json (not the --out of a --shard run, or it has not finished)", dir));
  try {
    json j = json::parse(f);
    for (const char* k : {"sweep", "identity", "argv", "out_at", "shard", "shards", "items"})
      if (!j.contains(k)) throw std::runtime_error(std::string("no \"") + k + "\"");
    return j;
  } catch (const std::exception& e) {
    throw BadInput(fmt::format("merge: {} is not a shard file: {}", path.string(), e.what()));
  }
}

}  // namespace

ShardSet load_shards(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw BadInput("merge: give the shard directories (the --out of every --shard run)");
  ShardSet set;
  std::string identity, first;
  std::map<int, std::string> seen;  // shard number → its directory
  for (const std::string& dir : dirs) {
    const json j = read_shard(dir);
    const int i = j["shard"].get<int>(), n = j["shards"].get<int>();
    if (identity.empty()) {
      identity = j["identity"], first = dir, set.count = n;
      set.cmd.kind = j["sweep"], set.cmd.argv = j["argv"].get<std::vector<std::string>>(), set.cmd.out_at = j["out_at"];
    } else if (j["identity"] != identity) {
      throw BadInput(fmt::format("merge: {} is a shard of another sweep than {} (sweep {} vs {}: another command, "
                                 "options or tfsim version)",
                                 dir, first, j["identity"].get<std::string>(), identity));
    } else if (n != set.count) {
      throw BadInput(fmt::format("merge: {} is shard {}/{}, but {} is of {} shards", dir, i, n, first, set.count));
    }
    if (const auto at = seen.find(i); at != seen.end())
      throw BadInput(fmt::format("merge: shard {}/{} given twice ({} and {})", i, n, at->second, dir));
    seen[i] = dir;
    for (const json& it : j["items"]) set.items[it["index"].get<long long>()] = {it["result"], dir};
  }
  std::vector<std::string> missing;
  for (int i = 1; i <= set.count; ++i)
    if (!seen.count(i)) missing.push_back(fmt::format("{}/{}", i, set.count));
  if (!missing.empty())
    throw BadInput(fmt::format("merge: shard{} {} missing (every one of the {} shards is needed once)",
                               missing.size() > 1 ? "s" : "", fmt::join(missing, ", "), set.count));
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

// Sharded sweeps (issue 16 part 2, docs/scale-out.md). A sweep is a list of
// items 0, 1, ..., K-1 whose results depend on (the command, the item's
// index) only; `--shard I/N` runs the items k with k mod N = I - 1 and
// writes them to OUT/shard.json; `tfsim merge` checks that N shards of one
// sweep are all there once, and hands their items back to the command that
// writes the report. The sweep's identity is a hash of the tfsim version,
// the kind of sweep and its settings: the command line without --shard and
// --out, normalised (options sorted by name, repeated ones in their order;
// paths that exist made canonical), so that the same sweep typed in
// another order or with ./build for build is the same sweep.
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace tfgen::rt {

struct Shard {
  int index = 1, count = 1;  // I/N
  bool given = false;        // --shard was on the command line
  bool owns(long long item) const { return item % count == index - 1; }
};

// "I/N" with 1 <= I <= N; else BadInput "--shard: ...".
Shard parse_shard(const std::string& text);

// The command line of a sweep: argv without --shard (argv[0] kept), and
// where the value of --out is, so that merge can put its own there.
// One setting of a sweep: an option and its value ({"--tol", "2e-3"}), a
// flag ({"--quiet"}) or an argument ({"", "FILE"}).
using Setting = std::vector<std::string>;

struct SweepCommand {
  std::string kind;  // "sensitivity", "building", "basin"
  std::vector<std::string> argv;
  int out_at = -1;   // argv[out_at] is the --out value ("--out=DIR": the whole token)
  std::vector<Setting> settings;  // normalised (sweep_command), what the identity hashes
  std::string version;            // "tfsim X.Y.Z" that ran it
  std::string identity() const;
  std::vector<std::string> with_out(const std::string& out) const;
};
SweepCommand sweep_command(const std::string& kind, int argc, char** argv);

// The settings of argv (without argv[0], --shard and --out), normalised.
std::vector<Setting> normalised_settings(const std::vector<std::string>& argv, int out_at);

// OUT/shard.json: {"sweep": kind, "identity", "tfsim", "argv", "out_at",
// "settings", "shard": I, "shards": N, "items": [{"index": k, "result":
// ...}, ...]}, written to a temporary name and renamed.
void write_shard(const std::string& out, const SweepCommand& cmd, const Shard& s, const nlohmann::json& items);

// What merge read: the command of the sweep, and every item's result with
// the shard directory that holds its files.
struct MergedItem {
  nlohmann::json result;
  std::string dir;
};
struct ShardSet {
  SweepCommand cmd;
  int count = 0;
  std::map<long long, MergedItem> items;
  // The item's result; BadInput naming the item when no shard has it.
  const MergedItem& at(long long item) const;
};
// Reads DIR/shard.json of every directory; BadInput (one line) when one is
// missing, unreadable or not a shard file (naming the file and the key),
// belongs to another sweep (naming the setting that differs) or another N,
// a shard number comes twice, or one of 1..N is not there.
ShardSet load_shards(const std::vector<std::string>& dirs);

// How a sweep's command runs: all items (no --shard), one shard's items,
// or none, the items coming from the shards (tfsim merge).
struct SweepPlan {
  Shard shard;
  const ShardSet* merged = nullptr;
  bool runs(long long item) const { return !merged && (!shard.given || shard.owns(item)); }
};

// A double in a shard's JSON: null for NaN and the infinities (JSON has
// none), read back as NaN.
nlohmann::json num_or_null(double v);
double num_or_nan(const nlohmann::json& v);

}  // namespace tfgen::rt

// Shard files (OUT/shard.json of `--shard I/N`, docs/scale-out.md) as
// `tfsim merge` reads them: load_shards on one directory holding the bytes.
#include "fuzz_support.hpp"

#include "sim/parse.hpp"
#include "sim/shard.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tfgen_fuzz::input_file(data, size, "s1/shard.json");
  const std::string dir = path.substr(0, path.size() - std::string("/shard.json").size());
  TFGEN_FUZZ_RUN(tfgen::rt::BadInput, {
    const tfgen::rt::ShardSet set = tfgen::rt::load_shards({dir});
    (void)set.cmd.with_out("out");
    for (const auto& [k, item] : set.items) (void)set.at(k);
  });
  return 0;
}

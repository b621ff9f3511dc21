// The command line of the building sweep (thesis Section 4.5),
// docs/building.md:
//   tfbuild [--record FILE.AT2] [--coords relative|absolute|both]
//           [--gains 5,10,...] --out DIR [--monte-carlo N --seed S] [--n-exp n] ...
// argv[0] names the program in messages (tfbuild; "building" reads as
// "tfsim building", for tfsim's subcommand). Exit status: 0 ok, 1 a run
// diverged or a tool failed, 2 bad input.
#pragma once

#include "sim/shard.hpp"

namespace tfgen::rt {

// merged: `tfsim merge` of --monte-carlo shards (docs/scale-out.md).
int building_main(int argc, char** argv, const ShardSet* merged = nullptr);

}  // namespace tfgen::rt

// `tfsim state FILE --controller HDR ...`: the closed loops of thesis Part II
// (docs/convex.md, issue 13). Exit status: 0 the study ran (whatever its
// runs did: divergence is a result here), 1 a tool failed or, with --roa, a
// trajectory that starts inside the certified set did not converge, 2 bad input.
#pragma once

#include "sim/shard.hpp"

namespace tfgen::rt {

// merged: `tfsim merge` of --basin shards (docs/scale-out.md): the samples
// come from the shards, everything else is this command's.
int state_main(int argc, char** argv, const ShardSet* merged = nullptr);

}  // namespace tfgen::rt

// `tfsim state FILE --controller HDR ...`: the closed loops of thesis Part II
// (docs/convex.md, issue 13). Exit status: 0 the study ran (whatever its
// runs did: divergence is a result here), 1 a tool failed, 2 bad input.
#pragma once

namespace tfgen::rt {

int state_main(int argc, char** argv);

}  // namespace tfgen::rt

// `tfsim strict FILE --controller NAME.hpp ...`: the strict-feedback closed
// loop of issue 15 (docs/strict-feedback.md, "Closed loop (tfsim strict)").
#pragma once

namespace tfgen::rt {

// argv[0] is "strict". Exit status: 0 a completed run, 1 a run that diverged
// or hit a limit (its outputs kept), 2 bad input (one line, nothing written).
int strict_main(int argc, char** argv);

}  // namespace tfgen::rt

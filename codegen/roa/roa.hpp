// tfgen roa: certified regions of attraction (spec region-of-attraction.md).
#pragma once

namespace tfgen::roa {

// argv[1] == "roa"; the exit code of the verdict model (emit/verdict.hpp).
int main(int argc, char** argv);

}  // namespace tfgen::roa

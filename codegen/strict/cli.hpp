// tfgen strict FILE [--out DIR] [--name NAME] [--lang c] [--scalar float]
//                   [--step rk4|euler] [--jacobian] [--plant] [--stats]
#pragma once

namespace tfgen::strict {

// argv[1] is "strict". Exit status: 0, or 2 with one line on stderr and
// nothing written for bad input.
int main(int argc, char** argv);

}  // namespace tfgen::strict

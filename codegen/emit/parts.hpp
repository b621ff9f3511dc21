// Bounded function sizes. A compiler's time and memory grow faster than
// linearly with the length of one function (g++ 12 spends minutes and
// gigabytes on a Jacobian of 7000 assignments, docs/benchmarks.md), so a
// body of more than kSplitAbove assignments is printed as helper functions,
// the parts, of at most kPartLines assignments each, which the function
// calls in order. A value one part computes and a later part reads passes
// through `mid`, a fixed-size array on the caller's stack (a slot is reused
// once its last reader has run). The code stays straight-line: no heap, no
// loops, no state, only <cmath>.
#pragma once

#include "emit/lower.hpp"
#include "emit/printer.hpp"
#include "emit/slots.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace tfgen {

// A body of more than kSplitAbove assignments is cut into parts of
// kPartLines. 100-250 compile in about the same time with clang++ and g++;
// a body of up to about a thousand compiles in seconds as one function and
// runs faster as one (no values through mid; docs/benchmarks.md).
// $TFGEN_PART_LINES=N (for tests and benchmarks, bench/compile.sh) cuts
// every body of more than N into parts of N; 0 prints one function.
constexpr std::size_t kPartLines = 200;
constexpr std::size_t kSplitAbove = 1000;
struct PartRule {
  std::size_t above, length;  // length 0: never cut
};
PartRule part_rule();

// One printed assignment of a body: `indent const T tK = ...;` (node is
// program.temps[K], temp is K) or `indent lhs = ...;` (node is an output, temp
// is kNoTemp).
struct BodyLine {
  static constexpr std::size_t kNoTemp = static_cast<std::size_t>(-1);
  std::string text;
  NodeId node;
  std::size_t temp = kNoTemp;
};

// When `lines` has more than part_rule().above assignments: b.parts receives the
// part functions (to print before the function), b.temps the calls, and
// b.reads, b.outs become empty (each part reads the slots it uses). `array`
// is the function's output parameter ("out", "jac"). Otherwise b is unchanged.
void split_into_parts(const Program& program, const Slots& slots, const ScalarStyle& style,
                      const std::vector<BodyLine>& lines, const std::string& array, const std::string& indent,
                      PrintedBody& b);

}  // namespace tfgen

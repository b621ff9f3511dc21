// The size a run will write, estimated before it runs, and the limit on it
// (--max-output): a run whose estimate is above the limit is refused as bad
// input, with the estimate, before anything is written. Every runtime that
// writes rows per sample (tfsim, its reports, tfsim building, tfsim state,
// tfsim strict) estimates through here (docs/runtime.md, Limits).
#pragma once

#include "sim/parse.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace tfgen::rt {

// A number in a CSV row: the shortest round-trip form of a double is at most
// 24 characters ("-1.2345678901234567e-100"), and its separator.
constexpr double kBytesPerField = 25;
// The default of --max-output: 2 GB.
constexpr double kDefaultMaxOutput = 2e9;

// The rows of a sampled file: t = 0, sample, 2 sample, ..., t_end (and the
// partial last one), in double so that an absurd ratio cannot overflow.
inline double sample_rows(double t_end, double sample) { return std::floor(t_end / sample + 1e-9) + 2; }

// The bytes of `rows` rows of `columns` numbers.
inline double csv_bytes(double rows, double columns) { return rows * columns * kBytesPerField; }

// "58.1 GB", "312 kB".
inline std::string human_bytes(double b) {
  if (b >= 1e9) return fmt::format("{:.3g} GB", b / 1e9);
  if (b >= 1e6) return fmt::format("{:.3g} MB", b / 1e6);
  if (b >= 1e3) return fmt::format("{:.3g} kB", b / 1e3);
  return fmt::format("{:.0f} B", b);
}

// Parses --max-output: bytes, with an optional k, M, G or T suffix (powers of
// 1000), e.g. 2G; 0: no limit. BadInput naming the option otherwise.
inline double parse_output_limit(const std::string& text, const std::string& option = "--max-output") {
  double scale = 1;
  std::string num = text;
  if (!num.empty()) {
    const char s = num.back();
    const double m = s == 'k' || s == 'K' ? 1e3 : s == 'M' ? 1e6 : s == 'G' ? 1e9 : s == 'T' ? 1e12 : 0;
    if (m > 0) scale = m, num.pop_back();
  }
  const double v = parse_number(num, option) * scale;
  if (!(v >= 0)) throw BadInput(fmt::format("{} must be >= 0 (bytes, e.g. 2G; 0: no limit)", option));
  return v;
}

// Refuses (BadInput) a run whose estimated output, `bytes` of `what`, is
// above `limit` (0: no limit). `advice` says what makes it smaller.
inline void check_output_size(double bytes, double limit, const std::string& what,
                              const std::string& advice = "a larger --sample or a shorter --t-end") {
  if (limit <= 0 || bytes <= limit) return;
  throw BadInput(fmt::format("the run would write about {} ({}), above --max-output {}: give {}, or a larger "
                             "--max-output",
                             human_bytes(bytes), what, human_bytes(limit), advice));
}

}  // namespace tfgen::rt

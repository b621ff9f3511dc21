// The files of `tfgen strict`: NAME.hpp (C: NAME.h) with eval (and, with
// --jacobian, jacobian), NAME.json (the manifest of the contract), and with
// --step NAME_step.hpp (C: NAME_step.h), from templates/strict*.in.
#pragma once

#include "emit/unit.hpp"
#include "strict/design.hpp"
#include "strict/problem.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tfgen::strict {

enum class StepMethod { Euler, RK4 };

struct Options {
  Variant variant;                  // --lang, --scalar
  std::optional<StepMethod> step;   // --step
  bool jacobian = false;            // --jacobian
  std::string command;              // the command line, canonical, for the header
};

struct Generated {
  std::vector<std::pair<std::string, std::string>> files;  // (file name, bytes), deterministic
  OpCount ops;                      // of eval
  std::size_t temps = 0, dag_nodes = 0, header_bytes = 0;
};

Generated generate(const Problem& pr, const Options& options);

// The header comment's plant lines "x1' = x2 + (x1^2) theta1", from the text
// of the file (GiNaC's printing order varies between processes).
std::vector<std::string> plant_lines(const Problem& pr);

}  // namespace tfgen::strict

// The whole pipeline: spec → design → flat assignment list → printer →
// templates. Produces file contents; writing them is separate.
#pragma once

#include "design.hpp"
#include "printer.hpp"
#include "spec.hpp"

#include <string>

namespace tfgen {

struct Generated {
  std::string header_file, manifest_file;  // file names
  std::string header, manifest;            // contents
  std::size_t dag_nodes = 0;               // nodes in the whole DAG
  std::size_t reachable_nodes = 0;         // nodes the outputs use
  std::size_t temps = 0;
  OpCount ops;
};

// The canonical command line that regenerates these files.
std::string canonical_command(const Spec& spec);

Generated generate(const Spec& spec);
Generated generate(const Design& design);

// Operations emitted for u, θ̂̇ and ρ̂̇ alone (no filters, no z), for the
// benchmark: derives and lowers again with only those outputs.
OpCount control_op_count(const Spec& spec);

// Writes each file to a temporary name in `dir`, then renames, so that no
// half-written file is ever left behind. Throws std::runtime_error.
void write_atomically(const std::string& dir, const Generated& g);

}  // namespace tfgen

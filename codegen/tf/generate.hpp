// The tuning-functions pipeline: spec → design → the emission core (lowering,
// printer) → the controller, step and manifest templates. Produces file
// contents; writing them is separate.
#pragma once

#include "emit/unit.hpp"
#include "tf/design.hpp"
#include "tf/sampling_from.hpp"
#include "tf/spec.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tfgen {

// Output variants (docs/embedded.md): the core's Variant (lang, scalar) and
// the step file. The default, C++ in double without a step file, is the
// contract of spec section 7.
enum class StepMethod { None, Euler, RK4 };

// How jacobian() computes its entries: the emitted derivative code, or
// forward-mode differentiation of eval at run time (templates/forward.hpp.in,
// C++ in double), or Auto: forward when eval has more than
// kForwardAboveTemps temporaries, where the emitted Jacobian costs more to
// compile than it saves (docs/benchmarks.md). $TFGEN_FORWARD_ABOVE=N (for
// tests and benchmarks, bench/compile.sh) moves that bound to N.
enum class JacobianMode { Emitted, Forward, Auto };
constexpr std::size_t kForwardAboveTemps = 500;
std::size_t forward_above_temps();

struct OutputOptions : Variant {
  // Not None: also write NAME_step.hpp (C: NAME_step.h) with the State,
  // init, step_euler, step_rk4 and step (= the method given).
  StepMethod step = StepMethod::None;
  // Also jacobian(in, par, jac) in the header and "jacobian" in the manifest.
  bool jacobian = false;
  JacobianMode jacobian_mode = JacobianMode::Emitted;
  // The sampling limits of a tfsim run for the step file's banner
  // (--sampling-from; tf/sampling_from.hpp), or none.
  std::optional<SamplingLimits> sampling;
  // --lang mex: lang is C (NAME.h) and the core's MEX gateway is written
  // beside it (NAME_mex.c, NAME_slots.m; emit/mex.hpp, docs/matlab.md).
  bool mex = false;
};

struct Generated {
  std::string header_file, manifest_file;  // file names
  std::string header, manifest;            // contents
  std::string step_file, step;             // empty unless OutputOptions::step
  std::vector<std::pair<std::string, std::string>> mex;  // (file, text): NAME_mex.c, NAME_slots.m with --lang mex
  std::size_t dag_nodes = 0;               // nodes in the whole DAG
  std::size_t reachable_nodes = 0;         // nodes the outputs use
  std::size_t temps = 0;
  OpCount ops;
  OpCount jacobian_ops;                    // zero unless OutputOptions::jacobian (by forward mode: eval's on duals)
  bool forward_jacobian = false;           // jacobian() by forward mode
  std::size_t jacobian_nonzeros = 0;
};

// The canonical command line that regenerates these files. The output
// options appear only when they differ from the default; --step only with
// `with_step` (the controller header does not depend on it), --jacobian only
// without (the step file does not depend on it).
std::string canonical_command(const Spec& spec);
std::string canonical_command(const Spec& spec, const OutputOptions& opt, bool with_step);

Generated generate(const Spec& spec, const OutputOptions& opt = {});
Generated generate(const Design& design, const OutputOptions& opt = {});

// Operations emitted for u, θ̂̇ and ρ̂̇ alone (no filters, no z), for the
// benchmark: derives and lowers again with only those outputs.
OpCount control_op_count(const Spec& spec);

// Writes the files of `g` with the core's write_atomically (emit/write.hpp):
// no half-written file is ever left behind. Throws std::runtime_error.
void write_atomically(const std::string& dir, const Generated& g);

}  // namespace tfgen

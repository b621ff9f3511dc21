// Emission of a synthesised controller u(x) (spec section 6) through the
// generator's DAG, lowering, printer and templates. The only file of
// codegen/convex that touches the emission core.
#pragma once

#include "emit/unit.hpp"

#include <ginac/ginac.h>
#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace tfgen::convex {

struct ControllerCode {
  std::string name, kind;                   // kind: "lmi" or "density"
  std::vector<GiNaC::symbol> states, params;
  std::vector<std::string> state_names, param_names, input_names;
  std::vector<GiNaC::ex> u;                 // one per input, exact rational coefficients
  std::string command, certified;           // for the header's comment
  nlohmann::ordered_json manifest;          // everything but name, generator, kind
  Variant variant;                          // --lang, --scalar
  bool jacobian = false;                    // --jacobian: also jacobian(in, par, jac) = du/dx
  bool mex = false;                         // --lang mex (variant C, double): also NAME_mex.c, NAME_slots.m
};

struct EmittedFiles {
  std::vector<std::pair<std::string, std::string>> files;  // (file name, bytes)
};

// NAME.hpp (C: NAME.h) and NAME.json; deterministic bytes. With
// `jacobian`, the header has jacobian() and the manifest its "jacobian";
// with `mex`, the core's MEX gateway follows (emit/mex.hpp).
EmittedFiles emit_controller(const ControllerCode& c);

// Writes every file or none (temporary files renamed at the end).
void write_files(const std::string& dir, const EmittedFiles& f);

}  // namespace tfgen::convex

// One rule for names (docs/generator.md, "Names"): every name a problem file
// or a command line gives -- the controller's, and the states, inputs,
// parameters and theta of a problem file -- in every front end and variant.
//
// A name is refused when the generated code would not compile, or would
// compile to something else, with it: not a C identifier; reserved (C11
// 7.1.3, C++20 [lex.name]: a double underscore anywhere, an underscore and a
// capital letter, and at file scope any leading underscore); a C99/C11 or
// C++20 keyword or alternative token (and, not, ...); std; a name <cmath> /
// <math.h> declares or defines (the generated code calls sin, exp, sqrt, ...
// and includes the header); main and the compiler's predefined linux, unix.
// A variable (a state, input, parameter or theta) is also a GiNaC symbol, so
// not a name the expression parser reads as a function or constant (Pi, I,
// ...), and not an identifier of the generated function (in, par, out, jac,
// eval; where it becomes a local, the temporaries t0, t1, ...). With
// --lang mex the controller's name is a MATLAB/Octave function: not a
// keyword (end, function, ...) and not a builtin a call would shadow (disp,
// size, zeros, i, pi, ...), and at most 63 characters.
#pragma once

#include <string>

namespace tfgen {

enum class NameRole {
  Controller,  // the namespace (C++), the prefix NAME_ (C), the file names, with --lang mex the function
  Symbol,      // a state or theta read only through slots (tfgen strict: x[1], theta_hat[1])
  Local,       // a state, input or parameter that is also a local of eval (tfgen lmi|sos|analyze)
};

// Why `name` cannot be used in this role ("is a C/C++ keyword ..."), or ""
// when it can. `mex`: the controller is also a MATLAB/Octave function.
std::string name_refusal(const std::string& name, NameRole role, bool mex = false);

// Throws InputError "KEY: 'NAME' WHY" (for an option, "--name 'NAME' WHY")
// unless name_refusal is empty.
void check_name(const std::string& key, const std::string& name, NameRole role, bool mex = false);

}  // namespace tfgen

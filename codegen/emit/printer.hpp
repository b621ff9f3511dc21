// Prints a Program as straight-line C or C++ (one assignment per temporary).
#pragma once

#include "emit/lower.hpp"
#include "emit/slots.hpp"

#include <string>
#include <vector>

namespace tfgen {

struct ScalarStyle {
  std::string type = "double";
  std::string literal_suffix;       // "f" for float
  std::string pow = "std::pow";     // "pow", "powf", "std::pow"
  std::string math_prefix = "std::";  // the other library functions: std::sin, sin, sinf
  std::string math_suffix;
  bool c = false;  // C99 (static inline functions), else C++ (inline, noexcept)
  // The forward-mode body (emit/unit.hpp, forward_style): `type` is the dual
  // type of in, mid and out; par keeps par_type and every local is
  // local_type ("auto": a double where only parameters enter, a dual where an
  // input does). Empty: `type`.
  std::string par_type, local_type;
  static ScalarStyle cpp_double() { return {}; }
  static ScalarStyle cpp_float() { return {"float", "f", "std::pow", "std::", "", false, "", ""}; }
  static ScalarStyle c_double() { return {"double", "", "pow", "", "", true, "", ""}; }
  static ScalarStyle c_float() { return {"float", "f", "powf", "", "f", true, "", ""}; }
  const std::string& par_t() const { return par_type.empty() ? type : par_type; }
  const std::string& local_t() const { return local_type.empty() ? type : local_type; }

  // The library function of f: "std::sin", "sin" or "sinf"; Fn::Pow is `pow`.
  std::string call(Fn f) const { return f == Fn::Pow ? pow : math_prefix + fn_name(f) + math_suffix; }
};

// pows: integer powers printed as pow calls; funcs: function calls (Func nodes).
struct OpCount {
  long adds = 0, muls = 0, divs = 0, pows = 0, funcs = 0;
  long total() const { return adds + muls + divs + pows + funcs; }
};

struct PrintedBody {
  std::string parts;  // a long body's part functions, printed before the function (emit/parts.hpp); else empty
  std::string reads;  // local copies of the used slots
  std::string temps;  // const T t<i> = ...; (a long body: the calls of its parts)
  std::string outs;   // out[i] = ...;
  OpCount ops;
  std::size_t temp_count = 0;
};

// Local variable name of a slot: "eta[2]" → "eta_2", "gamma" → "gamma_rho".
std::string local_name(const std::string& slot);

// A rational printed as a literal that round-trips through the scalar type.
std::string literal(const Rational& r, const ScalarStyle& style);

// One assignment per output of the program: `lhs = ...;  // comment`.
struct Target {
  std::string lhs, comment;
};

// The body of eval: the outputs assigned to out[0], out[1], ... (comments:
// the slot names). A body of more than kSplitAbove assignments is cut into
// part functions (emit/parts.hpp).
PrintedBody print_body(const Program& program, const Slots& slots, const ScalarStyle& style,
                       const std::string& indent = "  ");
// The same with the targets given, one per program output.
PrintedBody print_body(const Program& program, const Slots& slots, const ScalarStyle& style,
                       const std::vector<Target>& targets, const std::string& indent = "  ");

}  // namespace tfgen

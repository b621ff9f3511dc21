// Reading one expression of a problem file (convex and strict): decimals
// read exactly ("0.5" is 1/2, "1e-3" is 1/1000), and every failure one line
// naming the key, in our words, not GiNaC's.
#pragma once

#include <ginac/ginac.h>

#include <string>

namespace tfgen {

// "9.81*x1" -> "(981/100)*x1"; identifiers are left alone. InputError
// naming `key` for a malformed number.
std::string exact_decimals(const std::string& text, const std::string& key);

// The expression `text` over the symbols of `table`; InputError
// "KEY: ..." for an undeclared symbol (`declared` says which symbols there
// are, e.g. "the states and theta"; "" when the caller's table varies), a
// division by zero, or text that is not an expression.
//
// Every expression is bounded before GiNaC computes anything
// (expression_size.cpp): at most degree 200 and 10000 terms when expanded
// (a function call counted as one variable), numbers of at most 65536 bits,
// parentheses and signs at most 200 deep, exponents numbers, and only the
// elementary functions (sin, cos, tan, exp, log, sinh, cosh, tanh, their
// inverses, abs, step, csgn; sqrt is a power); InputError "KEY: ..." past them.
GiNaC::ex read_expression(const std::string& text, const GiNaC::symtab& table, const std::string& key,
                          const std::string& declared);

// The bound above for `text` (`exact`: exact_decimals(text)); false when
// the text is not an expression (read_expression reports why).
bool check_expression_size(const std::string& text, const std::string& exact, const GiNaC::symtab& table,
                           const std::string& key);

}  // namespace tfgen

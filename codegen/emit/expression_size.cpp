// The bound on the work of reading one expression (emit/expression.hpp):
// GiNaC evaluates as it reads (7^(10^9) is computed exactly, factorial(10^7)
// too) and expands later ((x1 + x2 + 1)^(10^5)), so the expression is
// first read with every number replaced by a placeholder symbol, where
// nothing is computed, and that skeleton is measured with the numbers'
// sizes: the degree and the number of terms of its expansion, and the
// length of its numbers. Only then is it read for real.
#include "emit/expression.hpp"

#include "emit/numbers.hpp"

#include <cln/integer.h>
#include <cln/rational.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

namespace tfgen {
namespace {

using GiNaC::ex;

constexpr int kMaxDegree = 200, kMaxTerms = 10000, kMaxBits = 65536, kMaxNesting = 200;

// What may be computed on the way: the measure of an expression (every
// function call counted as one variable) and of its numbers.
struct Size {
  double degree = 0;  // total degree of the expansion
  double terms = 1;   // an upper bound on its terms
  double bits = 0;    // an upper bound on the bits of a coefficient (numerator and denominator)
  bool constant = true;
};

// The functions whose value at a number GiNaC computes cheaply (or not at all).
const std::set<std::string>& elementary() {
  static const std::set<std::string> f = {"sin",  "cos",  "tan",   "exp",   "log",   "sinh", "cosh", "tanh", "asin",
                                          "acos", "atan", "asinh", "acosh", "atanh", "abs",  "step", "csgn"};
  return f;
}

double bits_of(const GiNaC::numeric& v) {
  const GiNaC::numeric r = v.real(), i = v.imag();
  double b = 0;
  for (const GiNaC::numeric& part : {r, i})
    if (part.is_rational())
      b += static_cast<double>(cln::integer_length(cln::numerator(cln::the<cln::cl_RA>(part.to_cl_N()))) +
                               cln::integer_length(cln::denominator(cln::the<cln::cl_RA>(part.to_cl_N()))));
  return b;
}

// C(k + t - 1, t - 1): the monomials of degree k in t atoms, an upper bound
// on the terms of (a_1 + ... + a_t)^k.
double multinomial(double t, double k) {
  if (t <= 1 || k <= 0) return 1;
  return std::exp(std::lgamma(k + t) - std::lgamma(k + 1) - std::lgamma(t));
}

class Sizer {
 public:
  Sizer(const GiNaC::exmap& numbers, const std::string& key, const std::string& text)
      : numbers_(numbers), key_(key), text_(text) {}

  Size operator()(const ex& e) {
    const Size s = size(e);
    if (s.degree > kMaxDegree) refuse(fmt::format("its degree is above {}", kMaxDegree));
    if (s.terms > kMaxTerms) refuse(fmt::format("its expansion has more than {} terms", kMaxTerms));
    if (s.bits > kMaxBits) refuse(fmt::format("it holds a number of more than {} bits", kMaxBits));
    return s;
  }

 private:
  [[noreturn]] void refuse(const std::string& why) const {
    throw InputError(fmt::format("{}: '{}' is too large to read: {} (the limits: degree {}, {} terms, numbers of {} bits)",
                                 key_, text_, why, kMaxDegree, kMaxTerms, kMaxBits));
  }

  Size size(const ex& e) {
    using namespace GiNaC;
    if (is_a<numeric>(e)) return {0, 1, bits_of(ex_to<numeric>(e)), true};
    if (is_a<symbol>(e)) {
      const auto it = numbers_.find(e);
      if (it != numbers_.end()) return {0, 1, bits_of(ex_to<numeric>(it->second)), true};
      return {1, 1, 0, false};
    }
    if (is_a<add>(e)) {
      Size s{0, 0, 0, true};
      for (const ex& t : e) {
        const Size a = (*this)(t);
        s = {std::max(s.degree, a.degree), s.terms + a.terms, std::max(s.bits, a.bits), s.constant && a.constant};
      }
      s.bits += std::log2(static_cast<double>(e.nops())) + 1;
      return s;
    }
    if (is_a<power>(e)) return power_size(e);
    if (is_a<function>(e)) return function_size(e);
    Size s;  // a product, or any other compound: its parts multiply
    for (const ex& t : e) {
      const Size a = (*this)(t);
      s = {s.degree + a.degree, s.terms * a.terms, s.bits + a.bits, s.constant && a.constant};
    }
    if (e.nops() == 0) s = {1, 1, 0, false};  // an atom GiNaC knows (none of the numbers)
    return s;
  }

  // b^k: k a rational number (its value computed: its size is bounded).
  Size power_size(const ex& e) {
    const Size b = (*this)(e.op(0)), x = (*this)(e.op(1));
    const ex v = x.constant ? e.op(1).subs(numbers_) : e.op(1);
    if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_rational())
      throw InputError(fmt::format("{}: '{}': the exponent of a power must be a number", key_, text_));
    const GiNaC::numeric a = GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(v));
    const double k = a > 1000000 ? 1e7 : std::ceil(a.to_double());
    const double terms = b.constant ? 1 : multinomial(b.terms, k);
    return {k * b.degree, terms, k * (b.bits + std::log2(b.terms)) + b.bits + x.bits, b.constant};
  }

  // A call: one more variable, of its arguments' size.
  Size function_size(const ex& e) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (!elementary().count(name))
      throw InputError(fmt::format("{}: '{}': {} is not a supported function (the functions are sin, cos, tan, exp, "
                                   "log, sinh, cosh, tanh, their inverses, abs, step, csgn, sqrt)",
                                   key_, text_, name));
    Size s;
    for (const ex& t : e) {
      const Size a = (*this)(t);
      s.bits += a.bits, s.constant = s.constant && a.constant;
    }
    s.degree = s.constant ? 0 : 1;
    return s;
  }

  const GiNaC::exmap& numbers_;
  const std::string& key_;
  const std::string& text_;
};

// `exact` (integer literals only: exact_decimals ran) with every literal a
// placeholder symbol of `table` (tfgen__nK: no declared name has a double
// underscore, emit/names.cpp), its value in `numbers`.
std::string skeleton(const std::string& exact, GiNaC::symtab& table, GiNaC::exmap& numbers) {
  std::string out;
  for (std::size_t i = 0; i < exact.size();) {
    const auto c = static_cast<unsigned char>(exact[i]);
    if (std::isalpha(c) || c == '_') {
      const std::size_t b = i;
      while (i < exact.size() && (std::isalnum(static_cast<unsigned char>(exact[i])) || exact[i] == '_')) ++i;
      out += exact.substr(b, i - b);
    } else if (std::isdigit(c)) {
      const std::size_t b = i;
      while (i < exact.size() && std::isdigit(static_cast<unsigned char>(exact[i]))) ++i;
      const std::string lit = exact.substr(b, i - b), name = "tfgen__n" + std::to_string(numbers.size());
      const GiNaC::symbol s(name);
      table[name] = s;
      // A literal longer than the limit is measured by its length, never read.
      numbers[s] = static_cast<double>(lit.size()) * 3.33 > kMaxBits ? GiNaC::numeric(10).power(20000)
                                                                      : GiNaC::numeric(lit.c_str());
      out += " " + name + " ";
    } else {
      out += exact[i++];
    }
  }
  return out;
}

// Parentheses and signs nest GiNaC's parser (and everything after it) one
// call deeper each: "((((x1" or "- - - x1" thousands deep overflows the stack.
void check_nesting(const std::string& text, const std::string& key) {  // text: the user's
  int depth = 0, run = 0;
  for (const char c : text) {
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (c == '(' || c == '+' || c == '-') ++run;
    else if (!std::isspace(static_cast<unsigned char>(c))) run = 0;
    if (depth > kMaxNesting || run > kMaxNesting)
      throw InputError(fmt::format("{}: '{}' nests parentheses or signs more than {} deep", key, text, kMaxNesting));
  }
}

}  // namespace

bool check_expression_size(const std::string& text, const std::string& exact, const GiNaC::symtab& table,
                           const std::string& key) {
  check_nesting(text, key);
  GiNaC::symtab t = table;
  GiNaC::exmap numbers;
  const std::string s = skeleton(exact, t, numbers);
  ex e;
  try {
    e = GiNaC::parser(t, true)(s);
  } catch (const std::exception&) {
    return false;  // not an expression: the real reading says why
  }
  try {
    Sizer(numbers, key, text)(e);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception&) {
    return false;  // an exponent that is not defined (x1^(1/0)): the real reading says why
  }
  return true;
}

}  // namespace tfgen

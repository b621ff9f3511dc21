#include "emit/numbers.hpp"

#include <cln/integer.h>

#include <cctype>
#include <string>

namespace tfgen {

cln::cl_RA parse_rational(const std::string& text) {
  const auto bad = [&] { return InputError("malformed number '" + text + "'"); };
  std::size_t i = 0;
  const auto digits = [&](std::string& out) {
    const std::size_t start = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) out += text[i++];
    return i > start;
  };
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  std::string whole, frac, expo, denom;
  const bool has_whole = digits(whole);
  bool has_frac = false;
  if (i < text.size() && text[i] == '.') {
    ++i;
    has_frac = digits(frac);
  }
  if (!has_whole && !has_frac) throw bad();
  cln::cl_I mant = cln::cl_I((whole + frac).empty() ? "0" : (whole + frac).c_str());
  cln::cl_RA value = mant;
  const auto pow10 = [](std::size_t e) {  // cln::expt_pos needs e > 0
    cln::cl_I p = 1;
    for (std::size_t j = 0; j < e; ++j) p = p * 10;
    return p;
  };
  value = value / pow10(frac.size());
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool eneg = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) eneg = text[i++] == '-';
    if (!digits(expo) || expo.size() > 3) throw bad();
    const auto p = pow10(std::stoul(expo));
    value = eneg ? value / p : value * p;
  } else if (i < text.size() && text[i] == '/' && has_whole && !has_frac) {
    ++i;
    if (!digits(denom)) throw bad();
    const cln::cl_I d(denom.c_str());
    if (cln::zerop(d)) throw InputError("zero denominator in '" + text + "'");
    value = value / d;
  }
  if (i != text.size()) throw bad();
  return negative ? -value : value;
}

std::string one_line(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c < 0x20 || c == 0x7f) out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
    else out += ch;
  }
  return out;
}

}  // namespace tfgen

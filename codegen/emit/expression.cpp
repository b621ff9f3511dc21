#include "emit/expression.hpp"

#include "emit/numbers.hpp"

#include <cln/rational_io.h>

#include <cctype>
#include <sstream>

namespace tfgen {
namespace {

bool digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool word(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// The end of the number literal starting at b: digits and dots, then an
// exponent e[+-]digits when one follows.
std::size_t number_end(const std::string& s, std::size_t b) {
  std::size_t i = b;
  while (i < s.size() && (digit(s[i]) || s[i] == '.')) ++i;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t k = i + 1;
    if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
    if (k < s.size() && digit(s[k])) {
      i = k;
      while (i < s.size() && digit(s[i])) ++i;
    }
  }
  return i;
}

}  // namespace

std::string exact_decimals(const std::string& s, const std::string& key) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (std::isalpha(static_cast<unsigned char>(s[i])) || s[i] == '_') {
      const std::size_t b = i;
      while (i < s.size() && word(s[i])) ++i;
      out += s.substr(b, i - b);
    } else if (digit(s[i]) || (s[i] == '.' && i + 1 < s.size() && digit(s[i + 1]))) {
      const std::size_t b = i;
      i = number_end(s, b);
      const std::string lit = s.substr(b, i - b);
      if (lit.find_first_of(".eE") == std::string::npos) {
        out += lit;
        continue;
      }
      std::ostringstream r;
      try {
        r << parse_rational(lit);
      } catch (const std::exception&) {
        throw InputError(key + ": '" + lit + "' is not a number");
      }
      out += "(" + r.str() + ")";
    } else {
      out += s[i++];
    }
  }
  return out;
}

GiNaC::ex read_expression(const std::string& text, const GiNaC::symtab& table, const std::string& key,
                          const std::string& declared) {
  // GiNaC's parser dereferences null on a call without arguments ("exp()", "psi()"): refused before it.
  for (std::size_t i = text.find('('); i != std::string::npos; i = text.find('(', i + 1)) {
    const std::size_t j = text.find_first_not_of(" \t", i + 1);
    if (j != std::string::npos && text[j] == ')')
      throw InputError(key + ": cannot parse '" + text + "' (empty parentheses)");
  }
  const std::string exact = exact_decimals(text, key);
  const bool bounded = check_expression_size(text, exact, table, key);
  GiNaC::parser reader(table, true);
  try {
    const GiNaC::ex e = reader(exact);
    if (!bounded) throw std::runtime_error("unbounded");  // never seen: the skeleton reads what the parser reads
    return e;
  } catch (const GiNaC::pole_error& e) {  // GiNaC evaluates as it reads: 1/0, log(0)
    if (std::string(e.what()).find("division by zero") != std::string::npos)
      throw InputError(key + ": '" + text + "' divides by zero");
    throw InputError(key + ": '" + text + "' is not defined (a pole, e.g. log(0))");
  } catch (const std::exception& e) {
    const std::string why = e.what();
    if (const auto q = why.find("symbol \""); q != std::string::npos && why.find("not found") != std::string::npos) {
      const std::string sym = why.substr(q + 8, why.find('"', q + 8) - q - 8);
      throw InputError(key + ": undeclared symbol '" + sym + "' in '" + text + "'" +
                       (declared.empty() ? "" : " (the symbols are " + declared + ")"));
    }
    if (why.find("division by zero") != std::string::npos)
      throw InputError(key + ": '" + text + "' divides by zero");
    throw InputError(key + ": cannot parse '" + text + "' (not an expression" +
                     (declared.empty() ? "" : " in " + declared) + ")");
  }
}

}  // namespace tfgen

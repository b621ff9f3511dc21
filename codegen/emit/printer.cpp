#include "emit/printer.hpp"

#include "emit/numbers.hpp"
#include "emit/parts.hpp"

#include <cln/float.h>
#include <cln/integer.h>
#include <cln/rational.h>
#include <cln/real.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace tfgen {

std::string local_name(const std::string& slot) {
  if (slot == "gamma") return "gamma_rho";  // avoid the libm function gamma()
  std::string s;
  for (char c : slot) {
    if (c == '[') s += '_';
    else if (c != ']') s += c;
  }
  return s;
}

namespace {

// A constant the scalar type cannot hold (1e400 would print "inf", 1e-400
// "0.0"): bad input naming the type, "about 1e400" from the digits alone.
[[noreturn]] void out_of_range(const Rational& r, const std::string& type, bool large) {
  const double e = (static_cast<double>(cln::integer_length(cln::numerator(cln::abs(r)))) -
                    static_cast<double>(cln::integer_length(cln::denominator(r)))) * std::log10(2.0);
  throw InputError(fmt::format("a constant of the generated code, about 1e{:.0f}, is {} the range of {} (--scalar)",
                               e, large ? "beyond" : "below", type));
}

}  // namespace

std::string literal(const Rational& r, const ScalarStyle& style) {
  std::string s;
  if (style.type == "float") {
    const float f = cln::float_approx(r);
    if (!std::isfinite(f) || (f == 0 && !cln::zerop(r))) out_of_range(r, "float", !std::isfinite(f));
    s = fmt::format("{}", f);
  } else {
    const double d = cln::double_approx(r);
    if (!std::isfinite(d) || (d == 0 && !cln::zerop(r))) out_of_range(r, "double", !std::isfinite(d));
    s = fmt::format("{}", d);
  }
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s + style.literal_suffix;
}

namespace {

class Printer {
 public:
  Printer(const Program& p, const Slots& L, const ScalarStyle& s) : p_(p), L_(L), s_(s) {}

  std::string expr(NodeId id, bool as_factor = false) {
    if (auto it = p_.temp_of.find(id); it != p_.temp_of.end()) return "t" + std::to_string(it->second);
    return inline_expr(id, as_factor);
  }

  // The defining expression of a node (ignores whether it is a temporary).
  std::string inline_expr(NodeId id, bool as_factor) {
    const Node& n = p_.dag->node(id);
    switch (n.kind) {
      case Kind::Const: {
        const std::string lit = literal(n.coef, s_);
        return as_factor && cln::minusp(n.coef) ? "(" + lit + ")" : lit;
      }
      case Kind::Var:
        return local_name(L_.name(n.var));
      case Kind::Add: {
        std::string out;
        for (const auto& [child, a] : p_.terms(id)) {
          const bool neg = cln::minusp(a);
          const Rational mag = neg ? Rational(-a) : a;
          // A large sum kept as one term of this sum needs parentheses.
          std::string term = expr(child, p_.dag->node(child).kind == Kind::Add);
          if (mag != 1) {
            term = literal(mag, s_) + "*" + term;
            ++ops_.muls;
          }
          if (out.empty()) out = neg ? "-" + term : term;
          else {
            out += neg ? " - " : " + ";
            out += term;
            ++ops_.adds;
          }
        }
        if (!cln::zerop(n.coef)) {
          out += cln::minusp(n.coef) ? " - " : " + ";
          out += literal(cln::minusp(n.coef) ? Rational(-n.coef) : n.coef, s_);
          ++ops_.adds;
        }
        return as_factor ? "(" + out + ")" : out;
      }
      case Kind::Mul: {
        std::string num, den;
        long num_count = 0, den_count = 0;
        const auto append = [&](std::string& dst, long& count, const std::string& f) {
          if (!dst.empty()) dst += "*";
          dst += f;
          ++count;
        };
        for (const auto& [b, e] : p_.factors(id)) {
          const std::string base = expr(b, true);
          const int mag = std::abs(e);
          std::string& dst = e > 0 ? num : den;
          long& count = e > 0 ? num_count : den_count;
          if (mag <= 8) {
            for (int i = 0; i < mag; ++i) append(dst, count, base);
          } else {
            append(dst, count, s_.pow + "(" + base + ", " + std::to_string(mag) + ".0" + s_.literal_suffix + ")");
            ++ops_.pows;
          }
        }
        const Rational& coef = p_.coef(id);
        const bool neg = cln::minusp(coef);
        const Rational mag = neg ? Rational(-coef) : coef;
        if (mag != 1 || num.empty()) {
          num = num.empty() ? literal(mag, s_) : literal(mag, s_) + "*" + num;
          ++num_count;
        }
        ops_.muls += num_count - 1 + (den_count > 0 ? den_count - 1 : 0);
        std::string out = num;
        if (den_count > 0) {
          out += "/" + (den_count > 1 ? "(" + den + ")" : den);
          ++ops_.divs;
        }
        if (neg) out = "-" + out;
        return as_factor ? "(" + out + ")" : out;
      }
      case Kind::Func: {  // f(a), or pow(a, r)
        ++ops_.funcs;
        const std::string a = expr(n.arg);
        if (n.fn == Fn::Pow) return s_.call(n.fn) + "(" + a + ", " + literal(n.coef, s_) + ")";
        return s_.call(n.fn) + "(" + a + ")";
      }
    }
    throw std::logic_error("unknown node kind");
  }

  OpCount ops_;

 private:
  const Program& p_;
  const Slots& L_;
  const ScalarStyle& s_;
};

// The array every target assigns ("out" of out[0], out[1], ...), or "".
std::string output_array(const std::vector<Target>& targets) {
  std::string array;
  for (const Target& t : targets) {
    const std::string a = t.lhs.substr(0, t.lhs.find('['));
    if (a.empty() || a == t.lhs || (!array.empty() && a != array)) return "";
    array = a;
  }
  return array;
}

}  // namespace

PrintedBody print_body(const Program& program, const Slots& slots, const ScalarStyle& style,
                       const std::string& indent) {
  std::vector<Target> targets;
  for (std::size_t i = 0; i < program.outputs.size(); ++i)
    targets.push_back({"out[" + std::to_string(i) + "]", slots.out[i]});
  return print_body(program, slots, style, targets, indent);
}

PrintedBody print_body(const Program& program, const Slots& slots, const ScalarStyle& style,
                       const std::vector<Target>& targets, const std::string& indent) {
  if (targets.size() != program.outputs.size()) throw std::logic_error("print_body: one target per output");
  PrintedBody b;
  Printer pr(program, slots, style);
  for (std::uint32_t v : program.used_vars) {
    if (slots.is_aux(v)) continue;  // computed by the front end's code before the body
    const bool input = slots.is_input(v);
    b.reads += fmt::format("{}const {} {} = {}[{}];  // {}\n", indent, style.local_t(),
                           local_name(slots.name(v)), input ? "in" : "par", slots.slot(v),
                           slots.name(v));
  }
  std::vector<BodyLine> lines;
  for (std::size_t i = 0; i < program.temps.size(); ++i) {
    lines.push_back({fmt::format("{}const {} t{} = {};\n", indent, style.local_t(), i, pr.inline_expr(program.temps[i], false)),
                     program.temps[i], i});
    b.temps += lines.back().text;
  }
  for (std::size_t i = 0; i < program.outputs.size(); ++i) {
    lines.push_back({fmt::format("{}{} = {};  // {}\n", indent, targets[i].lhs, pr.expr(program.outputs[i]), targets[i].comment),
                     program.outputs[i]});
    b.outs += lines.back().text;
  }
  b.ops = pr.ops_;
  b.temp_count = program.temps.size();
  if (const std::string array = output_array(targets); !array.empty())
    split_into_parts(program, slots, style, lines, array, indent, b);
  return b;
}

}  // namespace tfgen

// GiNaC's order of the operands of a sum or a product varies from process to
// process (its hashes involve addresses), and so does the sign it gives a sum
// inside a product or an integer power: the coefficient of the sum's first
// term is made positive, (x1 − p)² in one run, (p − x1)² in the next. So the
// expression is read in an order and with signs of its own. Every
// subexpression is c·m, an exact coefficient times a monomial that has a key,
// a hash of its structure independent of GiNaC's order; operands become nodes
// in increasing key, and a sum inside a product or an integer power is signed
// so that its term of least key is positive. (Two different operands of one
// sum or product with the same 64-bit key would be read in GiNaC's order.)
#include "emit/from_ginac.hpp"

#include "emit/numbers.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <string>

namespace tfgen {
namespace {

using GiNaC::ex;
using Vars = std::vector<std::pair<GiNaC::symbol, std::uint32_t>>;
using Key = std::uint64_t;

std::string text(const ex& e) {
  std::ostringstream s;
  s << e;
  return s.str();
}

Key mix(Key h, Key v) { return h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)); }

Key fnv(const std::string& s) {
  Key h = 14695981039346656037ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

Key key_of(const Rational& c) { return cln::equal_hashcode(c); }

const Key kOne = fnv("1");  // the monomial of a number

bool is_rational(const ex& e) {
  return GiNaC::is_a<GiNaC::numeric>(e) && GiNaC::ex_to<GiNaC::numeric>(e).is_rational();
}

Rational rational(const ex& e) {
  if (!is_rational(e)) throw InputError("from_ginac: " + text(e) + " is not an exact rational number");
  return The(cln::cl_RA)(GiNaC::ex_to<GiNaC::numeric>(e).to_cl_N());
}

bool is_integer(const ex& e) { return is_rational(e) && GiNaC::ex_to<GiNaC::numeric>(e).is_integer(); }

// c · (the monomial with this key)
struct Scaled {
  Rational c;
  Key key;
};

class FromGinac {
 public:
  FromGinac(Dag& dag, const Vars& vars) : dag_(dag), vars_(vars) {}

  NodeId operator()(const ex& e) { return scaled_node(e); }

 private:
  // --- Keys. They never throw: errors are raised below, in key order.

  Scaled scaled(const ex& e) {
    if (auto it = scaled_.find(e); it != scaled_.end()) return it->second;
    const Scaled s = scaled_uncached(e);
    scaled_.emplace(e, s);
    return s;
  }

  Scaled scaled_uncached(const ex& e) {
    using namespace GiNaC;
    if (is_rational(e)) return {rational(e), kOne};
    if (is_a<symbol>(e)) {
      const std::uint32_t* v = variable_of(e);
      return {1, fnv(v ? "v" + std::to_string(*v) : "s" + text(e))};
    }
    if (is_a<add>(e)) return {1, sum_key(terms(e), 1)};
    if (is_a<mul>(e)) {  // k Π c_i m_i = (k Π c_i) · Π m_i; a lone m_1 is itself
      Scaled s{1, fnv("mul")};
      std::vector<Key> keys;
      for (const ex& f : e) {
        if (is_rational(f)) {
          s.c = s.c * rational(f);
          continue;
        }
        const Scaled x = factor(f);
        s.c = s.c * x.c;
        keys.push_back(x.key);
      }
      std::sort(keys.begin(), keys.end());
      for (Key k : keys) s.key = mix(s.key, k);
      if (keys.size() == 1) s.key = keys[0];
      return s;
    }
    if (is_a<power>(e) && is_integer(e.op(1))) {  // (c m)^n = c^n · m^n
      const Scaled b = factor(e.op(0));
      const Rational n = rational(e.op(1));
      return {cln::expt(b.c, cln::numerator(n)), mix(mix(fnv("pow"), b.key), key_of(n))};
    }
    // A rational power, a function, anything else: coefficient 1.
    Key k = e.nops() == 0                ? fnv(text(e))
            : is_a<function>(e)          ? fnv(ex_to<function>(e).get_name())
                                         : fnv(ex_to<basic>(e).class_name());
    for (const ex& x : e) k = mix(k, value_key(x));
    return {1, k};
  }

  Key value_key(const ex& e) {
    const Scaled s = scaled(e);
    return mix(s.key, key_of(s.c));
  }

  // The terms of a sum by the key of their monomial (the constant under kOne).
  std::map<Key, Rational> terms(const ex& sum) {
    std::map<Key, Rational> t;
    for (const ex& x : sum) {
      const Scaled s = scaled(x);
      t[s.key] = t[s.key] + s.c;
    }
    for (auto it = t.begin(); it != t.end();) it = cln::zerop(it->second) ? t.erase(it) : std::next(it);
    return t;
  }

  static Key sum_key(const std::map<Key, Rational>& terms, const Rational& sign) {
    Key k = fnv("add");
    for (const auto& [m, c] : terms) k = mix(mix(k, m), key_of(sign * c));
    return k;
  }

  // e as a factor of a product or the base of an integer power: a sum is
  // signed, s = ±1 so that its term of least key is positive.
  Scaled factor(const ex& e) {
    if (!GiNaC::is_a<GiNaC::add>(e)) return scaled(e);
    const std::map<Key, Rational> t = terms(e);
    const Rational s = t.empty() || !cln::minusp(t.begin()->second) ? 1 : -1;
    return {s, sum_key(t, s)};
  }

  // --- Nodes, operands in increasing key.

  NodeId scaled_node(const ex& e) { return dag_.scale(monomial(e), scaled(e).c); }

  NodeId monomial(const ex& e) {
    if (auto it = monomial_.find(e); it != monomial_.end()) return it->second;
    const NodeId id = monomial_uncached(e);
    monomial_.emplace(e, id);
    return id;
  }

  NodeId monomial_uncached(const ex& e) {
    using namespace GiNaC;
    if (is_a<numeric>(e)) {
      (void)rational(e);  // throws for a floating-point number
      return dag_.one();
    }
    if (is_a<symbol>(e)) {
      if (const std::uint32_t* v = variable_of(e)) return dag_.var(*v);
      throw InputError("from_ginac: symbol " + text(e) + " is not a declared variable");
    }
    if (is_a<add>(e)) return sum_node(e, 1);
    if (is_a<mul>(e)) {
      std::vector<std::pair<NodeId, int>> factors;
      for (const ex& f : by_key(e, true)) factors.emplace_back(factor_node(f), 1);
      return dag_.product(factors);
    }
    if (is_a<power>(e) && is_integer(e.op(1))) return dag_.rpow(factor_node(e.op(0)), rational(e.op(1)));
    if (is_a<power>(e) && is_a<numeric>(e.op(1))) return dag_.rpow(scaled_node(e.op(0)), rational(e.op(1)));
    if (is_a<power>(e)) throw InputError("from_ginac: " + text(e) + " has an exponent that is not a number");
    if (is_a<function>(e)) {
      const Fn f = function_of(e);
      return dag_.func(f, scaled_node(e.op(0)));
    }
    throw InputError("from_ginac: cannot convert " + text(e));
  }

  NodeId factor_node(const ex& e) {
    return GiNaC::is_a<GiNaC::add>(e) ? sum_node(e, factor(e).c) : monomial(e);
  }

  // sign · e for a sum e.
  NodeId sum_node(const ex& e, const Rational& sign) {
    std::vector<std::pair<NodeId, Rational>> terms;
    Rational constant = 0;
    for (const ex& t : by_key(e, false)) {
      if (is_rational(t)) constant = constant + sign * rational(t);
      else terms.emplace_back(monomial(t), sign * scaled(t).c);
    }
    return dag_.sum(terms, constant);
  }

  // The operands of a sum (or the factors of a product), numbers included,
  // in increasing key of their monomial (of their factor()).
  std::vector<ex> by_key(const ex& e, bool factors) {
    std::vector<std::pair<Key, ex>> ops;
    for (const ex& x : e) ops.emplace_back(factors ? factor(x).key : scaled(x).key, x);
    std::sort(ops.begin(), ops.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<ex> out;
    for (const auto& [k, x] : ops) out.push_back(x);
    return out;
  }

  static Fn function_of(const ex& e) {
    using namespace GiNaC;
    if (is_the_function<sin_SERIAL>(e)) return Fn::Sin;
    if (is_the_function<cos_SERIAL>(e)) return Fn::Cos;
    if (is_the_function<exp_SERIAL>(e)) return Fn::Exp;
    if (is_the_function<log_SERIAL>(e)) return Fn::Log;
    if (is_the_function<tanh_SERIAL>(e)) return Fn::Tanh;
    throw InputError("from_ginac: " + text(e) + ": unsupported function (sin, cos, exp, log, tanh, sqrt, powers)");
  }

  const std::uint32_t* variable_of(const ex& e) const {
    for (const auto& [s, v] : vars_)
      if (e.is_equal(s)) return &v;
    return nullptr;
  }

  Dag& dag_;
  const Vars& vars_;
  // Memos by GiNaC's structural order: looked up, never iterated.
  std::map<ex, Scaled, GiNaC::ex_is_less> scaled_;
  std::map<ex, NodeId, GiNaC::ex_is_less> monomial_;
};

}  // namespace

NodeId from_ginac(Dag& dag, const ex& e, const Vars& vars) { return FromGinac(dag, vars)(e); }

}  // namespace tfgen

#include "tf/spec.hpp"

#include "emit/names.hpp"

#include <cln/integer.h>
#include <cln/rational.h>

#include <cln/float.h>

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

namespace tfgen {

std::string Spec::theta_name(int i) const {
  if (i <= m) return "b" + std::to_string(m - i);
  return "a" + std::to_string(n - 1 - (i - m - 1));
}

std::optional<int> Spec::theta_index(const std::string& s) const {
  for (int i = 0; i < theta_size(); ++i)
    if (theta_name(i) == s) return i;
  return std::nullopt;
}

std::string Spec::default_name() const {
  return "tf_n" + std::to_string(n) + "_m" + std::to_string(m);
}

void check_representable(const cln::cl_RA& v, const std::string& what, Precision p) {
  const bool single = p == Precision::Float;
  const double d = single ? static_cast<double>(cln::float_approx(v)) : cln::double_approx(v);
  const char* type = single ? "float" : "double";
  if (!std::isfinite(d)) throw SpecError(what + " overflows " + type + " (the generated code would hold inf)");
  if (d == 0 && !cln::zerop(v)) throw SpecError(what + " underflows to 0 in " + type);
}

Spec make_spec(int n, int rho, const std::string& known, DesignKind design,
               const std::string& name) {
  if (n < 1) throw SpecError("--n must be at least 1 (got " + std::to_string(n) + ")");
  if (n > kMaxN)
    throw SpecError("--n " + std::to_string(n) + " exceeds the largest supported order " +
                    std::to_string(kMaxN) +
                    " (observer-form plants and K-filters beyond it are ill-conditioned in double)");
  if (rho < 1) throw SpecError("--rho must be at least 1 (got " + std::to_string(rho) + ")");
  if (rho > n)
    throw SpecError("--rho " + std::to_string(rho) + " exceeds --n " + std::to_string(n) +
                    " (relative degree cannot exceed the plant order)");
  if (rho > kMaxRho)
    throw SpecError("--rho " + std::to_string(rho) + " exceeds the largest supported relative degree " +
                    std::to_string(kMaxRho) +
                    " (the control law grows about 10x per step of rho; rho = 7 would take tens of minutes)");
  Spec s;
  s.n = n;
  s.m = n - rho;
  s.design = design;
  std::stringstream list(known);
  std::string item;
  while (std::getline(list, item, ',')) {
    if (item.empty()) throw SpecError("empty entry in --known '" + known + "'");
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw SpecError("--known entry '" + item + "' is not NAME=VALUE");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const auto idx = s.theta_index(key);
    if (!idx)
      throw SpecError("--known '" + key + "' is not a coefficient of this plant (n=" +
                      std::to_string(n) + ", m=" + std::to_string(s.m) + ")");
    if (*idx == 0)
      throw SpecError("--known '" + key + "' is b_m, the high-frequency gain, which is always estimated");
    if (s.known.count(*idx)) throw SpecError("--known '" + key + "' given twice");
    try {
      s.known[*idx] = parse_rational(value);
    } catch (const SpecError& e) {
      throw SpecError("--known " + key + ": " + e.what());
    }
    check_representable(s.known[*idx], "--known " + key + "=" + value, Precision::Double);
    s.known_text[*idx] = value;
  }
  if (!known.empty() && known.back() == ',') throw SpecError("empty entry in --known '" + known + "'");
  s.name = name.empty() ? s.default_name() : name;
  check_name("--name", s.name, NameRole::Controller);  // the one rule for names (emit/names.hpp)
  return s;
}

}  // namespace tfgen

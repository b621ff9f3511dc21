#include "tfloop/options.hpp"

#include "sim/parse.hpp"
#include "sim/poly.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace tfgen::rt {

Plant parse_plant(const std::string& text, int n, int m, const std::map<int, double>& known) {
  const auto names = theta_names(n, m);
  std::vector<std::optional<double>> theta(names.size());
  if (!text.empty())
    for (const auto& item : split(text, ',')) {
      const auto [name, value] = key_value(item, "--plant");
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end())
        throw BadInput("--plant: '" + name + "' is not a coefficient of B(s)/A(s) for n = " + std::to_string(n) +
                       ", m = " + std::to_string(m));
      const auto i = static_cast<std::size_t>(it - names.begin());
      if (theta[i]) throw BadInput("--plant: " + name + " given twice");
      theta[i] = parse_number(value, "--plant " + name);
    }
  Eigen::VectorXd th(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto kn = known.find(static_cast<int>(i));
    if (kn != known.end()) {
      if (theta[i] && *theta[i] != kn->second)
        throw BadInput("--plant: " + names[i] + " = " + std::to_string(*theta[i]) +
                       " disagrees with the known value " + std::to_string(kn->second));
      theta[i] = kn->second;
    }
    if (!theta[i]) throw BadInput("--plant: missing coefficient " + names[i]);
    th[i] = *theta[i];
  }
  if (th[0] == 0.0) throw BadInput("--plant: b" + std::to_string(m) + " (b_m) must be nonzero");
  return Plant::from_theta(n, m, th);
}

Eigen::VectorXd default_filter_gains(int n) {
  Eigen::VectorXd k(n);
  double binom = 1.0;
  for (int i = 1; i <= n; ++i) {
    binom = binom * (n - i + 1) / i;
    k[i - 1] = binom * std::pow(4.0, i);
  }
  return k;
}

Eigen::VectorXd parse_filter_gains(const std::string& text, int n) {
  const auto items = split(text, ',');
  if (static_cast<int>(items.size()) != n)
    throw BadInput("--k: expected " + std::to_string(n) + " comma-separated gains, got '" + text + "'");
  Eigen::VectorXd k(n);
  Poly K{1.0};
  for (int i = 0; i < n; ++i) K.push_back(k[i] = parse_number(items[i], "--k"));
  if (!is_hurwitz(K)) throw BadInput("--k: K(s) = s^n + k1 s^(n-1) + ... + kn is not Hurwitz (A0 must be stable)");
  return k;
}

std::vector<std::pair<std::optional<double>, Gains>> parse_gains(const std::string& text, const Eigen::VectorXd& k,
                                                                 int rho, int q) {
  // Items without '=' continue the previous key's list ("kappa=0.5,2").
  std::vector<std::pair<std::string, std::vector<double>>> items;
  for (const auto& item : split(text, ',')) {
    if (item.find('=') == std::string::npos && !items.empty()) {
      items.back().second.push_back(parse_number(item, "--gains " + items.back().first));
      continue;
    }
    const auto [key, value] = key_value(item, "--gains");
    items.push_back({key, {parse_number(value, "--gains " + key)}});
  }
  std::vector<double> kappas{0.5};  // the thesis's Figure 5.1 value when nothing is said
  bool kappa_given = false;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& [key, vals] = items[i];
    for (std::size_t j = 0; j < i; ++j)
      if (items[j].first == key) throw BadInput("--gains: " + key + " given twice");
    if (key == "kappa") {
      kappas = vals, kappa_given = true;
    } else if (vals.size() != 1) {
      throw BadInput("--gains: only kappa takes several values, not " + key);
    }
  }
  // One run per kappa, into OUT/kappa_K: a value given twice would run twice into one folder.
  for (std::size_t i = 0; i < kappas.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (kappas[j] == kappas[i])
        throw BadInput(fmt::format("--gains: kappa {} given twice (each value is one run, into OUT/kappa_{})", kappas[i],
                                   kappas[i]));
  std::vector<std::pair<std::optional<double>, Gains>> out;
  for (double kappa : kappas) {
    if (!(kappa > 0)) throw BadInput("--gains: kappa must be > 0");
    Gains g = kappa_gains(k, rho, q, kappa);
    auto index = [&](const std::string& key, const std::string& base, int count) {
      // "c[2]" → 1; throws when out of range.
      const std::string inner = key.substr(base.size() + 1, key.size() - base.size() - 2);
      int i = 0;
      try {
        i = std::stoi(inner);
      } catch (const std::exception&) {
        i = 0;
      }
      if (i < 1 || i > count || key.back() != ']') throw BadInput("--gains: no gain " + key);
      return i - 1;
    };
    for (const auto& [key, vals] : items) {
      const double v = vals[0];
      if (key == "kappa") continue;
      if (key == "c") g.c.setConstant(v);
      else if (key == "d") g.d.setConstant(v);
      else if (key == "gamma") g.gamma = v;
      else if (key == "Gamma") g.Gamma = v * Eigen::MatrixXd::Identity(q, q);
      else if (key.rfind("c[", 0) == 0) g.c[index(key, "c", rho)] = v;
      else if (key.rfind("d[", 0) == 0) g.d[index(key, "d", rho)] = v;
      else if (key.rfind("Gamma[", 0) == 0) {
        const auto close = key.find(']');
        const int i = index(key.substr(0, close + 1), "Gamma", q);
        const int j = index("Gamma" + key.substr(close + 1), "Gamma", q);
        g.Gamma(i, j) = g.Gamma(j, i) = v;
      } else {
        throw BadInput("--gains: unknown gain '" + key + "' (kappa, c, d, gamma, Gamma, c[i], d[i], Gamma[i][j])");
      }
    }
    for (int i = 0; i < rho; ++i) {
      if (!(g.c[i] > 0)) throw BadInput("--gains: c[" + std::to_string(i + 1) + "] must be > 0");
      if (!(g.d[i] > 0)) throw BadInput("--gains: d[" + std::to_string(i + 1) + "] must be > 0");
    }
    if (!(g.gamma > 0)) throw BadInput("--gains: gamma must be > 0");
    if (Eigen::LLT<Eigen::MatrixXd>(g.Gamma).info() != Eigen::Success)
      throw BadInput("--gains: Gamma is not positive definite");
    out.push_back({kappa_given ? std::optional<double>(kappa) : std::nullopt, g});
  }
  return out;
}

void apply_init(const std::string& text, const ClosedLoop& loop, std::vector<double>& s) {
  if (text.empty()) return;
  std::set<std::string> seen;
  for (const auto& item : split(text, ',')) {
    const auto [name, value] = key_value(item, "--init");
    const int i = loop.state_index(name);
    if (i < 0 || i == loop.int_z2())
      throw BadInput("--init: no state '" + name + "' (x[i], eta[i], lambda[i], theta_hat[i], rho_hat, yr[j])");
    if (!seen.insert(name).second) throw BadInput("--init: " + name + " given twice");
    s[i] = parse_number(value, "--init " + name);
  }
}

Perturbation parse_perturb(const std::string& text, const Controller& ctl, std::uint64_t seed) {
  Perturbation p = parse_perturb(text, seed);
  if (!p.slot.empty() && ctl.find_in(p.slot) < 0)
    throw BadInput("--perturb: '" + p.slot + "' is not an input of the control law");
  return p;
}

Perturbation parse_perturb(const std::string& text, std::uint64_t seed) {
  Perturbation p;
  if (text.empty()) return p;
  auto [name, value] = key_value(text, "--perturb");
  if (const auto colon = value.find(':'); colon != std::string::npos) {
    const std::string mode = value.substr(colon + 1);
    if (mode != "random" && mode != "const") throw BadInput("--perturb: mode must be const or random, got '" + mode + "'");
    p.random = mode == "random";
    value = value.substr(0, colon);
  }
  p.slot = name;
  p.eps = parse_number(value, "--perturb " + name);
  p.seed = seed;
  return p;
}

}  // namespace tfgen::rt

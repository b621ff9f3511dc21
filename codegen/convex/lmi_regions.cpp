// Pole regions of spec 2.1 (Chilali and Gahinet, IEEE TAC 41(3), 1996):
// parsing --region and membership of an eigenvalue.
#include "convex/lmi_design.hpp"

#include "convex/convex.hpp"
#include "emit/numbers.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

namespace tfgen::convex {
namespace {

double number(const std::string& t, const std::string& item) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (t.empty() || used != t.size() || !std::isfinite(v))
    throw InputError(fmt::format("--region: '{}': '{}' is not a number", item, t));
  return v;
}

std::vector<std::string> split(const std::string& s, char c) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, c)) out.push_back(part);
  if (!s.empty() && s.back() == c) out.emplace_back();
  return out;
}

Region region_of(const std::string& item) {
  const auto f = split(item, ':');
  Region g;
  g.text = item;
  const auto want = [&](std::size_t k, const char* form) {
    if (f.size() != k) throw InputError(fmt::format("--region: '{}' is not {}", item, form));
  };
  if (!f.empty() && f[0] == "halfplane") {
    want(2, "halfplane:a (Re s < -a)");
    g.a = number(f[1], item);
  } else if (!f.empty() && f[0] == "disk") {
    want(3, "disk:q:r (|s + q| < r)");
    g.kind = Region::Disk, g.q = number(f[1], item), g.r = number(f[2], item);
    if (!(g.r > 0)) throw InputError(fmt::format("--region: '{}': the radius must be > 0", item));
  } else if (!f.empty() && f[0] == "sector") {
    want(2, "sector:degrees (half-angle about the negative real axis)");
    g.kind = Region::Sector, g.theta = number(f[1], item) * M_PI / 180;
    if (!(g.theta > 0 && g.theta < M_PI / 2))
      throw InputError(fmt::format("--region: '{}': the half-angle must be between 0 and 90 degrees", item));
  } else {
    throw InputError(fmt::format("--region: '{}' is not halfplane:a, disk:q:r or sector:degrees", item));
  }
  return g;
}

}  // namespace

std::vector<Region> regions_of(const std::string& text) {
  std::vector<Region> out;
  for (const auto& item : split(text, ',')) out.push_back(region_of(item));
  if (out.empty()) throw InputError("--region: empty (give halfplane:a, disk:q:r or sector:degrees)");
  return out;
}

bool in_region(const Region& g, std::complex<double> s, double tol) {
  switch (g.kind) {
    case Region::HalfPlane: return s.real() < -g.a + tol;
    case Region::Disk: return std::abs(s + g.q) < g.r + tol;
    case Region::Sector: return std::sin(g.theta) * s.real() + std::cos(g.theta) * std::abs(s.imag()) < tol;
  }
  return false;
}

Objective objective_of(const std::string& t) {
  if (t == "min-gain") return Objective::MinGain;
  if (t == "feasibility") return Objective::Feasibility;
  if (t == "h2") return Objective::H2;
  if (t == "hinf") return Objective::Hinf;
  throw InputError(fmt::format("--objective: '{}' is not min-gain, feasibility, h2 or hinf", t));
}

const char* objective_name(Objective o) {
  switch (o) {
    case Objective::MinGain: return "min-gain";
    case Objective::Feasibility: return "feasibility";
    case Objective::H2: return "h2";
    case Objective::Hinf: return "hinf";
  }
  return "";
}

}  // namespace tfgen::convex

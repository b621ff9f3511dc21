#include "tfloop/setup.hpp"

#include "sim/parse.hpp"
#include "sim/poly.hpp"
#include "tfloop/options.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace tfgen::rt {

namespace {

Reference make_reference(const SimRequest& req, int rho) {
  Reference ref;
  ref.D = thesis_reference_filter(rho, req.ref_xi, req.ref_omega);
  try {
    ref.r = parse_signal(req.reference);
  } catch (const std::exception& e) {
    throw BadInput(e.what());
  }
  ref.description = req.reference;
  return ref;
}

Plant make_plant(const SimRequest& req, const ControllerSource& src, const std::string& text) {
  Plant plant = parse_plant(text, src.n, src.m, src.known);
  Poly B(plant.b.data(), plant.b.data() + plant.b.size());
  if (!is_hurwitz(B)) {
    if (!req.allow_nmp)
      throw BadInput("--plant: B(s) is not Hurwitz; the design assumes a minimum-phase plant (--allow-nonminimum-phase to run anyway)");
    std::fprintf(stderr, "tfsim: warning: B(s) is not Hurwitz; the design assumes a minimum-phase plant\n");
  }
  if (!req.disturbance.empty()) {
    try {
      plant.p = parse_signal(req.disturbance);
    } catch (const std::exception& e) {
      throw BadInput(std::string("--disturbance: ") + e.what());
    }
  }
  return plant;
}

}  // namespace

Setup prepare(const SimRequest& req, ControllerSource src) {
  Setup su;
  su.src = std::move(src);
  for (const std::string& text : req.plants) {
    su.plants.push_back(make_plant(req, su.src, text));
    // One run per plant: the same plant twice would run the same run twice.
    for (std::size_t j = 0; j + 1 < su.plants.size(); ++j)
      if (su.plants[j].theta() == su.plants.back().theta())
        throw BadInput(fmt::format("--plant {}: the same plant as --plant {} (plant_{} would repeat plant_{})", text,
                                   req.plants[j], su.plants.size(), j + 1));
  }
  su.k = req.k.empty() ? default_filter_gains(su.src.n) : parse_filter_gains(req.k, su.src.n);
  su.gains = parse_gains(req.gains, su.k, su.src.n - su.src.m, static_cast<int>(su.src.unknown.size()));
  su.ref = make_reference(req, su.src.n - su.src.m);
  su.perturb = parse_perturb(req.perturb, su.src.shape, static_cast<std::uint64_t>(req.seed));
  // --init names and ρ̂(0), on the loop's shape (the law is not compiled yet).
  ClosedLoop shape(su.src.shape, su.plants[0], su.src.unknown, su.gains[0].second, su.ref);
  std::vector<double> s = shape.default_state();
  apply_init(req.init, shape, s);
  if (req.trajectory_init && s[shape.rho_hat0()] == 0)
    throw BadInput("--trajectory-init: rho_hat(0) = 0 makes it ill-posed");
  return su;
}

std::vector<double> initial_state(const SimRequest& req, ClosedLoop& loop) {
  std::vector<double> s = loop.default_state();
  apply_init(req.init, loop, s);
  if (req.trajectory_init) {
    if (s[loop.rho_hat0()] == 0) throw BadInput("--trajectory-init: rho_hat(0) = 0 makes it ill-posed");
    try {
      loop.initialize_trajectory(s);
    } catch (const std::runtime_error& e) {
      throw BadInput(std::string("--trajectory-init: ") + e.what());
    }
  }
  return s;
}

}  // namespace tfgen::rt

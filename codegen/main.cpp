// tfgen: command-line front end of the generator.
#include "generate.hpp"
#include "version.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace {

constexpr const char* kDescription =
    "tfgen: generates adaptive tuning-functions backstepping controllers\n"
    "(Krstic-Kanellakopoulos-Kokotovic 1995) for a linear plant y = B(s)/A(s) u\n"
    "of order n and relative degree rho, as flat, self-contained C++.\n\n"
    "Example:\n"
    "  tfgen --n 3 --rho 3 --known a0=0 --out build/ctl\n"
    "  # writes build/ctl/tf_n3_m0.hpp and build/ctl/tf_n3_m0.json\n";

int fail(const std::string& message) {
  std::fprintf(stderr, "tfgen: error: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "tfgen"};
  int n = 0, rho = 0, m = -1;
  std::string known, out = ".", name, design = "ideal";
  bool stats = false, version = false;
  app.add_option("--n", n, "plant order n >= 1 (e.g. --n 3)");
  app.add_option("--rho", rho, "relative degree 1 <= rho <= n (e.g. --rho 3); or give --m");
  app.add_option("--m", m, "degree of B(s), 0 <= m < n; rho = n - m (e.g. --n 4 --m 2)");
  app.add_option("--known", known,
                 "known plant coefficients folded in as constants, any entry of\n"
                 "theta = [b_m..b_0, a_{n-1}..a_0] but b_m (e.g. --known a0=0,b1=2.5)");
  app.add_option("--out", out, "output directory, created if missing (default: .; e.g. --out build/ctl)");
  app.add_option("--name", name, "controller name, a C identifier (default: tf_n<n>_m<m>; e.g. --name plant_ctl)");
  app.add_option("--design", design, "ideal (spec section 3, default) or robust (spec section 4; not yet available)");
  app.add_flag("--stats", stats, "print generation statistics as one JSON line on stdout, including the\noperation count of u and the update laws alone (e.g. --stats)");
  app.add_flag("--version", version, "print the version and exit");
  app.footer(fmt::format("Largest supported sizes: n <= {}, rho <= {}. Exit status 2 on bad input.",
                         tfgen::kMaxN, tfgen::kMaxRho));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(e.what());
  }
  if (version) {
    std::printf("tfgen %s\n", TFGEN_VERSION);
    return 0;
  }
  if (app.count("--n") == 0) return fail("--n is required (plant order)");
  if (app.count("--rho") == 0 && app.count("--m") == 0) return fail("give --rho or --m");
  if (app.count("--m")) {
    if (m < 0 || m >= n) return fail(fmt::format("--m {} must satisfy 0 <= m < n = {}", m, n));
    if (app.count("--rho") && rho != n - m)
      return fail(fmt::format("--rho {} contradicts --n {} --m {}", rho, n, m));
    rho = n - m;
  }
  tfgen::DesignKind kind;
  if (design == "ideal") kind = tfgen::DesignKind::Ideal;
  else if (design == "robust") kind = tfgen::DesignKind::Robust;
  else return fail("--design '" + design + "' is not 'ideal' or 'robust'");
  if (kind == tfgen::DesignKind::Robust) return fail("--design robust is not implemented yet (issue 5)");
  try {
    const auto t0 = std::chrono::steady_clock::now();
    const tfgen::Spec spec = tfgen::make_spec(n, rho, known, kind, name);
    const tfgen::Generated g = tfgen::generate(spec);
    tfgen::write_atomically(out, g);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (stats) {
      const tfgen::OpCount control = tfgen::control_op_count(spec);
      std::printf(
          "{\"name\": \"%s\", \"n\": %d, \"rho\": %d, \"seconds\": %.4f, \"dag_nodes\": %zu, "
          "\"temporaries\": %zu, \"ops\": %ld, \"adds\": %ld, \"muls\": %ld, \"ops_u_update\": %ld, "
          "\"header_bytes\": %zu}\n",
          spec.name.c_str(), n, rho, secs, g.reachable_nodes, g.temps, g.ops.total(), g.ops.adds,
          g.ops.muls, control.total(), g.header.size());
    }
  } catch (const tfgen::SpecError& e) {
    return fail(e.what());
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  return 0;
}

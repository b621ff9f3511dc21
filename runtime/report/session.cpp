#include "report/session.hpp"

#include "report/poles.hpp"
#include "report/report.hpp"
#include "report/sensitivity.hpp"
#include "sim/parse.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace tfgen::rt {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> report_inputs(const Controller& shape) { return sensitivity_slots(shape); }

void check_report(const ReportRequest& rr, const Setup& su) {
  const std::vector<std::string> slots = report_inputs(su.src.shape);
  if (std::find(slots.begin(), slots.end(), rr.input) == slots.end())
    throw BadInput("--sensitivity-input: '" + rr.input +
                   "' is not an input of the law (y, eta[i], lambda[i], theta_hat[i], rho_hat)");
  // One symbolic analysis serves every plant of a report: ν depends on sgn(b_m).
  for (const Plant& p : su.plants)
    if ((p.b[0] > 0) != (su.plants[0].b[0] > 0))
      throw BadInput("--plant: with --report sensitivity every plant must have the same sign of b_m");
}

tfgen::Spec report_spec(const ControllerSource& src, const std::optional<tfgen::Spec>& generated) {
  if (generated) return *generated;
  std::string known;
  const auto names = theta_names(src.n, src.m);
  for (const auto& [i, v] : src.known) known += fmt::format("{}{}={}", known.empty() ? "" : ",", names[i], v);
  try {
    return tfgen::make_spec(src.n, src.n - src.m, known, tfgen::DesignKind::Ideal,
                            src.manifest.value("name", std::string()));
  } catch (const tfgen::SpecError& e) {
    throw BadInput(std::string("--header: ") + e.what());
  }
}

namespace {

// A run's part of the report, along the run and after it.
class SensitivityHook : public RunHook {
 public:
  SensitivityHook(const ClosedLoop& loop, const ReportSetup& setup, std::optional<double> kappa)
      : case_(loop, setup, kappa) {}
  void observe(const double* s, double t) override { case_.observe(s, t); }
  // The run's status ("ok", "bound violated", "diverged"): only a diverged
  // run gets no verdict (report.cpp); a violated bound is shown beside it.
  json finish(const std::string& dir, const std::string& title, bool plots, const json& summary) override {
    json r = case_.finish(dir, title, plots);
    r["status"] = summary["status"];
    r["t_stop"] = summary["run"]["t_stop"];
    if (summary.contains("divergence")) r["divergence"] = summary["divergence"];
    r["poles"] = report_poles(summary);
    return r;
  }

 private:
  SensitivityCase case_;
};

}  // namespace

SensitivitySession::SensitivitySession(const SimRequest& req, const ReportRequest& rr, const Setup& su,
                                       const tfgen::Spec& spec, const LoadResult& loaded, const CompileOptions& co)
    : req_(req), rr_(rr), su_(su), loaded_(loaded) {
  exact_ = std::make_unique<HighPrecisionLaw>(spec, loaded.controller);
  nu_ = analyze_nu(spec, rr.input, su.k, su.plants[0].b[0] > 0 ? 1 : -1, (fs::path(req.out) / "controller").string(), co);
  if (!nu_.available) std::fprintf(stderr, "tfsim: warning: no symbolic sensitivity: %s\n", nu_.reason.c_str());
  else if (!nu_.code_available) std::fprintf(stderr, "tfsim: warning: %s\n", nu_.code_reason.c_str());
  if (nu_.available && !req.quiet)
    std::printf("sensitivity of %s: I = %d, J = %d (%.2f s)%s\n", nu_.input.c_str(), nu_.I, nu_.J, nu_.seconds,
                nu_.code_available ? ("; nu code " + nu_.code.so_path).c_str() : "");
  setup_.eps = rr.eps;
  setup_.nu = &nu_;
  setup_.exact = exact_.get();
  // CLN at every sample up to ~1000 samples (t_end 10 s at 0.01 s), else subsampled.
  const double n_samples = std::floor(req.t_end / req.sample + 0.5) + 1;
  setup_.fp_stride = static_cast<std::size_t>(std::max(1.0, std::ceil(n_samples / 1001.0)));
}

HookFactory SensitivitySession::hooks() const {
  return [this](const ClosedLoop& loop, std::optional<double> kappa) -> std::unique_ptr<RunHook> {
    return std::make_unique<SensitivityHook>(loop, setup_, kappa);
  };
}

void SensitivitySession::print_run(const json& r) {
  std::string top;
  double best = -1;
  for (const auto& [x, v] : r["max_D"].items())
    if (v.get<double>() > best) best = v, top = x;
  std::printf("  sensitivity: max D%s = %.4e (largest), max|u| = %.4g%s\n", top.c_str(), best,
              r["max_abs_u"].get<double>(),
              r["fp_error"].is_null() ? ""
                                      : fmt::format("; rounding error measured {:.3e}, eps-model {:.3e}",
                                                    r["fp_error"]["measured"].get<double>(),
                                                    r["fp_error"]["predicted"].get<double>())
                                            .c_str());
}

void SensitivitySession::write(json runs) const {
  const ControllerSource& src = su_.src;
  json r;
  r["tfsim"] = "tfsim " TFGEN_VERSION;
  r["command"] = rr_.command;
  r["controller"] = loaded_.controller.name;
  r["n"] = src.n, r["m"] = src.m, r["rho"] = src.n - src.m, r["q"] = static_cast<int>(src.unknown.size());
  const auto names = theta_names(src.n, src.m);
  json pls = json::array(), known = json::object();
  for (const Plant& p : su_.plants) {
    const Eigen::VectorXd th = p.theta();
    json pl = json::object();
    for (int i : src.unknown) pl[names[i]] = th[i];
    pls.push_back(pl);
  }
  for (const auto& [i, v] : src.known) known[names[i]] = v;
  r["plant"] = pls.size() == 1 ? pls[0] : json(nullptr);  // null with several: see "plants"
  r["plants"] = pls;
  r["known"] = known;
  r["k"] = vec_json(su_.k);
  r["eps"] = rr_.eps;
  r["integrator"] = {{"method", req_.integrator}, {"dt", req_.dt}, {"rtol", req_.rtol}, {"atol", req_.atol},
                     {"t_end", req_.t_end}, {"sample", req_.sample}};
  r["inputs"] = report_inputs(src.shape);
  r["criteria"] = {{"unsafe_D", setup_.unsafe_D}, {"marginal_D", setup_.marginal_D},
                   {"safe_error", setup_.safe_error}, {"unit_roundoff", std::ldexp(1.0, -53)}};
  r["fp_stride"] = setup_.fp_stride;
  r["fp_digits"] = exact_->digits();
  r["sensitivity"] = nu_.to_json();
  // The runs as a shard file holds them (NaN as null), so that `tfsim merge`
  // writes the same bytes (docs/scale-out.md).
  r["runs"] = json::parse(runs.dump());
  write_report(req_.out, std::move(r), !req_.no_plots);
  // What differs between two runs of one command is not in report.json.
  const fs::path timing = fs::path(req_.out) / "timing.json";
  std::ofstream(timing.string() + ".tmp") << json{{"sensitivity_analysis_seconds", nu_.seconds}}.dump(2) << "\n";
  fs::rename(timing.string() + ".tmp", timing);
  if (!req_.quiet) std::printf("report: %s/report.md, report.json\n", req_.out.c_str());
}

}  // namespace tfgen::rt

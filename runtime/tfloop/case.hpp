// One run of the closed loop into a directory: trajectory.csv, summary.json
// (with every bound beside its simulated value), the figures and the
// printed lines (docs/runtime.md, Outputs). A RunHook adds work along the
// run without the loop knowing what it is (the sensitivity report).
#pragma once

#include "sim/compile.hpp"
#include "tfloop/poles.hpp"
#include "tfloop/record.hpp"
#include "tfloop/setup.hpp"
#include "tfloop/simulate.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace tfgen::rt {

class RunHook {
 public:
  virtual ~RunHook() = default;
  // At every sample of the run.
  virtual void observe(const double* s, double t) = 0;
  // After the run, with its summary.json: writes the hook's files into
  // `dir`, returns its results.
  virtual nlohmann::json finish(const std::string& dir, const std::string& title, bool plots,
                                const nlohmann::json& summary) = 0;
};

struct CaseResult {
  SimOptions so;
  SimResult res;
  RunStats stats;
  PoleRecorder poles;            // the closed-loop poles along the run (summary.json "poles")
  nlohmann::json sampling;       // the firmware steps' sampling limits, or null
  std::vector<double> s0, s_end;  // the first and the last state sampled (s_end empty: none passed the check)
  double t_end = 0;               // the time of s_end
  std::string diagnosis;          // a stopped run: the poles, the step it needs, what to try (summary.json)
  nlohmann::json summary;  // summary.json
  nlohmann::json hook;     // what the hook returned, or null
  int exit_status = 0;     // 0 ok, 1 diverged or a bound violated
};

// Makes the hook of a run once its loop exists (or returns null).
using HookFactory = std::function<std::unique_ptr<RunHook>(const ClosedLoop& loop, std::optional<double> kappa)>;

CaseResult run_case(const SimRequest& req, const Setup& su, const LoadResult& loaded, const Plant& plant,
                    const Gains& gains, std::optional<double> kappa, const std::filesystem::path& dir,
                    const HookFactory& hook = {});

// Writes `j` (2-space indented, newline) to a temporary name, then renames.
void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& j);

nlohmann::json vec_json(const Eigen::VectorXd& v);

}  // namespace tfgen::rt

// The symbolic sensitivity (codegen/tf/sensitivity.hpp) inside a run (nu.hpp).
#include "report/nu.hpp"

// codegen's header (runtime/sensitivity.hpp is the numerical side).
#include "tf/sensitivity.hpp"

#include <cln/dfloat.h>
#include <fmt/format.h>
#include <cln/real.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace tfgen::rt {

nlohmann::json NuAnalysis::to_json() const {
  nlohmann::json j;
  j["available"] = available;
  if (!available) {
    j["reason"] = reason;
    return j;
  }
  j["input"] = input;
  j["I"] = I;
  j["J"] = J;
  j["leading_text"] = leading_text;
  j["detail"] = detail;
  j["degrees"] = degrees;
  j["code"] = code_available ? nlohmann::json{{"header", header}, {"shared_object", code.so_path}}
                             : nlohmann::json{{"reason", code_reason}};
  return j;
}

NuAnalysis analyze_nu(const tfgen::Spec& spec, const std::string& input, const Eigen::VectorXd& k, int sgn_b,
                      const std::string& dir, const CompileOptions& co) {
  NuAnalysis a;
  a.input = input;
  try {
    const auto t0 = std::chrono::steady_clock::now();
    tfgen::SensitivityOptions opt;
    for (int i = 0; i < k.size(); ++i) opt.k.push_back(cln::rational(cln::cl_DF(k[i])));  // exact
    opt.sgn_b = sgn_b;
    const tfgen::Sensitivity s = tfgen::analyze_sensitivity(spec, input, opt);
    a.I = s.I, a.J = s.J;
    a.leading_text = s.leading_text;
    a.detail = nlohmann::json::parse(tfgen::sensitivity_json(s));
    // The degree table: every input, degrees only.
    opt.leading = false;
    a.degrees = nlohmann::json::array();
    for (const std::string& x : tfgen::sensitivity_inputs(spec)) {
      const tfgen::Sensitivity d = x == input ? s : tfgen::analyze_sensitivity(spec, x, opt);
      a.degrees.push_back({{"input", x}, {"I", d.I}, {"J", d.J}, {"j_range", d.j_range}});
    }
    a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    a.available = true;
  } catch (const std::exception& e) {
    a.reason = std::string("sensitivity analysis of ") + input + " failed: " + e.what();
    return a;
  }
  try {
    // The banner's --k: the run's gains, shortest round-trip decimals.
    std::string k_text;
    for (int i = 0; i < k.size(); ++i) k_text += (i ? "," : "") + fmt::format("{}", k[i]);
    const tfgen::SensitivityCode code = tfgen::sensitivity_code(spec, input, "", k_text);
    if (code.header.empty()) throw std::runtime_error("sensitivity_code returned an empty header");
    if (code.I != a.I || code.J != a.J)
      throw std::runtime_error("sensitivity_code has degrees (" + std::to_string(code.I) + ", " + std::to_string(code.J) +
                               "), the analysis (" + std::to_string(a.I) + ", " + std::to_string(a.J) + ")");
    std::filesystem::create_directories(dir);
    a.header = (std::filesystem::path(dir) / (code.name + ".hpp")).string();
    {
      std::ofstream f(a.header);
      f << code.header;
      if (!f) throw std::runtime_error("cannot write " + a.header);
    }
    a.code = load_controller(a.header, co);
    a.code_available = true;
  } catch (const std::exception& e) {
    a.code_reason = std::string("the code of the nu_ij of ") + input + " is not available: " + e.what();
  }
  return a;
}

NuRecorder::NuRecorder(const NuAnalysis& nu, const ClosedLoop& loop, std::optional<double> kappa, double eps)
    : nu_(nu), loop_(loop), kappa_(kappa), eps_(eps) {
  if (!nu_.code_available) throw std::logic_error("NuRecorder without the ν code");
  const Controller& code = nu_.code.controller;
  const Controller& law = loop_.controller();
  for (const std::string& s : code.in) in_from_.push_back(law.in_slot(s));
  for (const std::string& p : code.par) par_.push_back(loop_.params()[law.par_slot(p)]);
  in_law_.assign(law.in.size(), 0.0);
  in_.assign(code.in.size(), 0.0);
  out_.assign(code.out.size(), 0.0);
  for (int i = 1; i <= nu_.I; ++i)
    for (int j = 0; j <= nu_.J; ++j) {
      const std::string name = "nu[" + std::to_string(i) + "][" + std::to_string(j) + "]";
      const auto it = std::find(code.out.begin(), code.out.end(), name);
      o_nu_.push_back(it == code.out.end() ? -1 : static_cast<int>(it - code.out.begin()));
    }
  o_lead_ = code.out_slot("nu[1][" + std::to_string(nu_.J) + "]");
}

void NuRecorder::add(const double* s, double t) {
  loop_.inputs(s, t, in_law_.data());
  for (std::size_t i = 0; i < in_.size(); ++i) in_[i] = in_law_[in_from_[i]];
  const Controller& code = nu_.code.controller;
  code.eval(in_.data(), par_.data(), out_.data());
  nu1J_.push_back(out_[o_lead_]);
  if (!kappa_) {
    model_.push_back(NAN);
    lead_.push_back(NAN);
    return;
  }
  lead_.push_back(std::fabs(out_[o_lead_] * eps_ * std::pow(*kappa_, nu_.J)));
  // (5.20): u − ũ_x = Σ_i ε^i Σ_j ν_ij κ^j, by Horner in κ and in ε.
  double sum = 0;
  for (int i = nu_.I; i >= 1; --i) {
    double row = 0;
    for (int j = nu_.J; j >= 0; --j) {
      const int o = o_nu_[(i - 1) * (nu_.J + 1) + j];
      row = row * *kappa_ + (o < 0 ? 0.0 : out_[o]);
    }
    sum = (sum + row) * eps_;
  }
  model_.push_back(std::fabs(sum));
}

}  // namespace tfgen::rt

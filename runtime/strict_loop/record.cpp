#include "strict_loop/record.hpp"

#include <fmt/format.h>

#include <cmath>

namespace tfgen::rt::strict {

using nlohmann::ordered_json;

std::vector<std::string> trajectory_columns(const Loop& loop) {
  std::vector<std::string> c{"t", "y", "yr", "e", "u"};
  for (int i = 1; i <= loop.n(); ++i) c.push_back(fmt::format("x[{}]", i));
  for (int j = 1; j <= loop.p(); ++j) c.push_back(fmt::format("theta_hat[{}]", j));
  for (int i = 1; i <= loop.n(); ++i) c.push_back(fmt::format("z[{}]", i));
  c.push_back("V"), c.push_back("Q");
  for (int i = 1; i <= loop.n(); ++i) c.push_back(fmt::format("yr[{}]", i));
  return c;
}

std::vector<double> trajectory_row(const Loop& loop, double t, const double* X, const Sample& s) {
  const int n = loop.n(), p = loop.p();
  std::vector<double> r{t, X[0], s.yr[0], s.e, s.u};
  r.insert(r.end(), X, X + n + p);
  r.insert(r.end(), s.z.begin(), s.z.end());
  r.push_back(s.V), r.push_back(X[n + p]);
  r.insert(r.end(), s.yr.begin() + 1, s.yr.end());
  return r;
}

namespace {

// NaN (never computed) as null.
ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json named(const std::vector<std::string>& names, const std::vector<double>& v) {
  ordered_json j = ordered_json::object();
  for (std::size_t k = 0; k < names.size() && k < v.size(); ++k) j[names[k]] = number(v[k]);
  return j;
}

ordered_json settings(const Loop& loop, const RunSettings& rs, const RunInfo& info) {
  const Problem& pb = loop.problem();
  ordered_json j;
  j["theta"] = named(pb.theta, loop.theta());
  j["reference"] = loop.reference().text();
  j["c"] = loop.gains().c;
  if (pb.damping) j["kappa"] = loop.gains().kappa;
  j["Gamma"] = loop.gains().Gamma;
  j["x0"] = named(pb.states, info.x0);
  j["theta_hat0"] = named(pb.theta, info.theta_hat0);
  j["integrator"] = method_name(rs.integ.method);
  j["t_end"] = rs.integ.t_end, j["sample"] = rs.integ.sample;
  if (rs.integ.method == Method::RK4) j["dt"] = rs.integ.dt;
  else j["rtol"] = rs.integ.rtol, j["atol"] = rs.integ.atol;
  j["bound"] = rs.bound, j["v_tol"] = rs.v_tol;
  j["max_steps"] = rs.integ.max_steps, j["max_wall"] = rs.integ.max_wall;
  return j;
}

// Spec section 3 along the run, judged against the integrator's tolerance (identity.hpp).
ordered_json identity(const Problem& pb, const RunStats& st) {
  const bool judged = !std::isnan(st.identity_tolerance);
  return {{"equation", pb.damping ? "V(t) - V(0) + Q(t) <= 0" : "V(t) - V(0) + Q(t) = 0"},
          {"error", judged ? ordered_json(st.max_identity_error) : ordered_json(nullptr)},
          {"tolerance", judged && !std::isfinite(st.identity_tolerance) ? ordered_json("not finite") : number(st.identity_tolerance)},
          {"holds", judged ? ordered_json(st.identity_holds) : ordered_json(nullptr)}};
}

}  // namespace

ordered_json summary(const Loop& loop, const RunSettings& rs, const RunStats& st, const RunInfo& info) {
  const Problem& pb = loop.problem();
  ordered_json j;
  j["command"] = info.command;
  j["problem"] = info.problem_file, j["name"] = pb.name, j["n"] = pb.n(), j["p"] = pb.p(), j["damping"] = pb.damping;
  j["controller"] = info.controller, j["law"] = info.law, j["plant"] = info.plant;
  j["settings"] = settings(loop, rs, info);
  j["status"] = status_name(st.status);
  if (!st.message.empty()) j["message"] = st.message;
  const IntegrationResult& ir = st.integration;
  j["run"] = {{"t_reached", st.t_reached}, {"steps", st.escaped ? ordered_json(nullptr) : ordered_json(st.steps)}, {"evaluations", st.evaluations},
              {"used", method_name(ir.used)}, {"rosenbrock_steps", ir.stiff_steps},
              {"switch", ir.t_switch < 0 ? ordered_json(nullptr) : ordered_json(ir.t_switch)},
              {"wall_seconds", info.wall_seconds}};
  j["tracking"] = {{"t_transient", st.transient}, {"max_abs_e_after_transient", number(st.max_e_after)},
                   {"final_abs_e", number(st.final_e)}, {"max_abs_e", st.max_e}, {"max_abs_u", st.max_u}};
  j["lyapunov"] = {{"V0", number(st.V0)}, {"V_end", number(st.V_end)}, {"max_rise", st.max_V_rise},
                   {"non_increasing", st.V_non_increasing},
                   {"identity", identity(pb, st)}};
  j["theta_hat"] = {{"max_abs", st.max_theta_hat}, {"end", named(pb.theta, st.theta_hat_end)}};
  return j;
}

}  // namespace tfgen::rt::strict

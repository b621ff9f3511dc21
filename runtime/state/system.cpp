#include "state/system.hpp"

#include "sim/parse.hpp"

#include <fmt/format.h>

namespace tfgen::rt::state {

namespace {

constexpr std::size_t kMaxSlots = 64;  // x, u and the plant's outputs, on the stack

std::string list(const std::vector<std::string>& v) { return fmt::format("({})", fmt::join(v, ", ")); }

}  // namespace

System::System(Problem problem, Controller plant, std::optional<Controller> controller)
    : pb_(std::move(problem)), plant_(std::move(plant)), ctl_(std::move(controller)) {
  std::vector<std::string> in = pb_.states, par;
  in.insert(in.end(), pb_.inputs.begin(), pb_.inputs.end());
  for (const auto& p : pb_.parameters) par.push_back(p.name);
  if (plant_.in != in || plant_.par != par || plant_.out.size() < pb_.states.size())
    throw BadInput(fmt::format("plant {} has slots in {} par {}; problem {} needs in {} par {}", plant_.name,
                               list(plant_.in), list(plant_.par), pb_.name, list(in), list(par)));
  if (in.size() > kMaxSlots || plant_.out.size() > kMaxSlots)
    throw BadInput(fmt::format("problem {}: more than {} states and inputs", pb_.name, kMaxSlots));
  cert_.assign(plant_.out.begin() + n(), plant_.out.end());
  if (m() > 0 && !ctl_) throw BadInput(fmt::format("problem {} has inputs {}: give --controller", pb_.name, list(pb_.inputs)));
  if (m() == 0 && ctl_) throw BadInput(fmt::format("problem {} has no inputs: it runs without --controller", pb_.name));
  if (ctl_ && (ctl_->in != pb_.states || ctl_->out != pb_.inputs))
    throw BadInput(fmt::format("--controller {} has states {} and inputs {}; problem {} has {} and {}", ctl_->name,
                               list(ctl_->in), list(ctl_->out), pb_.name, list(pb_.states), list(pb_.inputs)));
  if (ctl_ && !ctl_->par.empty())
    throw BadInput(fmt::format("--controller {} reads parameters {}: a state feedback u(x) reads none", ctl_->name,
                               list(ctl_->par)));
}

void System::input(const double* x, double* u) const {
  if (ctl_) ctl_->eval(x, nullptr, u);
}

void System::rhs(const double* x, const double* p, double* dx) const {
  double in[kMaxSlots] = {}, out[kMaxSlots];
  const int n = this->n();
  for (int i = 0; i < n; ++i) in[i] = x[i];
  input(x, in + n);
  plant_.eval(in, p, out);
  for (int i = 0; i < n; ++i) dx[i] = out[i];
}

void System::observe(const double* x, const double* p, double* u, double* dx, double* cert) const {
  double in[kMaxSlots] = {}, out[kMaxSlots];
  const int n = this->n(), m = this->m();
  for (int i = 0; i < n; ++i) in[i] = x[i];
  input(x, in + n);
  plant_.eval(in, p, out);
  for (int k = 0; k < m; ++k) u[k] = in[n + k];
  for (int i = 0; i < n; ++i) dx[i] = out[i];
  for (std::size_t c = 0; c < cert_.size(); ++c) cert[c] = out[n + static_cast<int>(c)];
}

}  // namespace tfgen::rt::state

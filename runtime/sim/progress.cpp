#include "sim/progress.hpp"

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace tfgen::rt {

bool progress_terminal() { return isatty(fileno(stderr)) != 0; }

Progress::Progress(bool enabled, std::string label, double t_end)
    : enabled_(enabled), label_(std::move(label)), t_end_(t_end), delay_(2.0),
      start_(std::chrono::steady_clock::now()), last_(start_) {
  if (const char* d = std::getenv("TFSIM_PROGRESS_DELAY")) delay_ = std::atof(d);
}

Progress::~Progress() {
  if (shown_) std::fprintf(stderr, "\r\033[K");
}

bool Progress::due() {
  if (!enabled_) return false;
  const auto now = std::chrono::steady_clock::now();
  const double since_start = std::chrono::duration<double>(now - start_).count();
  if (since_start < delay_ || (shown_ && std::chrono::duration<double>(now - last_).count() < 0.5)) return false;
  last_ = now;
  shown_ = true;
  return true;
}

void Progress::operator()(double t, long long steps, double h) {
  if (!due()) return;
  std::fprintf(stderr, "\r\033[K%s: t = %.4g of %.4g s, %lld steps, step %.3g s, %.0f s so far", label_.c_str(), t,
               t_end_, steps, h, std::chrono::duration<double>(last_ - start_).count());
  std::fflush(stderr);
}

void Progress::items(long long done, long long total, const char* what) {
  if (!due()) return;
  std::fprintf(stderr, "\r\033[K%s: %lld of %lld %s, %.0f s so far", label_.c_str(), done, total, what,
               std::chrono::duration<double>(last_ - start_).count());
  std::fflush(stderr);
}

void Progress::note(const std::string& what) {
  if (!due()) return;
  std::fprintf(stderr, "\r\033[K%s: %s, %.0f s so far", label_.c_str(), what.c_str(),
               std::chrono::duration<double>(last_ - start_).count());
  std::fflush(stderr);
}

}  // namespace tfgen::rt

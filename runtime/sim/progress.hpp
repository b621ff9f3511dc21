// A progress line on the terminal for long runs: simulated time, steps and
// step size (or cases done, for sweeps), rewritten in place on stderr. Silent when stderr is not a
// terminal, with --quiet, and for runs shorter than a few seconds.
#pragma once

#include <chrono>
#include <string>

namespace tfgen::rt {

class Progress {
 public:
  // `label`: what is running (the output directory). The line appears after
  // `delay` seconds (default 2, or $TFSIM_PROGRESS_DELAY) and is refreshed
  // every 0.5 s.
  Progress(bool enabled, std::string label, double t_end);
  ~Progress();  // clears the line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void operator()(double t, long long steps, double h);
  // For sweeps: "LABEL: 37 of 200 cases, 12 s so far".
  void items(long long done, long long total, const char* what);
  // Anything else: "LABEL: WHAT, 12 s so far" (the compiler at work).
  void note(const std::string& what);
  bool enabled() const { return enabled_; }

 private:
  bool enabled_;
  std::string label_;
  double t_end_, delay_;
  bool due();  // past the delay and 0.5 s since the last line
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

// Whether progress lines may be shown: stderr is a terminal.
bool progress_terminal();

}  // namespace tfgen::rt

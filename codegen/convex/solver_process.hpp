// The CSDP child process (docs/convex.md "Solver"): a scratch directory
// tfgen-csdp-XXXXXX in $TMPDIR (else /tmp) removed on every exit, SIGINT,
// SIGTERM and SIGHUP included (the handler kills the child, removes the
// directory and re-raises), and a wall-clock limit enforced by killing it.
#pragma once

#include <functional>
#include <string>

namespace tfgen::convex {

// The scratch directory of one solve; removed by the destructor (and by the
// signal handler while it exists). One at a time.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct ChildExit {
  int wstatus = 0;
  bool timed_out = false;  // killed at the limit
  double seconds = 0;      // wall time of the child
};

// Forks; the child resets the signals and runs `body` (which must _exit);
// the parent waits at most `limit_s` seconds on the clock, then kills it.
ChildExit run_child_process(const std::function<void()>& body, double limit_s);

}  // namespace tfgen::convex

// The CSDP child process: scratch directory, signals, wall-clock limit.
#include "convex/solver_process.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace tfgen::convex {
namespace {

// What the signal handler needs, set before the child starts (plain memory:
// only async-signal-safe calls touch it there).
volatile sig_atomic_t g_child = 0;  // pid of the running child, 0 none
volatile sig_atomic_t g_have_dir = 0;
char g_dir[4096];
const char* const kFiles[] = {"csdp.log", "param.csdp", "result.bin"};
char g_file[3][4200];

void remove_scratch_now() {  // async-signal-safe: unlink, rmdir
  for (const auto* f : g_file) unlink(f);
  rmdir(g_dir);
}

extern "C" void on_fatal_signal(int sig) {
  const pid_t child = g_child;
  if (child > 0) {
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
  }
  if (g_have_dir) remove_scratch_now();
  signal(sig, SIG_DFL);
  raise(sig);  // delivered when the handler returns: the default action
}

const int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

void install_handlers() {
  static bool done = false;
  if (done) return;
  done = true;
  for (int sig : kSignals) {
    struct sigaction old {};
    sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // ignored by the caller (nohup): keep it so
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);
  }
}

std::string temp_root() {
  const char* t = std::getenv("TMPDIR");
  return t && *t ? t : "/tmp";
}


}  // namespace

ScratchDir::ScratchDir() {
  install_handlers();
  std::string tmpl = (std::filesystem::path(temp_root()) / "tfgen-csdp-XXXXXX").string();
  if (tmpl.size() >= sizeof g_dir - 16 || !mkdtemp(tmpl.data()))
    throw std::runtime_error("cannot create a directory for the SDP solver in " + temp_root() + " (TMPDIR)");
  path_ = tmpl;
  std::snprintf(g_dir, sizeof g_dir, "%s", path_.c_str());
  for (int k = 0; k < 3; ++k) std::snprintf(g_file[k], sizeof g_file[k], "%s/%s", path_.c_str(), kFiles[k]);
  g_have_dir = 1;
}

ScratchDir::~ScratchDir() {
  g_have_dir = 0;
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

// The child holds the write end of a pipe until it exits: the parent
// sleeps in poll() on the read end (end of file the moment the child is
// gone, whatever its exit), not in a polling loop that adds up to 20 ms to
// every solve, and kills the child when the clock reaches the limit.
ChildExit run_child_process(const std::function<void()>& body, double limit_s) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("cannot start the SDP solver (pipe failed)");
  std::fflush(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fd[0]), close(fd[1]);
    throw std::runtime_error("cannot start the SDP solver (fork failed)");
  }
  if (pid == 0) {
    close(fd[0]);
    for (int sig : kSignals) signal(sig, SIG_DFL);
    body();
    _exit(94);
  }
  close(fd[1]);
  g_child = pid;
  ChildExit out;
  for (;;) {  // the clock first: at the limit the child is killed, finished or not
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (out.seconds >= limit_s) {
      kill(pid, SIGKILL);
      out.timed_out = true;
      break;
    }
    pollfd p{fd[0], POLLIN, 0};
    const double left_ms = std::ceil((limit_s - out.seconds) * 1000);
    const int r = poll(&p, 1, static_cast<int>(std::min(left_ms, 60000.0)));
    if (r < 0 && errno != EINTR) throw std::runtime_error("cannot wait for the SDP solver (poll failed)");
    if (r > 0) break;  // end of file (or data, which the child never writes): it has exited
  }
  close(fd[0]);
  while (waitpid(pid, &out.wstatus, 0) < 0 && errno == EINTR) {}
  g_child = 0;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tfgen::convex

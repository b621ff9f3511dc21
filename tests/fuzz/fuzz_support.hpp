// What every fuzz target shares (docs/testing.md): the input as a file the
// parser reads by path, and the one rule for an outcome. A parser given
// any bytes either accepts them or refuses with the project's one-line
// error (InputError, BadInput; read_at2's "PATH:LINE: message"); a crash,
// a sanitizer report, another exception type, a message that is empty or
// more than one line, or a hang is a finding (abort: libFuzzer keeps the
// input as crash-*).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace tfgen_fuzz {

// A directory of this process under $TMPDIR, made once, removed at exit.
inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    const char* t = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(t && *t ? t : "/tmp") / ("tfgen-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] { std::error_code ec; std::filesystem::remove_all(work_dir(), ec); });
    return d;
  }();
  return dir;
}

// The bytes written to work_dir()/NAME; returns the path.
inline std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::filesystem::path p = work_dir() / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p.string();
}

[[noreturn]] inline void finding(const char* what, const std::string& message) {
  std::fprintf(stderr, "tfgen fuzz finding: %s: %s\n", what, message.c_str());
  std::abort();
}

// A refusal is normal when its message is one non-empty line.
inline void refusal(const std::exception& e) {
  const std::string m = e.what();
  if (m.empty() || m.find('\n') != std::string::npos) finding("refusal not one line", m);
}

}  // namespace tfgen_fuzz

// run(f): f() on the input; the refusals of type R are normal outcomes,
// every other exception is a finding.
#define TFGEN_FUZZ_RUN(R, body)                                               \
  try {                                                                       \
    body;                                                                     \
  } catch (const R& e) {                                                      \
    tfgen_fuzz::refusal(e);                                                   \
  } catch (const std::exception& e) {                                         \
    tfgen_fuzz::finding("unexpected exception", e.what());                    \
  } catch (...) {                                                             \
    tfgen_fuzz::finding("unexpected exception", "not a std::exception");     \
  }

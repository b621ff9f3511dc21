// What a certifying command proved: one verdict model for tfgen lmi, sos,
// --check, --certificate, analyze (and every certifying command after them).
// docs/convex.md "Verdicts and exit codes".
//
//   certified        exact, with every hypothesis of the theorem checked exactly   exit 0
//   refuted          a counterexample (or an infeasibility certificate) checked
//                    exactly                                                       exit 1
//   bad input        one line naming the file, key or option; nothing written      exit 2
//   not established  numerical only, solver stalled or out of time, nothing found:
//                    the message says what was tried, never "does not exist"       exit 3
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace tfgen {

enum class Verdict { Certified, Refuted, NotEstablished };

constexpr int kExitCertified = 0;
constexpr int kExitRefuted = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitNotEstablished = 3;

constexpr int exit_code(Verdict v) {
  return v == Verdict::Certified ? kExitCertified : v == Verdict::Refuted ? kExitRefuted : kExitNotEstablished;
}

constexpr const char* verdict_word(Verdict v) {
  return v == Verdict::Certified ? "certified" : v == Verdict::Refuted ? "refuted" : "not established";
}

// Ends a command with a verdict other than certified; what() is the one line
// printed after "tfgen: refuted: " or "tfgen: not established: ".
struct VerdictError : std::runtime_error {
  Verdict verdict;
  VerdictError(Verdict v, const std::string& what) : std::runtime_error(what), verdict(v) {}
};

// The well-posed problem was tried and nothing was proved either way.
struct NotEstablished : VerdictError {
  explicit NotEstablished(const std::string& what) : VerdictError(Verdict::NotEstablished, what) {}
};

// Disproved: a counterexample or a dual certificate, checked exactly.
struct Refuted : VerdictError {
  explicit Refuted(const std::string& what) : VerdictError(Verdict::Refuted, what) {}
};

// Runs a certifying command and maps how it ends to its line and exit code:
// a VerdictError to "tfgen: refuted: ..." / "tfgen: not established: ...",
// any other exception to "tfgen: error: ..." (bad input, exit 2).
template <class Command>
int run_with_verdict(Command&& command) {
  try {
    return command();
  } catch (const VerdictError& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "tfgen: %s: %s\n", verdict_word(e.verdict), e.what());
    return exit_code(e.verdict);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "tfgen: error: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace tfgen

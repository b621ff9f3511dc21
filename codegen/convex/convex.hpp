// Entry point of the convex-synthesis subcommands: tfgen lmi | sos.
#pragma once

#include "emit/verdict.hpp"

namespace tfgen::convex {

// The verdicts (emit/verdict.hpp): NotEstablished (exit 3), Refuted (exit 1).
using tfgen::NotEstablished;
using tfgen::Refuted;
using tfgen::VerdictError;

int main(int argc, char** argv);

}  // namespace tfgen::convex

#!/bin/sh
# Stand-in C++ compiler for runtime_compile_test: records one line per call in
# $FAKE_CXX_LOG, then runs the real compiler ($REAL_CXX, default c++).
echo "$*" >> "${FAKE_CXX_LOG:-/dev/null}"
exec "${REAL_CXX:-c++}" "$@"

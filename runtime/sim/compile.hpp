// Compiling a generated controller header into a shared object at run time,
// loading it with dlopen, and caching the result by content hash so that a
// second load of the same header (same compiler and flags) does not run the
// compiler again.
#pragma once

#include "sim/controller.hpp"

#include <string>
#include <vector>

namespace tfgen::rt {

struct CompileOptions {
  std::string cache_dir;  // empty: default_cache_dir()
  std::string cxx;        // empty: $TFGEN_CXX, else $CXX, else clang++ when on $PATH, else "c++"
  std::vector<std::string> flags{"-O2"};
  bool progress = false;  // a progress line while the compiler runs (on a terminal only: sim/progress.hpp)
};

struct LoadResult {
  Controller controller;
  std::string so_path;         // the cached shared object
  std::string key;             // hex content hash
  bool cache_hit = false;      // true: the compiler was not run
  double compile_seconds = 0;  // 0 on a cache hit
  std::string compile_command;  // the compiler and flags that built so_path (hashed into key)
};

// $TFGEN_CACHE_DIR, else $XDG_CACHE_HOME/tfgen, else $HOME/.cache/tfgen,
// else /tmp/tfgen-cache.
std::string default_cache_dir();

// Compiles (or finds in the cache) and loads the generated header in
// header_path: any eval(in, par, out) with N_IN, N_PAR, N_OUT and the slot
// names (a controller of any front end, or the plant of `tfsim state`);
// n, m, rho, q are read too when the header declares RHO (the
// tuning-functions contract), else 0.
// The cache entry is <cache_dir>/<key>/ holding NAME.so, a copy of the
// header, the shim translation unit and compile.log. Throws
// std::runtime_error with a one-line message on any failure.
LoadResult load_controller(const std::string& header_path, const CompileOptions& opt = {});

}  // namespace tfgen::rt

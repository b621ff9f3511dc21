// The C interface of the Python package (python/tfgen/_native.py, ctypes):
// a controller compiled and loaded through the runtime's compile cache
// (sim/compile.hpp: the generic shim of any header with N_IN, N_PAR, N_OUT)
// and its eval / jacobian looped over N points here, in C++.
// Every function that can fail returns 0 on success, else 1 with a one-line
// message in err (at most errlen bytes, NUL-terminated).
#include "sim/compile.hpp"
#include "sim/manifest.hpp"
#include "sim/parse.hpp"

#include <algorithm>
#include <cstring>
#include <exception>
#include <string>

#define API extern "C" __attribute__((visibility("default")))

namespace {

using tfgen::rt::LoadResult;

int fail(const std::exception& e, char* err, int errlen) {
  if (errlen > 0) {
    const std::string msg = tfgen::rt::one_line(e.what());
    const std::size_t k = std::min(msg.size(), static_cast<std::size_t>(errlen - 1));
    std::memcpy(err, msg.data(), k);
    err[k] = '\0';
  }
  return 1;
}

const tfgen::rt::Controller& ctl(const void* h) { return static_cast<const LoadResult*>(h)->controller; }

}  // namespace

// Compiles (or finds in the cache) and loads `header`, once the manifest
// NAME.json beside it is found to describe the same controller (sim/manifest.hpp). cache_dir, cxx: "" for the runtime's defaults.
// The handle lives as long as the process (the shared object is never closed).
API int tfgen_py_load(const char* header, const char* cache_dir, const char* cxx, void** handle,
                      char* err, int errlen) {
  try {
    tfgen::rt::check_header_manifest(header, tfgen::rt::read_manifest(header), "header");
    tfgen::rt::CompileOptions opt;
    opt.cache_dir = cache_dir;
    opt.cxx = cxx;
    *handle = new LoadResult(tfgen::rt::load_controller(header, opt));
    return 0;
  } catch (const std::exception& e) {
    return fail(e, err, errlen);
  }
}

// s = {N_IN, N_PAR, N_OUT, has jacobian, cache hit, n, m, rho, q}.
API void tfgen_py_sizes(const void* h, int* s) {
  const auto& c = ctl(h);
  const int v[9] = {static_cast<int>(c.in.size()), static_cast<int>(c.par.size()), static_cast<int>(c.out.size()),
                    c.jacobian != nullptr, static_cast<const LoadResult*>(h)->cache_hit, c.n, c.m, c.rho, c.q};
  std::copy(v, v + 9, s);
}

// Slot name i of `which` (0 in, 1 par, 2 out).
API const char* tfgen_py_slot(const void* h, int which, int i) {
  const auto& c = ctl(h);
  const auto& v = which == 0 ? c.in : which == 1 ? c.par : c.out;
  return v.at(static_cast<std::size_t>(i)).c_str();
}

// 0 the controller's name, 1 the cached shared object, 2 the cache key, 3 the compile command.
API const char* tfgen_py_info(const void* h, int which) {
  const auto* r = static_cast<const LoadResult*>(h);
  return which == 0 ? r->controller.name.c_str() : which == 1 ? r->so_path.c_str()
                    : which == 2 ? r->key.c_str() : r->compile_command.c_str();
}

// out[p] = eval(x[p], par[p or 0]) for p < n: x is n x N_IN, par par_rows x
// N_PAR (par_rows 1: the same parameters for every point), out n x N_OUT,
// all row-major doubles.
API void tfgen_py_eval(const void* h, const double* x, const double* par, long long par_rows, long long n, double* out) {
  const auto& c = ctl(h);
  const long long ni = static_cast<long long>(c.in.size()), np = static_cast<long long>(c.par.size()),
                  no = static_cast<long long>(c.out.size());
  const long long ps = par_rows == 1 ? 0 : np;
  for (long long p = 0; p < n; ++p) c.eval(x + p * ni, par + p * ps, out + p * no);
}

// jac[p] = d out / d in at (x[p], par[p or 0]): n x N_OUT x N_IN, row-major;
// the entries the header does not assign (structural zeros) are 0.
API void tfgen_py_jacobian(const void* h, const double* x, const double* par, long long par_rows, long long n,
                           double* jac) {
  const auto& c = ctl(h);
  const long long ni = static_cast<long long>(c.in.size()), np = static_cast<long long>(c.par.size()),
                  nj = ni * static_cast<long long>(c.out.size());
  const long long ps = par_rows == 1 ? 0 : np;
  std::fill(jac, jac + n * nj, 0.0);
  for (long long p = 0; p < n; ++p) c.jacobian(x + p * ni, par + p * ps, jac + p * nj);
}

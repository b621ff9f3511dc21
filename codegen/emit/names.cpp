#include "emit/names.hpp"

#include "emit/numbers.hpp"

#include <algorithm>
#include <cctype>
#include <set>

namespace tfgen {
namespace {

using Words = std::set<std::string>;

// C++20 keywords (a superset of C++17's) and the C99/C11 ones C++ lacks (the
// _Bool, _Complex, ... spellings are reserved identifiers anyway).
const Words& keywords() {
  static const Words w = {
      "alignas", "alignof", "asm", "auto", "bool", "break", "case", "catch", "char", "char8_t", "char16_t",
      "char32_t", "class", "concept", "const", "consteval", "constexpr", "constinit", "const_cast", "continue",
      "co_await", "co_return", "co_yield", "decltype", "default", "delete", "do", "double", "dynamic_cast",
      "else", "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto", "if",
      "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "nullptr", "operator", "private",
      "protected", "public", "register", "reinterpret_cast", "requires", "return", "short", "signed",
      "sizeof", "static", "static_assert", "static_cast", "struct", "switch", "template", "this",
      "thread_local", "throw", "true", "try", "typedef", "typeid", "typename", "union", "unsigned", "using",
      "virtual", "void", "volatile", "wchar_t", "while", "restrict", "final", "override", "import", "module"};
  return w;
}

const Words& alternative_tokens() {
  static const Words w = {"and", "and_eq", "bitand", "bitor", "compl", "not", "not_eq", "or", "or_eq", "xor", "xor_eq"};
  return w;
}

// The functions of <math.h> (C99 and glibc's) the generated code may call,
// each with the suffixes of its float, long double and _FloatN variants.
Words math_functions() {
  Words w;
  for (const char* f :
       {"acos", "asin", "atan", "atan2", "cos", "sin", "tan", "acosh", "asinh", "atanh", "cosh", "sinh", "tanh",
        "exp", "exp2", "expm1", "exp10", "frexp", "ilogb", "llogb", "ldexp", "log", "log10", "log1p", "log2",
        "logb", "modf", "scalbn", "scalbln", "scalb", "cbrt", "fabs", "hypot", "pow", "pow10", "sqrt", "erf",
        "erfc", "lgamma", "lgamma_r", "tgamma", "gamma", "ceil", "floor", "nearbyint", "rint", "lrint", "llrint",
        "round", "roundeven", "lround", "llround", "trunc", "fmod", "remainder", "remquo", "copysign", "nan",
        "nextafter", "nexttoward", "nextup", "nextdown", "fdim", "fmax", "fmin", "fmaxmag", "fminmag",
        "fmaximum", "fminimum", "fmaximum_num", "fminimum_num", "fmaximum_mag", "fminimum_mag",
        "fmaximum_mag_num", "fminimum_mag_num", "fma", "j0", "j1", "jn", "y0", "y1", "yn", "drem", "significand",
        "finite", "isinf", "isnan", "sincos", "fpclassify", "isfinite", "isnormal", "signbit", "isgreater",
        "isgreaterequal", "isless", "islessequal", "islessgreater", "isunordered", "issignaling", "iszero",
        "iscanonical", "iseqsig", "issubnormal", "canonicalize", "fromfp", "fromfpx", "ufromfp", "ufromfpx",
        "getpayload", "setpayload", "setpayloadsig", "totalorder", "totalordermag", "fadd", "fsub", "fmul",
        "fdiv", "ffma", "fsqrt", "dadd", "dsub", "dmul", "ddiv", "dfma", "dsqrt"})
    for (const char* suffix : {"", "f", "l", "f32", "f64", "f128", "f32x", "f64x"}) w.insert(std::string(f) + suffix);
  return w;
}

// What <cmath> / <math.h> bring to file scope besides the functions in glibc
// and libstdc++ (<stdlib.h>, <sys/types.h>): functions, types and macros,
// main, std, and the compiler's predefined linux, unix, i386.
const Words& library_names() {
  static const Words w = [] {
    Words v = math_functions();
    for (const char* s :
         {"std", "main", "linux", "unix", "i386", "signgam", "float_t", "double_t",
          // <math.h> macros
          "INFINITY", "NAN", "SNAN", "SNANF", "SNANL", "HUGE", "HUGE_VAL", "HUGE_VALF", "HUGE_VALL", "MAXFLOAT",
          "FP_NAN", "FP_INFINITE", "FP_ZERO", "FP_SUBNORMAL", "FP_NORMAL", "FP_ILOGB0", "FP_ILOGBNAN",
          "FP_LLOGB0", "FP_LLOGBNAN", "FP_FAST_FMA", "FP_FAST_FMAF", "FP_FAST_FMAL", "FP_INT_UPWARD",
          "FP_INT_DOWNWARD", "FP_INT_TOWARDZERO", "FP_INT_TONEARESTFROMZERO", "FP_INT_TONEAREST", "MATH_ERRNO",
          "MATH_ERREXCEPT", "math_errhandling", "NULL", "EXIT_SUCCESS", "EXIT_FAILURE", "RAND_MAX", "MB_CUR_MAX",
          "BIG_ENDIAN", "LITTLE_ENDIAN", "PDP_ENDIAN", "BYTE_ORDER", "alloca",
          // <stdlib.h>
          "abort", "abs", "labs", "llabs", "atexit", "at_quick_exit", "atof", "atoi", "atol", "atoll",
          "aligned_alloc", "bsearch", "calloc", "div", "ldiv", "lldiv", "div_t", "ldiv_t", "lldiv_t", "exit",
          "quick_exit", "free", "getenv", "secure_getenv", "malloc", "realloc", "reallocarray", "valloc",
          "posix_memalign", "mblen", "mbstowcs", "mbtowc", "wcstombs", "wctomb", "qsort", "qsort_r", "rand",
          "rand_r", "srand", "random", "srandom", "initstate", "setstate", "drand48", "erand48", "lrand48",
          "nrand48", "mrand48", "jrand48", "srand48", "seed48", "lcong48", "strtod", "strtof", "strtold",
          "strtol", "strtoll", "strtoul", "strtoull", "strtoq", "strtouq", "strfromd", "strfromf", "strfroml",
          "system", "setenv", "unsetenv", "putenv", "clearenv", "mkstemp", "mkstemps", "mkostemp", "mkostemps",
          "mkdtemp", "mktemp", "realpath", "canonicalize_file_name", "ecvt", "fcvt", "gcvt", "qecvt", "qfcvt",
          "qgcvt", "a64l", "l64a", "rpmatch", "getloadavg", "getsubopt", "grantpt", "unlockpt", "ptsname",
          "posix_openpt", "getpt", "on_exit", "arc4random", "select", "pselect",
          // <sys/types.h>, <stdint.h>
          "size_t", "ssize_t", "int8_t", "int16_t", "int32_t", "int64_t", "uint", "ushort", "ulong", "u_int",
          "u_char", "u_short", "u_long", "quad_t", "u_quad_t", "pid_t", "uid_t", "gid_t", "id_t", "off_t",
          "mode_t", "dev_t", "ino_t", "nlink_t", "key_t", "time_t", "clock_t", "timer_t", "clockid_t",
          "suseconds_t", "useconds_t", "blksize_t", "blkcnt_t", "fd_set", "fd_mask", "sigset_t", "timespec",
          "timeval", "locale_t", "caddr_t", "daddr_t", "loff_t", "register_t"})
      v.insert(s);
    // The mathematical constants M_PI, M_E, ... and their typed variants.
    for (const char* c : {"M_E", "M_LOG2E", "M_LOG10E", "M_LN2", "M_LN10", "M_PI", "M_PI_2", "M_PI_4", "M_1_PI",
                          "M_2_PI", "M_2_SQRTPI", "M_SQRT2", "M_SQRT1_2"})
      for (const char* suffix : {"", "f", "l", "f32", "f64", "f128", "f32x", "f64x"}) v.insert(std::string(c) + suffix);
    return v;
  }();
  return w;
}

// What the expression parser (GiNaC) reads as a function or a constant.
const Words& parser_names() {
  static const Words w = {"Pi", "Euler", "Catalan", "I", "abs", "step", "csgn", "conjugate", "real_part",
                          "imag_part", "factorial", "binomial", "Order", "zeta", "psi", "beta", "eta", "Li",
                          "Li2", "H", "G", "S", "lsolve", "zetaderiv"};
  return w;
}

// The identifiers of the generated function and its templates.
const Words& generated_names() {
  static const Words w = {"in", "par", "out", "jac", "mid", "eval", "jacobian", "N", "P", "N_IN", "N_PAR", "N_OUT",
                          "IN_NAMES", "PAR_NAMES", "OUT_NAMES"};
  return w;
}

// MATLAB and Octave keywords: a function of that name cannot be called.
const Words& matlab_keywords() {
  static const Words w = {
      "break", "case", "catch", "classdef", "continue", "else", "elseif", "end", "for", "function", "global",
      "if", "otherwise", "parfor", "persistent", "return", "spmd", "switch", "try", "while", "do", "until",
      "unwind_protect", "unwind_protect_cleanup", "end_try_catch", "end_unwind_protect", "endfor",
      "endfunction", "endif", "endswitch", "endwhile", "endparfor", "endspmd", "endclassdef", "endenumeration",
      "endevents", "endmethods", "endproperties", "enumeration", "events", "methods", "properties", "arguments"};
  return w;
}

// Builtins of MATLAB/Octave a function NAME would shadow (the gateway and
// NAME_slots.m, and every script on the path, call them).
const Words& matlab_builtins() {
  static const Words w = {
      "disp", "display", "size", "numel", "length", "ndims", "zeros", "ones", "eye", "rand", "randn", "error",
      "warning", "i", "j", "pi", "e", "eps", "Inf", "inf", "NaN", "nan", "NA", "ans", "true", "false", "double",
      "single", "logical", "char", "cell", "struct", "class", "isa", "isempty", "isfield", "isnumeric",
      "isreal", "isvector", "iscell", "ischar", "exist", "feval", "eval", "evalin", "assert", "nargin",
      "nargout", "varargin", "varargout", "narginchk", "nargchk", "inputname", "print_usage", "fprintf",
      "printf", "sprintf", "num2str", "str2num", "str2double", "strcat", "mat2str", "sum", "prod", "max", "min",
      "abs", "sqrt", "exp", "log", "sin", "cos", "tan", "norm", "any", "all", "find", "numfields", "fieldnames",
      "cellfun", "arrayfun", "reshape", "repmat", "cat", "horzcat", "vertcat", "mex", "mkoctfile", "load",
      "save", "clear", "who", "whos", "help", "doc", "which", "path", "addpath", "rmpath", "pwd", "cd", "ls",
      "dir", "exit", "quit", "keyboard", "input", "pause", "tic", "toc", "clock", "version", "plot", "figure",
      "hold", "axis", "xlabel", "ylabel", "title", "legend", "ode45", "ode23", "lsode", "int2str", "floor",
      "ceil", "round", "fix", "mod", "rem", "real", "imag", "conj", "inv", "det", "trace", "transpose", "norm",
      "linspace", "colon", "end", "numel", "nnz", "isequal", "strcmp", "regexp", "containers", "func2str",
      "str2func", "deal", "builtin", "rethrow", "lasterr", "MException", "try", "format", "more", "source",
      "run", "test", "demo", "example"};
  return w;
}

bool c_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// t0, t1, ...: the temporaries of the generated function's body.
bool temporary(const std::string& s) {
  return s.size() > 1 && s[0] == 't' &&
         std::all_of(s.begin() + 1, s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

std::string reserved(const std::string& s, NameRole role) {
  if (s.find("__") != std::string::npos) return "is reserved (a double underscore is reserved to the implementation)";
  if (s[0] == '_' && s.size() > 1 && std::isupper(static_cast<unsigned char>(s[1])))
    return "is reserved (an underscore and a capital letter are reserved to the implementation)";
  if (s[0] == '_' && role == NameRole::Controller)
    return "is reserved (a leading underscore is reserved at file scope, where the controller's name is)";
  return "";
}

std::string matlab_refusal(const std::string& s) {
  if (matlab_keywords().count(s)) return "is a MATLAB/Octave keyword (--lang mex: the function could not be called)";
  if (matlab_builtins().count(s))
    return "is a MATLAB/Octave builtin (--lang mex: the function would shadow it)";
  if (s.size() > 63) return "is longer than 63 characters (--lang mex: MATLAB's longest function name)";
  return "";
}

}  // namespace

std::string name_refusal(const std::string& s, NameRole role, bool mex) {
  if (!c_identifier(s)) return "is not a C identifier (letters, digits and _, not starting with a digit)";
  if (std::string why = reserved(s, role); !why.empty()) return why;
  if (keywords().count(s)) return "is a C/C++ keyword (the generated code would not compile)";
  if (alternative_tokens().count(s)) return "is a C/C++ keyword (an alternative token: the generated code would not compile)";
  if (library_names().count(s))
    return "is std or a name <cmath>/<math.h> or the compiler declares (the generated code includes and calls them)";
  if (role != NameRole::Controller) {
    if (parser_names().count(s)) return "is a function or constant of the expression parser (Pi, I, step, ...)";
    if (generated_names().count(s)) return "is an identifier of the generated function (in, par, out, jac, eval, ...)";
    if (role == NameRole::Local && temporary(s))
      return "is a temporary of the generated function (t0, t1, ...)";
  }
  return mex && role == NameRole::Controller ? matlab_refusal(s) : "";
}

void check_name(const std::string& key, const std::string& name, NameRole role, bool mex) {
  const std::string why = name_refusal(name, role, mex);
  if (why.empty()) return;
  throw InputError(key + (key.rfind("--", 0) == 0 ? " '" : ": '") + name + "' " + why);
}

}  // namespace tfgen

// Run-time compilation of generated headers (runtime/sim/compile.hpp): the
// content-hash cache, equality with the statically linked controller (eval,
// and jacobian for a header generated with --jacobian), and the error
// messages.
#include "rt_jac.hpp"  // tfgen_add_controller(rt_jac N 3 RHO 3 KNOWN a0=0 JACOBIAN)
#include "sim/compile.hpp"
#include "tf_n3_m0_a0.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using tfgen::rt::CompileOptions;
using tfgen::rt::Controller;
using tfgen::rt::load_controller;

namespace {

const std::string kHeader = TFGEN_SOURCE_DIR "/generated/tf_n3_m0_a0.hpp";

// A fresh temporary directory, removed with everything in it at scope exit.
struct TempDir {
  fs::path path;
  TempDir() {
    static int count = 0;
    std::random_device rd;
    path = fs::temp_directory_path() / ("tfgen_rt_test_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(count++) + "_" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

long lines_in(const fs::path& p) {
  const std::string s = read_text(p);
  return static_cast<long>(std::count(s.begin(), s.end(), '\n'));
}

// Options compiling through the logging wrapper into a fresh cache dir.
CompileOptions wrapped(const TempDir& cache) {
  CompileOptions o;
  o.cache_dir = cache.path.string();
  o.cxx = TFGEN_TEST_CXX_WRAPPER;
  return o;
}

// The message of the runtime_error f throws, or "" when it throws none.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// Test gains: k = 12, 48, 64, c = d = gamma = 0.5, Gamma = 0.5 I, sgn_b = 1.
std::vector<double> params(const Controller& c) {
  std::vector<double> p(c.par.size(), 0.0);
  const double k[] = {12, 48, 64};
  for (int i = 1; i <= 3; ++i) {
    const std::string s = "[" + std::to_string(i) + "]";
    p[c.par_slot("k" + s)] = k[i - 1];
    p[c.par_slot("c" + s)] = p[c.par_slot("d" + s)] = 0.5;
    p[c.par_slot("Gamma" + s + s)] = 0.5;
  }
  p[c.par_slot("gamma")] = 0.5;
  p[c.par_slot("sgn_b")] = 1;
  return p;
}

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

}  // namespace

TEST_CASE("compiled controllers are cached by content", "[runtime][compile]") {
  TempDir cache, work;
  const fs::path log = work.path / "cxx.log";
  ::setenv("FAKE_CXX_LOG", log.c_str(), 1);
  const CompileOptions opt = wrapped(cache);

  const auto first = load_controller(kHeader, opt);
  CHECK_FALSE(first.cache_hit);
  CHECK(first.compile_seconds > 0);
  CHECK(fs::exists(first.so_path));
  CHECK(first.so_path == (cache.path / first.key / "tf_n3_m0_a0.so").string());
  CHECK(lines_in(log) == 1);

  const auto second = load_controller(kHeader, opt);
  CHECK(second.cache_hit);
  CHECK(second.compile_seconds == 0);
  CHECK(second.key == first.key);
  CHECK(second.so_path == first.so_path);
  CHECK(lines_in(log) == 1);

  // One changed byte in a comment: a new key, compiled again.
  std::string text = read_text(kHeader);
  const auto at = text.find("Do not edit.");
  REQUIRE(at != std::string::npos);
  text[at + 11] = '!';
  const fs::path changed = work.path / "tf_n3_m0_a0.hpp";
  write_text(changed, text);
  const auto third = load_controller(changed.string(), opt);
  CHECK_FALSE(third.cache_hit);
  CHECK(third.key != first.key);
  CHECK(lines_in(log) == 2);
  CHECK(third.controller.eval != nullptr);
}

TEST_CASE("a loaded controller equals the linked one bitwise", "[runtime][compile]") {
  TempDir cache, work;
  ::setenv("FAKE_CXX_LOG", (work.path / "cxx.log").c_str(), 1);
  const Controller got = load_controller(kHeader, wrapped(cache)).controller;
  const Controller want = TFGEN_LINKED_CONTROLLER(tf_n3_m0_a0);

  CHECK(got.name == want.name);
  CHECK(got.n == want.n);
  CHECK(got.m == want.m);
  CHECK(got.rho == want.rho);
  CHECK(got.q == want.q);
  CHECK(got.in == want.in);
  CHECK(got.par == want.par);
  CHECK(got.out == want.out);
  CHECK(got.in_slot("rho_hat") == 14);
  CHECK(got.find_in("nope") == -1);
  CHECK(error_of([&] { got.out_slot("nope"); }) ==
        "controller tf_n3_m0_a0 has no output slot 'nope'");

  // Both sides are compiled without -ffast-math for x86-64 SSE2, so the
  // outputs must agree to the last bit.
  const std::vector<double> par = params(got);
  const int rho_hat = got.in_slot("rho_hat");
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> x(-2, 2), r(0.5, 2);
  for (int point = 0; point < 50; ++point) {
    std::vector<double> in(got.in.size());
    for (double& v : in) v = x(rng);
    in[rho_hat] = r(rng);
    std::vector<double> a(got.out.size()), b(want.out.size());
    got.eval(in.data(), par.data(), a.data());
    want.eval(in.data(), par.data(), b.data());
    for (std::size_t k = 0; k < a.size(); ++k) {
      INFO("point " << point << ", " << got.out[k] << ": " << a[k] << " vs " << b[k]);
      CHECK(bits(a[k]) == bits(b[k]));
    }
  }
}

TEST_CASE("a header with jacobian(): the loaded one equals the linked one bitwise; without, null", "[runtime][compile]") {
  TempDir cache, work;
  ::setenv("FAKE_CXX_LOG", (work.path / "cxx.log").c_str(), 1);
  const auto with = load_controller(TFGEN_JACOBIAN_HEADER, wrapped(cache));
  const auto without = load_controller(kHeader, wrapped(cache));
  const auto shim = [&](const tfgen::rt::LoadResult& r) { return read_text(cache.path / r.key / "shim.cpp"); };
  CHECK(shim(with).find("tfgen_rt_jacobian") != std::string::npos);
  CHECK(shim(without).find("tfgen_rt_jacobian") == std::string::npos);
  CHECK(without.controller.jacobian == nullptr);
  CHECK(TFGEN_LINKED_CONTROLLER(rt_jac).jacobian == nullptr);  // the macro leaves it null
  const Controller& got = with.controller;
  REQUIRE(got.jacobian != nullptr);
  REQUIRE(got.in.size() == static_cast<std::size_t>(rt_jac::N_IN));
  REQUIRE(got.out.size() == static_cast<std::size_t>(rt_jac::N_OUT));

  const std::vector<double> par = params(got);
  std::mt19937_64 rng(20260614);
  std::uniform_real_distribution<double> x(-2, 2), r(0.5, 2);
  for (int point = 0; point < 50; ++point) {
    std::vector<double> in(got.in.size());
    for (double& v : in) v = x(rng);
    in[got.in_slot("rho_hat")] = r(rng);
    std::vector<double> a(rt_jac::N_JAC), b(rt_jac::N_JAC);
    got.jacobian(in.data(), par.data(), a.data());
    rt_jac::jacobian(in.data(), par.data(), b.data());
    for (int e = 0; e < rt_jac::N_JAC; ++e) {
      INFO("point " << point << ", d " << got.out[e / rt_jac::N_IN] << " / d " << got.in[e % rt_jac::N_IN]);
      CHECK(bits(a[e]) == bits(b[e]));
    }
  }
}

TEST_CASE("load errors are one-line runtime_errors", "[runtime][compile]") {
  TempDir cache, work;
  ::setenv("FAKE_CXX_LOG", (work.path / "cxx.log").c_str(), 1);
  const CompileOptions opt = wrapped(cache);
  auto one_line = [](const std::string& m) { return !m.empty() && m.find('\n') == std::string::npos; };

  const std::string missing = (work.path / "missing.hpp").string();
  const std::string e1 = error_of([&] { load_controller(missing, opt); });
  CHECK(one_line(e1));
  CHECK(e1 == "cannot read header " + missing);

  const fs::path plain = work.path / "plain.hpp";
  write_text(plain, "// no namespace here\nint x;\n");
  const std::string e2 = error_of([&] { load_controller(plain.string(), opt); });
  CHECK(one_line(e2));
  CHECK(e2 == plain.string() + ": no 'namespace NAME {' line");

  const fs::path bad = work.path / "bad.hpp";
  write_text(bad, "namespace bad {\nthis is not C++;\n}\n");
  const std::string e3 = error_of([&] { load_controller(bad.string(), opt); });
  CHECK(one_line(e3));
  CHECK(e3.rfind("compiler failed (exit 1), log: ", 0) == 0);
  const fs::path log = e3.substr(e3.find("log: ") + 5);
  CHECK(fs::exists(log));
  CHECK(read_text(log).find("error") != std::string::npos);
  for (const auto& f : fs::recursive_directory_iterator(cache.path)) {
    INFO(f.path());
    CHECK(f.path().filename().string().rfind("bad.so", 0) != 0);
  }
}

TEST_CASE("default cache dir follows the environment", "[runtime][compile]") {
  // Saves and restores the variables it changes.
  struct Saved {
    const char* var;
    std::string value;
    bool set;
  };
  std::vector<Saved> saved;
  for (const char* v : {"TFGEN_CACHE_DIR", "XDG_CACHE_HOME", "HOME"}) {
    const char* s = std::getenv(v);
    saved.push_back({v, s ? s : "", s != nullptr});
  }

  ::setenv("TFGEN_CACHE_DIR", "/c/tfgen", 1);
  CHECK(tfgen::rt::default_cache_dir() == "/c/tfgen");
  ::unsetenv("TFGEN_CACHE_DIR");
  ::setenv("XDG_CACHE_HOME", "/xdg", 1);
  CHECK(tfgen::rt::default_cache_dir() == "/xdg/tfgen");
  ::unsetenv("XDG_CACHE_HOME");
  ::setenv("HOME", "/home/u", 1);
  CHECK(tfgen::rt::default_cache_dir() == "/home/u/.cache/tfgen");
  ::unsetenv("HOME");
  CHECK(tfgen::rt::default_cache_dir() == "/tmp/tfgen-cache");

  for (const Saved& s : saved) {
    if (s.set)
      ::setenv(s.var, s.value.c_str(), 1);
    else
      ::unsetenv(s.var);
  }
}

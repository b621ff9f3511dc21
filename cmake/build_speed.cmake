# Build speed (docs/benchmarks.md, "The test suite and the main job").
# Included from the top-level CMakeLists.txt after the subdirectories.
#
# -DTFGEN_PCH=ON: the headers of GiNaC, Eigen, CLI11, fmt and nlohmann/json
# (and the standard headers most files use) are parsed once, into the
# precompiled header of tfgen_pch, which every C++ target of the
# subdirectories reuses. Off by default: with the unity build
# (-DCMAKE_UNITY_BUILD=ON) it did not cut the CPU of tfgen + tfsim
# measurably (docs/benchmarks.md), ccache does not cache a compile that uses
# a precompiled header unless its sloppiness allows it, and the tests are
# not yet checked as a unity build.
option(TFGEN_PCH "Precompile the library headers once for every target" OFF)

# Every target of DIR and its subdirectories built from C++ sources.
function(tfgen_cxx_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  set(found "")
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    get_target_property(sources ${t} SOURCES)
    if(type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|EXECUTABLE)$" AND sources MATCHES "\\.cpp")
      list(APPEND found ${t})
    endif()
  endforeach()
  foreach(d IN LISTS subdirs)
    tfgen_cxx_targets(${d} sub)
    list(APPEND found ${sub})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

if(TFGEN_PCH)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  add_library(tfgen_pch STATIC ${CMAKE_CURRENT_LIST_DIR}/pch.cpp)
  target_link_libraries(tfgen_pch PRIVATE PkgConfig::GINAC Eigen3::Eigen CLI11::CLI11 fmt::fmt
    nlohmann_json::nlohmann_json)
  target_precompile_headers(tfgen_pch PRIVATE
    <ginac/ginac.h> <Eigen/Dense> <CLI/CLI.hpp> <fmt/format.h> <nlohmann/json.hpp>
    <algorithm> <cmath> <cstdio> <filesystem> <fstream> <functional> <map> <optional> <set> <sstream>
    <stdexcept> <string> <vector>)
  get_property(dirs DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY SUBDIRECTORIES)
  set(pch_users "")
  foreach(dir IN LISTS dirs)
    tfgen_cxx_targets(${dir} users)
    list(APPEND pch_users ${users})
  endforeach()
  foreach(t IN LISTS pch_users)
    target_precompile_headers(${t} REUSE_FROM tfgen_pch)
  endforeach()
endif()

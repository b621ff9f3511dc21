cmake_minimum_required(VERSION 3.18)
# -DTFGEN_SANITIZE=ON: everything built by clang with AddressSanitizer and
# UBSan (findings abort), and with libFuzzer's coverage so that the same
# build also links the fuzz targets of tests/fuzz (docs/testing.md).
option(TFGEN_SANITIZE "Build with clang, ASan + UBSan and the fuzz targets (scripts/sanitize.sh)" OFF)
if(TFGEN_SANITIZE AND NOT CMAKE_CXX_COMPILER)
  set(CMAKE_C_COMPILER clang)
  set(CMAKE_CXX_COMPILER clang++)
endif()
project(tfgen VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

option(TFGEN_BUILD_TESTS "Build the tests" ON)
option(TFGEN_BUILD_BENCH "Build the benchmarks" ON)
# The Python package (python/, docs/python.md): needs only the compiler to
# build; NumPy at run time. Not in the sanitizer build (Python would need
# the ASan runtime preloaded).
option(TFGEN_BUILD_PYTHON "Build the Python package tfgen (python/)" ON)
if(EXISTS /usr/bin/python3)
  set(tfgen_default_python /usr/bin/python3)
else()
  set(tfgen_default_python python3)
endif()
set(TFGEN_PYTHON ${tfgen_default_python} CACHE FILEPATH "the Python of the package's tests, examples and install directory")
if(TFGEN_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TFGEN_SANITIZE needs clang++ (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -fsanitize=fuzzer-no-link -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/tests/fuzz/ubsan_ignore.txt)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(codegen)
# tfgen_add_controller() in the source tree: the tfgen target and the
# templates it embeds (the installed package sets the same properties).
get_property(tfgen_template_files GLOBAL PROPERTY TFGEN_TEMPLATE_FILES)
set_property(GLOBAL PROPERTY TFGEN_COMMAND tfgen)
set_property(GLOBAL PROPERTY TFGEN_DEPENDS tfgen ${tfgen_template_files})
include(cmake/tfgenAddController.cmake)
add_subdirectory(runtime)
if(TFGEN_BUILD_PYTHON AND NOT TFGEN_SANITIZE)
  add_subdirectory(python)
endif()
if(TFGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(examples)
if(TFGEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/build_speed.cmake)
include(cmake/install.cmake)

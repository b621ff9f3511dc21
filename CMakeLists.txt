cmake_minimum_required(VERSION 3.18)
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

option(TFGEN_BUILD_TESTS "Build the tests" ON)
option(TFGEN_BUILD_BENCH "Build the benchmarks" ON)

add_subdirectory(codegen)
# tfgen_add_controller() in the source tree: the tfgen target and the
# templates it embeds (the installed package sets the same properties).
get_property(tfgen_template_files GLOBAL PROPERTY TFGEN_TEMPLATE_FILES)
set_property(GLOBAL PROPERTY TFGEN_COMMAND tfgen)
set_property(GLOBAL PROPERTY TFGEN_DEPENDS tfgen ${tfgen_template_files})
include(cmake/tfgenAddController.cmake)
add_subdirectory(runtime)
if(TFGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(examples)
if(TFGEN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/install.cmake)

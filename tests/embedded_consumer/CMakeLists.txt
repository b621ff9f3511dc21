# A consumer of the installed package's `runtime` component (used by
# tests/embedded_install.sh): a C++ controller generated at build time,
# linked into the runtime's closed loop (RK4, 20 s, Chapter 5 plant).
cmake_minimum_required(VERSION 3.18)
project(tfgen_runtime_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(tfgen REQUIRED COMPONENTS runtime)
tfgen_add_controller(ch5 N 3 RHO 3 KNOWN a0=0)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ch5 tfgen::runtime)

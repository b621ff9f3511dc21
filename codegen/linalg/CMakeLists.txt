# Eigen's dense decompositions behind plain functions, compiled once: each
# one instantiated in a translation unit costs it 4-7 s of compile time
# (docs/benchmarks.md), and both halves of the tree use them (the LMI
# checks, the roa front end, the runtime's poles and stiffness tests).
add_library(tfgen_linalg STATIC linalg.cpp)
target_include_directories(tfgen_linalg PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/codegen>)
target_link_libraries(tfgen_linalg PUBLIC Eigen3::Eigen)
target_compile_options(tfgen_linalg PRIVATE -Wall -Wextra)

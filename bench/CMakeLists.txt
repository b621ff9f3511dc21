find_package(benchmark REQUIRED)

# n = ρ = 4 is generated at build time; n = ρ = 3 (a0 known) is the
# checked-in header.
set(bench_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
add_custom_command(OUTPUT ${bench_gen}/tf_n4_m0.hpp
  COMMAND $<TARGET_FILE:tfgen> --n 4 --rho 4 --out ${bench_gen}
  DEPENDS tfgen VERBATIM)
add_custom_target(bench_headers DEPENDS ${bench_gen}/tf_n4_m0.hpp)

add_executable(eval_bench eval_bench.cpp)
add_dependencies(eval_bench bench_headers)
target_include_directories(eval_bench PRIVATE ${bench_gen} ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(eval_bench PRIVATE benchmark::benchmark)
target_compile_options(eval_bench PRIVATE -O2)

# Embedded (issue 6): the firmware step in double and float (C++ and C
# variants, generated at build time) and its sampling limits.
tfgen_add_controller(bench_emb_d N 3 RHO 3 KNOWN a0=0)
tfgen_add_controller(bench_emb_f N 3 RHO 3 KNOWN a0=0 SCALAR float)
tfgen_add_controller(bench_emb_c_d N 3 RHO 3 KNOWN a0=0 LANG c)
tfgen_add_controller(bench_emb_c_f N 3 RHO 3 KNOWN a0=0 LANG c SCALAR float)
add_library(bench_embedded_c OBJECT embedded_c.c)
set_target_properties(bench_embedded_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(bench_embedded_c PRIVATE -O2 -Wall -Wextra -Wpedantic)
target_link_libraries(bench_embedded_c PRIVATE bench_emb_c_d bench_emb_c_f)
add_executable(embedded_bench embedded_bench.cpp $<TARGET_OBJECTS:bench_embedded_c>)
target_link_libraries(embedded_bench PRIVATE bench_emb_d bench_emb_f bench_emb_c_d bench_emb_c_f benchmark::benchmark)
target_compile_options(embedded_bench PRIVATE -O2 -Wall -Wextra)
add_executable(embedded_limits embedded_limits.cpp)
target_include_directories(embedded_limits PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(embedded_limits PRIVATE bench_emb_d bench_emb_f tfgen_runtime)
target_compile_options(embedded_limits PRIVATE -O2 -Wall -Wextra)

# The tuning-functions design's DAG as text, for the SymPy-CSE peer
# (bench/tf.sh, bench/tf_peer.py).
add_executable(tf_export tf_export.cpp)
target_link_libraries(tf_export PRIVATE tfgen_tf)

# The Python package's eval against the same loop in C++ (bench/python.sh).
add_executable(python_loop python_loop.cpp)
target_link_libraries(python_loop PRIVATE tfgen_sim)
target_compile_options(python_loop PRIVATE -O2 -Wall -Wextra)

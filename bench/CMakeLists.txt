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

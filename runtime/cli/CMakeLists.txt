# The command lines: option parsing and output, over the libraries.
# `tfsim building` and tfbuild share building_cli (the tests drive it too).
add_library(tfgen_building_cli STATIC building_cli.cpp)
target_link_libraries(tfgen_building_cli PUBLIC tfgen_building)
target_compile_options(tfgen_building_cli PRIVATE -Wall -Wextra)

add_executable(tfsim tfsim.cpp)
target_link_libraries(tfsim PRIVATE tfgen_report tfgen_building_cli CLI11::CLI11)
target_compile_options(tfsim PRIVATE -Wall -Wextra)

add_executable(tfbuild building_main.cpp)
target_link_libraries(tfbuild PRIVATE tfgen_building_cli)
target_compile_options(tfbuild PRIVATE -Wall -Wextra)
# Where the docs and scripts find them: build/runtime/tfsim, build/runtime/tfbuild.
set_target_properties(tfsim tfbuild PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/runtime)

# `tfsim state`: the Part II closed loops; it generates the plant (tfgen_convex).
add_library(tfgen_state_cli STATIC state_cli.cpp roa_file.cpp)
target_link_libraries(tfgen_state_cli PUBLIC tfgen_state tfgen_convex CLI11::CLI11)
target_include_directories(tfgen_state_cli PRIVATE ${PROJECT_SOURCE_DIR}/runtime)
target_compile_options(tfgen_state_cli PRIVATE -Wall -Wextra)
target_link_libraries(tfsim PRIVATE tfgen_state_cli)

# `tfsim strict`: the strict-feedback closed loop (issue 15); it generates the plant (tfgen_strict).
add_library(tfgen_strict_cli STATIC strict_cli.cpp)
target_link_libraries(tfgen_strict_cli PUBLIC tfgen_strict_loop tfgen_strict CLI11::CLI11)
target_include_directories(tfgen_strict_cli PRIVATE ${PROJECT_SOURCE_DIR}/runtime)
target_compile_options(tfgen_strict_cli PRIVATE -Wall -Wextra)
target_link_libraries(tfsim PRIVATE tfgen_strict_cli)

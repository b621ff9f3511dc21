# The generator in layers, dependencies one way (docs/architecture.md):
#   cli/tfgen.cpp (tfgen)  →  tf/ (tfgen_tf), convex/ (tfgen_convex), strict/ (tfgen_strict)  →  emit/ (tfgen_emit)
#   roa/ (tfgen_roa)  →  convex/
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.hpp @ONLY)

add_subdirectory(linalg)
add_subdirectory(emit)
add_subdirectory(tf)
add_subdirectory(convex)
add_subdirectory(strict)
add_subdirectory(roa)

# The command line, built here so that it stays build/codegen/tfgen.
add_executable(tfgen cli/tfgen.cpp)
target_link_libraries(tfgen PRIVATE tfgen_tf tfgen_convex tfgen_strict tfgen_roa CLI11::CLI11)
target_compile_options(tfgen PRIVATE -Wall -Wextra)

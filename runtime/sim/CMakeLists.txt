# The simulation core: what every runtime subsystem uses, nothing of any design.
add_library(tfgen_sim STATIC
  controller.cpp   # a controller as the runtime sees it (slots, eval)
  compile.cpp      # compile a header into a shared object, load it, cache it
  manifest.cpp     # the manifest beside a header, read before compiling, checked against it
  integrate.cpp    # RK4 / Dormand–Prince on a sample grid
  csv_writer.cpp   # CSV rows formatted on a second thread
  progress.cpp     # the progress line on a terminal
  plots.cpp        # running gnuplot
  poly.cpp         # polynomials: roots, Hurwitz
  parse.cpp        # bad input, numbers, NAME=VALUE lists
  shard.cpp)       # --shard I/N and the shard files merge reads (docs/scale-out.md)
target_include_directories(tfgen_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/runtime>)
target_link_libraries(tfgen_sim PUBLIC Eigen3::Eigen Boost::headers fmt::fmt nlohmann_json::nlohmann_json
  ${CMAKE_DL_LIBS} PRIVATE tfgen_linalg)
target_compile_options(tfgen_sim PRIVATE -Wall -Wextra)
target_compile_definitions(tfgen_sim PRIVATE TFGEN_VERSION="${PROJECT_VERSION}")

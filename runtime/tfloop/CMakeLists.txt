# The tuning-functions closed loop of spec section 5 (thesis Chapters 2, 5):
# plant, K-filters, reference, V and the bounds, its runs and figures.
add_library(tfgen_tfloop STATIC
  plant.cpp reference.cpp closed_loop.cpp jacobian.cpp poles.cpp sampling.cpp simulate.cpp record.cpp options.cpp figures.cpp
  source.cpp setup.cpp case.cpp)
target_link_libraries(tfgen_tfloop PUBLIC tfgen_sim PRIVATE tfgen_linalg)
target_compile_options(tfgen_tfloop PRIVATE -Wall -Wextra)
target_compile_definitions(tfgen_tfloop PRIVATE TFGEN_VERSION="${PROJECT_VERSION}")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.70 REQUIRED)

# The closed-loop runtime (spec section 5): plant, K-filters, reference,
# integration, Lyapunov function and bounds, and loading compiled controllers.
add_library(tfgen_runtime STATIC
  controller.cpp
  compile.cpp
  poly.cpp
  plant.cpp
  reference.cpp
  closed_loop.cpp
  simulate.cpp
  record.cpp
  plots.cpp
  options.cpp)
target_include_directories(tfgen_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(tfgen_runtime PUBLIC Eigen3::Eigen Boost::headers fmt::fmt
  nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_options(tfgen_runtime PRIVATE -Wall -Wextra)

add_executable(tfsim tfsim.cpp)
target_link_libraries(tfsim PRIVATE tfgen_runtime tfgen_codegen CLI11::CLI11)
target_compile_options(tfsim PRIVATE -Wall -Wextra)

# Closed-loop simulation of the checked-in n = rho = 3 (a0 known) controller.
add_executable(closed_loop closed_loop.cpp)
target_include_directories(closed_loop PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_compile_options(closed_loop PRIVATE -O2)

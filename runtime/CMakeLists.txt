# The runtime, one folder and library per subsystem (docs/architecture.md).
# Dependencies point one way:
#   cli → building, report → tfloop → sim
# sim      the simulation core: controllers compiled and loaded, integration,
#          CSV and progress, gnuplot, command-line parsing helpers
# tfloop   the tuning-functions closed loop of Chapters 2 and 5
# report   the Chapter 5 sensitivity report (uses the tuning-functions front end)
# building the base-isolated building of Chapter 4
# cli      tfsim and tfbuild, thin front ends over the libraries
find_package(Boost 1.70 REQUIRED)

add_subdirectory(sim)
add_subdirectory(tfloop)
add_subdirectory(report)
add_subdirectory(building)
add_subdirectory(state)
add_subdirectory(strict_loop)
add_subdirectory(cli)

# The closed-loop runtime as one library (the installed component `runtime`).
add_library(tfgen_runtime INTERFACE)
target_link_libraries(tfgen_runtime INTERFACE tfgen_sim tfgen_tfloop)

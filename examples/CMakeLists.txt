# The runtime library with a checked-in controller linked at build time.
add_executable(linked_closed_loop linked_closed_loop.cpp)
target_include_directories(linked_closed_loop PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(linked_closed_loop PRIVATE tfgen_runtime)

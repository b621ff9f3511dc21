# Certified regions of attraction (spec region-of-attraction.md): the closed
# loop and V, (R1), the V-s iteration, the exact certificate and its checker,
# the monitor header. Uses the convex machinery (tfgen_convex) one way.
set(TFGEN_ROA_TEMPLATES ${PROJECT_SOURCE_DIR}/templates/roa.hpp.in ${PROJECT_SOURCE_DIR}/templates/roa.h.in)
add_library(tfgen_roa STATIC program.cpp closed_loop.cpp lyapunov.cpp level.cpp level_r1.cpp certificate.cpp check.cpp
  area.cpp iterate.cpp monitor.cpp cli.cpp)
tfgen_embed_templates(tfgen_roa "roa/templates.hpp" roa_template_text ${TFGEN_ROA_TEMPLATES})
set_property(GLOBAL APPEND PROPERTY TFGEN_TEMPLATE_FILES ${TFGEN_ROA_TEMPLATES})
target_include_directories(tfgen_roa PRIVATE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/codegen>)  # version.hpp
target_link_libraries(tfgen_roa PUBLIC tfgen_convex PRIVATE tfgen_linalg)
target_compile_options(tfgen_roa PRIVATE -Wall -Wextra)

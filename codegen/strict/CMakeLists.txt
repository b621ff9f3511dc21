# The strict-feedback front end (issue 15, spec strict-feedback.md): problem
# files and their checks, the tuning-functions design of KKK95 Table 4.1 on
# the DAG, the controller, step, manifest and plant files, and the command
# line `tfgen strict`. Uses the emission core only.
set(TFGEN_STRICT_TEMPLATES
  ${PROJECT_SOURCE_DIR}/templates/strict.hpp.in ${PROJECT_SOURCE_DIR}/templates/strict.h.in
  ${PROJECT_SOURCE_DIR}/templates/strict_step.hpp.in ${PROJECT_SOURCE_DIR}/templates/strict_step.h.in
  ${PROJECT_SOURCE_DIR}/templates/strict_plant.hpp.in)
add_library(tfgen_strict STATIC problem.cpp smooth.cpp design.cpp generate.cpp step.cpp plant.cpp cli.cpp)
tfgen_embed_templates(tfgen_strict "strict/templates.hpp" strict_template_text ${TFGEN_STRICT_TEMPLATES}
  ${PROJECT_SOURCE_DIR}/templates/jacobian.hpp.in ${PROJECT_SOURCE_DIR}/templates/jacobian.h.in)
set_property(GLOBAL APPEND PROPERTY TFGEN_TEMPLATE_FILES ${TFGEN_STRICT_TEMPLATES})
target_include_directories(tfgen_strict PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/codegen>)  # version.hpp
target_link_libraries(tfgen_strict PUBLIC tfgen_emit CLI11::CLI11)
target_compile_options(tfgen_strict PRIVATE -Wall -Wextra)

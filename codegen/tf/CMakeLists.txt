# The tuning-functions front end (docs/architecture.md): the spec, the slot
# layout, the design of spec sections 2-4, the sensitivity analysis of
# section 6, and the controller, step and manifest files from its templates
# (templates/*.in). Uses the emission core only.
set(TFGEN_TEMPLATES
  ${PROJECT_SOURCE_DIR}/templates/controller.hpp.in
  ${PROJECT_SOURCE_DIR}/templates/manifest.json.in
  ${PROJECT_SOURCE_DIR}/templates/sensitivity.hpp.in
  ${PROJECT_SOURCE_DIR}/templates/controller.h.in
  ${PROJECT_SOURCE_DIR}/templates/step.hpp.in
  ${PROJECT_SOURCE_DIR}/templates/step.h.in
  ${PROJECT_SOURCE_DIR}/templates/jacobian.hpp.in
  ${PROJECT_SOURCE_DIR}/templates/jacobian.h.in
  ${PROJECT_SOURCE_DIR}/templates/forward.hpp.in)
# tfgen_add_controller (cmake/tfgenAddController.cmake) and the install rules
# (cmake/install.cmake) read the list from here.
set_property(GLOBAL PROPERTY TFGEN_TEMPLATE_FILES ${TFGEN_TEMPLATES})

add_library(tfgen_tf STATIC spec.cpp layout.cpp design.cpp generate.cpp step.cpp sampling_from.cpp sensitivity.cpp)
tfgen_embed_templates(tfgen_tf "tf/templates.hpp" template_text ${TFGEN_TEMPLATES})
# version.hpp, configured in the build directory of codegen/.
target_include_directories(tfgen_tf PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/codegen>)
target_link_libraries(tfgen_tf PUBLIC tfgen_emit)
target_compile_options(tfgen_tf PRIVATE -Wall -Wextra)

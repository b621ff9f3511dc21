# Convex synthesis (issue 12, spec convex-synthesis.md): problem files, LMI
# and SOS synthesis, CSDP in a child process, exact certificates, emission.
add_library(tfgen_convex STATIC
  poly.cpp ldl.cpp putinar.cpp exact.cpp analyze.cpp problem.cpp density_input.cpp sdp.cpp solver_process.cpp csdp_child.cpp lmi.cpp lmi_program.cpp lmi_objectives.cpp lmi_regions.cpp lmi_robust.cpp lmi_checks.cpp emit.cpp variant_cli.cpp cli.cpp sos_cli.cpp newton.cpp sos.cpp certificate.cpp check.cpp plant.cpp)
# The hypotheses of Theorem 6, the certificate checker, the problem's identity.
target_sources(tfgen_convex PRIVATE hypotheses.cpp certificate_check.cpp identity.cpp)
# The convex controller's template, compiled in; tfgen_add_controller and the
# install rules see it with the others. jacobian.h{pp}.in is shared with the
# tuning-functions front end (listed there).
tfgen_embed_templates(tfgen_convex "convex/templates.hpp" convex_template_text
  ${PROJECT_SOURCE_DIR}/templates/convex.hpp.in ${PROJECT_SOURCE_DIR}/templates/convex.h.in
  ${PROJECT_SOURCE_DIR}/templates/plant.hpp.in
  ${PROJECT_SOURCE_DIR}/templates/jacobian.hpp.in ${PROJECT_SOURCE_DIR}/templates/jacobian.h.in)
set_property(GLOBAL APPEND PROPERTY TFGEN_TEMPLATE_FILES
  ${PROJECT_SOURCE_DIR}/templates/convex.hpp.in ${PROJECT_SOURCE_DIR}/templates/convex.h.in)
target_include_directories(tfgen_convex PRIVATE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/codegen>)  # version.hpp
target_link_libraries(tfgen_convex PUBLIC tfgen_emit CLI11::CLI11 PRIVATE tfgen_linalg sdp lapack blas)
target_link_libraries(tfgen_convex PUBLIC Eigen3::Eigen)
target_compile_options(tfgen_convex PRIVATE -Wall -Wextra)

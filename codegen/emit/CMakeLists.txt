# The emission core (docs/architecture.md): the expression DAG, lowering and
# CSE, the printer and its scalar styles, template rendering, the generic
# manifest values and atomic writing, and the narrow interface a front end
# uses (unit.hpp). It knows nothing of any controller design.
add_library(tfgen_emit STATIC dag.cpp lower.cpp printer.cpp parts.cpp render.cpp unit.cpp manifest.cpp write.cpp numbers.cpp names.cpp expression.cpp expression_size.cpp problem_file.cpp
  from_ginac.cpp mex.cpp)
# Include root codegen/: every include names its layer ("emit/dag.hpp").
target_include_directories(tfgen_emit PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/codegen>)
target_link_libraries(tfgen_emit PUBLIC PkgConfig::GINAC fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(tfgen_emit PRIVATE -Wall -Wextra)

# tfgen_embed_templates(TARGET HEADER FUNCTION FILE...): compiles the text of
# the template FILEs into TARGET as
#   const std::string& tfgen::FUNCTION(const std::string& file_name)
# which HEADER (an include such as "tf/templates.hpp") declares; a front
# end's templates are looked up by file name, e.g. FUNCTION("controller.hpp.in").
function(tfgen_embed_templates target header function)
  set(script ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/embed.cmake)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target}_templates.cpp)
  string(REPLACE ";" "|" inputs "${ARGN}")
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DINPUTS=${inputs} -DHEADER=${header} -DFUNCTION=${function}
            -P ${script}
    VERBATIM
    DEPENDS ${ARGN} ${script}
    COMMENT "Embedding templates")
  target_sources(${target} PRIVATE ${out})
endfunction()

# The core's own templates: the MEX gateway of every front end (emit/mex.hpp).
tfgen_embed_templates(tfgen_emit "emit/templates.hpp" emit_template_text
  ${PROJECT_SOURCE_DIR}/templates/mex.c.in ${PROJECT_SOURCE_DIR}/templates/slots.m.in)

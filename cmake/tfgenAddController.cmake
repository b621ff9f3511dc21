# tfgen_add_controller(NAME N <n> (RHO <rho> | M <m>) [KNOWN a0=0 ...]
#                      [LANG cpp|c] [SCALAR double|float] [STEP rk4|euler]
#                      [JACOBIAN] [OUTPUT_DIR <dir>])
#
# Runs tfgen at build time and gives an INTERFACE target NAME whose include
# directory holds the generated files:
#   LANG cpp (default): NAME.hpp, NAME_step.hpp;  LANG c: NAME.h, NAME_step.h
#   and NAME.json (the manifest).
# NAME is also the namespace (C++) or the prefix (C). KNOWN takes one or more
# entries (a0=0 b1=5/2, or a0=0,b1=5/2). STEP is what step() calls; both
# step_euler and step_rk4 are always generated. JACOBIAN passes --jacobian:
# the header also has jacobian(in, par, jac) (C: NAME_jacobian). OUTPUT_DIR
# defaults to ${CMAKE_CURRENT_BINARY_DIR}/tfgen/NAME.
#
# The headers are compiled by the project's own compiler (this function
# chooses none, as tfsim does at run time): an eval or jacobian of more than
# 1000 assignments comes as part functions of 200 (docs/generator.md), which g++
# and clang++ alike compile in seconds rather than minutes.
#
# The generation depends on the tfgen executable and its templates, so a new
# tfgen (or a changed template) regenerates and nothing else does. For C,
# the target links libm when the platform has one.
#
# tfgen_add_controller(NAME PROBLEM <file.json> KIND lmi|sos
#                      [LANG cpp|c] [SCALAR double|float] [JACOBIAN] [OUTPUT_DIR <dir>])
#
# The same for a convex-synthesis problem file (docs/convex.md): runs
# `tfgen lmi|sos FILE` at build time; NAME must be the file's "name" (checked
# here). Files: NAME.hpp (C: NAME.h), NAME.json and, for sos,
# NAME.certificate.json; the build fails unless tfgen certifies the controller
# (exit 0: an exact certificate with every hypothesis checked), and what tfgen
# wrote is then removed. N, RHO, M, KNOWN and STEP do not apply (a static u(x)
# has no step()); INTERFACE_TFGEN_STEP_HEADER is not set.
#
# tfgen_add_controller(NAME PROBLEM <file.json> KIND strict
#                      [LANG cpp|c] [SCALAR double|float] [STEP rk4|euler]
#                      [JACOBIAN] [PLANT] [OUTPUT_DIR <dir>])
#
# A strict-feedback problem file (docs/strict-feedback.md): runs
# `tfgen strict FILE --name NAME` at build time (NAME need not be the file's
# "name"). Files: NAME.hpp (C: NAME.h) and NAME.json; with STEP also
# NAME_step.hpp (C: NAME_step.h, INTERFACE_TFGEN_STEP_HEADER); with PLANT also
# NAME_plant.hpp, the true plant in C++ double (INTERFACE_TFGEN_PLANT_HEADER).
# N, RHO, M and KNOWN do not apply.
#
# Where tfgen comes from is set by whoever includes this file, as global
# properties: TFGEN_COMMAND (what COMMAND runs: an executable target) and
# TFGEN_DEPENDS (the files and targets the generation depends on):
#   - the installed package (tfgenConfig.cmake): tfgen::tfgen, its file and
#     the installed templates;
#   - the source tree (CMakeLists.txt): the tfgen target and templates/*.in.
include_guard(GLOBAL)

# The INTERFACE target NAME over the files tfgen writes into dir (both forms).
# Sets dir (the absolute output directory, default CMAKE_CURRENT_BINARY_DIR/
# tfgen/NAME), command and depends (how to run tfgen) in the caller's scope.
macro(_tfgen_output_and_command name output_dir)
  set(_tfgen_out "${output_dir}")
  if(_tfgen_out STREQUAL "")
    set(_tfgen_out ${CMAKE_CURRENT_BINARY_DIR}/tfgen/${name})
  endif()
  get_filename_component(dir "${_tfgen_out}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  get_property(command GLOBAL PROPERTY TFGEN_COMMAND)
  get_property(depends GLOBAL PROPERTY TFGEN_DEPENDS)
  if(NOT command)
    message(FATAL_ERROR "tfgen_add_controller: no tfgen (use find_package(tfgen))")
  endif()
endmacro()

# A controller from a problem file (KIND strict, lmi, sos): LANG and SCALAR
# defaulted (cpp, double), dir/command/depends as _tfgen_output_and_command,
# ext (hpp or h) and outputs (the header and the manifest) in the caller's scope.
macro(_tfgen_problem_outputs name)
  if(NOT arg_LANG)
    set(arg_LANG cpp)
  endif()
  if(NOT arg_SCALAR)
    set(arg_SCALAR double)
  endif()
  _tfgen_output_and_command(${name} "${arg_OUTPUT_DIR}")
  set(ext hpp)
  if(arg_LANG STREQUAL "c")
    set(ext h)
  endif()
  set(outputs ${dir}/${name}.${ext} ${dir}/${name}.json)
endmacro()

function(_tfgen_controller_target name dir ext lang)
  add_library(${name} INTERFACE)
  target_include_directories(${name} INTERFACE ${dir})
  # Dependencies of an interface library are followed by whatever links it.
  add_dependencies(${name} ${name}_tfgen)
  if(lang STREQUAL "c")
    find_library(TFGEN_LIBM m)
    mark_as_advanced(TFGEN_LIBM)
    if(TFGEN_LIBM)
      target_link_libraries(${name} INTERFACE ${TFGEN_LIBM})
    endif()
  endif()
  # Where the files are (INTERFACE_ names: allowed on interface libraries by
  # every CMake version).
  set_target_properties(${name} PROPERTIES
    INTERFACE_TFGEN_HEADER ${dir}/${name}.${ext}
    INTERFACE_TFGEN_MANIFEST ${dir}/${name}.json)
endfunction()

# tfgen_add_controller(NAME PROBLEM ... KIND strict ...): the strict-feedback
# form; called from _tfgen_add_convex_controller with its parsed arg_ values.
macro(_tfgen_add_strict_controller name)
  foreach(opt N RHO M KNOWN)
    if(opt IN_LIST arg_UNPARSED_ARGUMENTS)
      message(FATAL_ERROR "tfgen_add_controller(${name}): ${opt} does not apply to a strict-feedback PROBLEM file "
                          "(its plant is in the file)")
    endif()
  endforeach()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "tfgen_add_controller(${name}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  get_filename_component(problem "${arg_PROBLEM}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  _tfgen_problem_outputs(${name})
  set(extra "")
  if(arg_STEP)
    list(APPEND extra --step ${arg_STEP})
    list(APPEND outputs ${dir}/${name}_step.${ext})
  endif()
  if(arg_JACOBIAN)
    list(APPEND extra --jacobian)
  endif()
  if(arg_PLANT)
    list(APPEND extra --plant)
    list(APPEND outputs ${dir}/${name}_plant.hpp)
  endif()
  # tfgen checks the file, LANG, SCALAR and STEP itself (one line naming the key or option).
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${command} strict ${problem} --name ${name} --lang ${arg_LANG} --scalar ${arg_SCALAR} ${extra} --out ${dir}
    DEPENDS ${depends} ${problem}
    COMMENT "tfgen strict: generating ${name} (${arg_LANG}, ${arg_SCALAR})"
    VERBATIM)
  add_custom_target(${name}_tfgen DEPENDS ${outputs})
  _tfgen_controller_target(${name} ${dir} ${ext} ${arg_LANG})
  if(arg_STEP)
    set_target_properties(${name} PROPERTIES INTERFACE_TFGEN_STEP_HEADER ${dir}/${name}_step.${ext})
  endif()
  if(arg_PLANT)
    set_target_properties(${name} PROPERTIES INTERFACE_TFGEN_PLANT_HEADER ${dir}/${name}_plant.hpp)
  endif()
endmacro()

# tfgen_add_controller(NAME PROBLEM ... KIND ...): the convex form.
function(_tfgen_add_convex_controller name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "JACOBIAN;PLANT" "PROBLEM;KIND;LANG;SCALAR;STEP;OUTPUT_DIR" "")
  if(arg_KIND STREQUAL "strict")
    _tfgen_add_strict_controller(${name})
    return()
  endif()
  foreach(opt STEP PLANT)
    if(DEFINED arg_${opt} AND NOT arg_${opt} STREQUAL "" AND NOT arg_${opt} STREQUAL "FALSE")
      message(FATAL_ERROR "tfgen_add_controller(${name}): ${opt} does not apply to a PROBLEM file of KIND lmi or sos "
                          "(a static u(x) has no step(); PLANT is for KIND strict)")
    endif()
  endforeach()
  foreach(opt N RHO M KNOWN)
    if(opt IN_LIST arg_UNPARSED_ARGUMENTS)
      message(FATAL_ERROR "tfgen_add_controller(${name}): ${opt} does not apply to a PROBLEM file "
                          "(its plant is in the file; a static u(x) has no step())")
    endif()
  endforeach()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "tfgen_add_controller(${name}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_KIND MATCHES "^(lmi|sos)$")
    message(FATAL_ERROR "tfgen_add_controller(${name}): PROBLEM needs KIND lmi, KIND sos or KIND strict")
  endif()
  get_filename_component(problem "${arg_PROBLEM}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  file(READ "${problem}" text)
  string(REGEX MATCH "\"name\"[ \t\r\n]*:[ \t\r\n]*\"([^\"]*)\"" found "${text}")
  if(NOT CMAKE_MATCH_1 STREQUAL name)
    message(FATAL_ERROR "tfgen_add_controller(${name}): the problem file's \"name\" is '${CMAKE_MATCH_1}', not '${name}'")
  endif()
  foreach(v LANG SCALAR)
    if(NOT DEFINED arg_${v})
      set(arg_${v} "")
    endif()
  endforeach()
  _tfgen_problem_outputs(${name})
  if(arg_KIND STREQUAL "sos")
    list(APPEND outputs ${dir}/${name}.certificate.json)
  endif()
  set(jacobian "")
  if(arg_JACOBIAN)
    set(jacobian --jacobian)
  endif()
  # tfgen checks LANG and SCALAR itself (one line naming the option). The build
  # fails unless tfgen certifies the controller (tfgenRunCertified.cmake).
  if(TARGET ${command})
    set(command $<TARGET_FILE:${command}>)
  endif()
  string(JOIN "|" run ${command} ${arg_KIND} ${problem} --lang ${arg_LANG} --scalar ${arg_SCALAR} ${jacobian} --out ${dir})
  string(JOIN "|" written ${outputs})
  set(runner ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/tfgenRunCertified.cmake)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -DTFGEN_NAME=${name} "-DTFGEN_ARGS=${run}" "-DTFGEN_OUTPUTS=${written}" -P ${runner}
    DEPENDS ${depends} ${problem} ${runner}
    COMMENT "tfgen ${arg_KIND}: synthesising ${name} (${arg_LANG}, ${arg_SCALAR})"
    VERBATIM)
  add_custom_target(${name}_tfgen DEPENDS ${outputs})
  _tfgen_controller_target(${name} ${dir} ${ext} ${arg_LANG})
endfunction()

function(tfgen_add_controller name)
  if(NOT name MATCHES "^[A-Za-z_][A-Za-z0-9_]*$")
    message(FATAL_ERROR "tfgen_add_controller(${name}): the name must be a C identifier")
  endif()
  if("PROBLEM" IN_LIST ARGN)
    _tfgen_add_convex_controller(${name} ${ARGN})
    return()
  endif()
  cmake_parse_arguments(PARSE_ARGV 1 arg "JACOBIAN" "N;RHO;M;LANG;SCALAR;STEP;OUTPUT_DIR" "KNOWN")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "tfgen_add_controller(${name}): unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT DEFINED arg_N)
    message(FATAL_ERROR "tfgen_add_controller(${name}): N <plant order> is required")
  endif()
  if(NOT DEFINED arg_RHO AND NOT DEFINED arg_M)
    message(FATAL_ERROR "tfgen_add_controller(${name}): give RHO <relative degree> or M <deg B>")
  endif()
  if(NOT DEFINED arg_LANG)
    set(arg_LANG cpp)
  endif()
  if(NOT DEFINED arg_SCALAR)
    set(arg_SCALAR double)
  endif()
  if(NOT DEFINED arg_STEP)
    set(arg_STEP rk4)
  endif()
  if(NOT arg_LANG MATCHES "^(cpp|c)$")
    message(FATAL_ERROR "tfgen_add_controller(${name}): LANG '${arg_LANG}' is not cpp or c")
  endif()
  if(NOT arg_SCALAR MATCHES "^(double|float)$")
    message(FATAL_ERROR "tfgen_add_controller(${name}): SCALAR '${arg_SCALAR}' is not double or float")
  endif()
  if(NOT arg_STEP MATCHES "^(rk4|euler)$")
    message(FATAL_ERROR "tfgen_add_controller(${name}): STEP '${arg_STEP}' is not rk4 or euler")
  endif()
  _tfgen_output_and_command(${name} "${arg_OUTPUT_DIR}")

  set(args --n ${arg_N})
  if(DEFINED arg_RHO)
    list(APPEND args --rho ${arg_RHO})
  endif()
  if(DEFINED arg_M)
    list(APPEND args --m ${arg_M})
  endif()
  if(arg_KNOWN)
    list(JOIN arg_KNOWN "," known)
    list(APPEND args --known ${known})
  endif()
  list(APPEND args --name ${name} --lang ${arg_LANG} --scalar ${arg_SCALAR} --step ${arg_STEP} --out ${dir})
  if(arg_JACOBIAN)
    list(APPEND args --jacobian)
  endif()

  if(arg_LANG STREQUAL "c")
    set(ext h)
  else()
    set(ext hpp)
  endif()
  set(outputs ${dir}/${name}.${ext} ${dir}/${name}_step.${ext} ${dir}/${name}.json)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${command} ${args}
    DEPENDS ${depends}
    COMMENT "tfgen: generating ${name} (${arg_LANG}, ${arg_SCALAR}, step ${arg_STEP})"
    VERBATIM)
  add_custom_target(${name}_tfgen DEPENDS ${outputs})
  _tfgen_controller_target(${name} ${dir} ${ext} ${arg_LANG})
  set_target_properties(${name} PROPERTIES INTERFACE_TFGEN_STEP_HEADER ${dir}/${name}_step.${ext})
endfunction()

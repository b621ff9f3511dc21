# Run by tfgen_add_controller (KIND lmi|sos) at build time, as
#   cmake -DTFGEN_NAME=NAME -DTFGEN_ARGS=<tfgen and its arguments, separated by |>
#         -DTFGEN_OUTPUTS=<the files it writes, separated by |> -P tfgenRunCertified.cmake
# The build succeeds only when tfgen certifies the controller (exit 0; the
# verdicts are in docs/convex.md). On any other verdict the files tfgen wrote
# are removed, so that no target uses a controller without a certificate and
# the next build runs tfgen again.
string(REPLACE "|" ";" args "${TFGEN_ARGS}")
string(REPLACE "|" ";" outputs "${TFGEN_OUTPUTS}")
execute_process(COMMAND ${args} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE ${outputs})
  if(rc EQUAL 1)
    set(verdict "refuted")
  elseif(rc EQUAL 2)
    set(verdict "bad input")
  elseif(rc EQUAL 3)
    set(verdict "not established")
  else()
    set(verdict "exit ${rc}")
  endif()
  message(FATAL_ERROR "tfgen_add_controller(${TFGEN_NAME}): no certified controller (tfgen: ${verdict}); "
                      "the build needs a certified one")
endif()

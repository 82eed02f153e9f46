# Runs CMD with ARGS (a ;-list) and passes only when it exits non-zero with REPORT (a regex) in
# its output: the sanitizer both saw the error and made the process fail.
execute_process(COMMAND ${CMD} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "exit code 0, expected a failure with '${REPORT}'; output: ${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "${REPORT}")
  message(FATAL_ERROR "exit code ${rc} but no '${REPORT}' in the output: ${out}${err}")
endif()
message(STATUS "ok: exit code ${rc} with '${REPORT}'")

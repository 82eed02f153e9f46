# sphaml-study on a full disk. Two ways to make writes fail with the run under way:
#   -DFSIZE_BLOCKS=N   the process may write at most N * 512 bytes per file (ulimit -f, with
#                      SIGXFSZ ignored, so a write past it fails with EFBIG like ENOSPC);
#   -DDEV_FULL=name    the temporary file `name` is a symbolic link to /dev/full (ENOSPC).
# Passes when the run exits with 1, prints one line on stderr and nothing on stdout, and none
# of the final names in ABSENT exists afterwards (the files listed in PRESENT must exist:
# they were completed before the failing one).
# -DCMD=sphaml-study -DDIR=output directory -DARGS=further options (a ;-list)
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
if(DEFINED DEV_FULL)
  if(NOT EXISTS /dev/full)
    message(STATUS "no /dev/full: skipped")
    return()
  endif()
  file(CREATE_LINK /dev/full ${DIR}/${DEV_FULL} SYMBOLIC)
  execute_process(COMMAND ${CMD} --out ${DIR} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
else()
  string(REPLACE ";" " " args "${ARGS}")
  execute_process(COMMAND sh -c "trap '' XFSZ; ulimit -f ${FSIZE_BLOCKS} && exec \"$0\" --out \"$1\" ${args}"
                          ${CMD} ${DIR}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
endif()
string(STRIP "${err}" err_stripped)
string(FIND "${err_stripped}" "\n" newline)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "exit code ${rc}, expected 1; stderr: ${err}")
endif()
if(err_stripped STREQUAL "" OR NOT newline EQUAL -1)
  message(FATAL_ERROR "expected a one-line error message on stderr, got: '${err}'")
endif()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "expected nothing on stdout, got: '${out}'")
endif()
foreach(name IN LISTS ABSENT)
  if(EXISTS ${DIR}/${name})
    message(FATAL_ERROR "${name} exists after a failed write (${err_stripped})")
  endif()
endforeach()
foreach(name IN LISTS PRESENT)
  if(NOT EXISTS ${DIR}/${name})
    message(FATAL_ERROR "${name} is missing although it was written before the failure (${err_stripped})")
  endif()
endforeach()
message(STATUS "ok: ${err_stripped}")

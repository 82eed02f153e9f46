# Writes OUT with `#define SPHAML_GIT_REVISION "<short hash>[-dirty]"` for the tree at
# SOURCE_DIR, run at every build (not at configure time, which would leave a reused build
# directory stamping its outputs with an old commit). The file is replaced only when the
# revision changed, so an unchanged tree recompiles nothing.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
if(failed OR NOT revision)
  set(revision unknown)
else()
  # Uncommitted changes to tracked files: the binary is not that commit.
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(changes)
    string(APPEND revision "-dirty")
  endif()
endif()
file(WRITE "${OUT}.tmp" "#pragma once\n#define SPHAML_GIT_REVISION \"${revision}\"\n")
execute_process(COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${OUT}.tmp" "${OUT}")
file(REMOVE "${OUT}.tmp")

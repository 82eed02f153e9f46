# The API reference: `cmake --build <dir> --target docs` (or the presets docs) runs doxygen
# over include/sphaml and fails when doxygen writes any warning (an undocumented public name,
# a doc error): WARN_AS_ERROR = FAIL_ON_WARNINGS in Doxyfile.in.
find_package(Doxygen)
if(NOT DOXYGEN_FOUND)
  message(STATUS "sphaml: doxygen not found, no target docs")
  return()
endif()

set(DOXYGEN_OUT ${CMAKE_CURRENT_BINARY_DIR}/api)
configure_file(Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
add_custom_target(docs
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DOXYGEN_OUT}
  COMMAND Doxygen::doxygen ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "API reference with doxygen: ${DOXYGEN_OUT}/html/index.html"
  VERBATIM)

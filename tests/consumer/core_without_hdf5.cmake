# A downstream project on a machine without HDF5 and pugixml: sphaml's header-only core is
# configured and installed with both hidden (CMAKE_DISABLE_FIND_PACKAGE_*), then the consumer
# builds against it and runs.
#
#     cmake -DSOURCE=<sphaml> -DWORK=<scratch dir> -DGENERATOR=<generator> -P core_without_hdf5.cmake
foreach(var SOURCE WORK GENERATOR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "core_without_hdf5.cmake: -D${var}=... is required")
  endif()
endforeach()
set(hide -DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON -DCMAKE_DISABLE_FIND_PACKAGE_pugixml=ON)
file(REMOVE_RECURSE ${WORK})
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "core_without_hdf5: ${what} failed (${rc})")
  endif()
endfunction()
run("configuring sphaml without HDF5" ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/sphaml -G ${GENERATOR} ${hide}
    -DSPHAML_BUILD_TESTS=OFF -DSPHAML_BUILD_BENCH=OFF -DSPHAML_BUILD_EXAMPLES=OFF)
run("installing it" ${CMAKE_COMMAND} --install ${WORK}/sphaml --prefix ${WORK}/prefix)
if(EXISTS ${WORK}/prefix/share/sphaml/cmake/sphamlIoTargets.cmake)
  message(FATAL_ERROR "core_without_hdf5: the io component was installed without HDF5")
endif()
run("configuring the consumer" ${CMAKE_COMMAND} -S ${SOURCE}/tests/consumer -B ${WORK}/consumer -G ${GENERATOR}
    ${hide} -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_BUILD_TYPE=Release)
run("building it" ${CMAKE_COMMAND} --build ${WORK}/consumer)
run("running it" ${WORK}/consumer/sphaml_consumer)

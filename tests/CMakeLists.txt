find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(sphaml_catch_main OBJECT catch_main.cpp)
target_link_libraries(sphaml_catch_main PUBLIC Catch2::Catch2)

# sphaml_test(name sources... [ENVIRONMENT var=value...])
function(sphaml_test name)
  cmake_parse_arguments(arg "" "" "ENVIRONMENT" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS} $<TARGET_OBJECTS:sphaml_catch_main>)
  target_link_libraries(${name} PRIVATE sphaml::sphaml Catch2::Catch2 sphaml_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(arg_ENVIRONMENT)
    catch_discover_tests(${name} PROPERTIES TIMEOUT 600 ENVIRONMENT "${arg_ENVIRONMENT}")
  else()
    catch_discover_tests(${name} PROPERTIES TIMEOUT 600)
  endif()
endfunction()

sphaml_test(test_sph sph/test_kernels.cpp sph/test_particles.cpp sph/test_neighbours.cpp sph/test_assembly.cpp
            sph/test_least_squares.cpp)
sphaml_test(test_solver sparse/test_csr.cpp solver/test_single_level.cpp)
# Failure detection: every solver x every way a solve can end, provoked by constructed input.
# Small systems, many short OpenMP regions: sleeping (not spinning) threads keep them at ~1 s
# in all while other tests load the cores (11 s measured with spinning threads).
sphaml_test(test_failure_status solver/test_failure_status.cpp ENVIRONMENT OMP_WAIT_POLICY=passive)
# Bad input to the library: each case raises a sphaml error naming the value and the expectation.
sphaml_test(test_bad_input core/test_bad_input.cpp ENVIRONMENT OMP_WAIT_POLICY=passive)

# The installed package works for a downstream find_package(sphaml) consumer.
set(sphaml_install_prefix ${CMAKE_BINARY_DIR}/install-test)
add_test(NAME install_tree COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${sphaml_install_prefix})
set_tests_properties(install_tree PROPERTIES FIXTURES_SETUP sphaml_installed)
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_BINARY_DIR}/consumer-build
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_PREFIX_PATH=${sphaml_install_prefix} -DCMAKE_BUILD_TYPE=Release
    --test-command sphaml_consumer)
set_tests_properties(consumer_find_package PROPERTIES FIXTURES_REQUIRED sphaml_installed
  PASS_REGULAR_EXPRESSION "consumer: converged")

# The command-line contract of sphaml-solve.
if(TARGET sphaml-solve)
  set(solve $<TARGET_FILE:sphaml-solve>)
  add_test(NAME cli_solve_json COMMAND ${solve} --case C1 --np 16 --eta 0.499999 --solver gs --json)
  set_tests_properties(cli_solve_json PROPERTIES PASS_REGULAR_EXPRESSION
    "^\\{\"case\":\"C1\",\"operator\":\"brookshaw\",\"np\":16,\"eta\":0.499999,.*\"n\":225,.*\"status\":\"converged\".*\"psi_center_exact\":-0.03515625")
  foreach(bad IN ITEMS "--np;abc" "--case;C3" "--bogus" "--np" "--eta;0.5" "--np;1" "--kappa;-1" "--solver;cg")
    string(REPLACE ";" "_" tag "${bad}")
    add_test(NAME cli_solve_rejects${tag} COMMAND ${CMAKE_COMMAND} -DCMD=${solve} "-DARGS=${bad}" -DEXPECT=2
             -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  endforeach()
endif()
sphaml_test(test_aml aml/test_aml.cpp aml/test_precision.cpp)
sphaml_test(test_parallel smoother/test_parallel_smoothers.cpp aml/test_split_policies.cpp)
sphaml_test(test_io io/test_io.cpp)
target_link_libraries(test_io PRIVATE sphaml::io)

# The study on a tiny sweep: a complete results file, every chart drawn from it.
if(TARGET sphaml-study)
  set(tiny ${CMAKE_BINARY_DIR}/study-tiny)
  add_test(NAME study_tiny_sweep COMMAND $<TARGET_FILE:sphaml-study> --out ${tiny} --max-np 32 --single-max-np 32
           --scaling-np 16 --levels-np 16 --quiet)
  set_tests_properties(study_tiny_sweep PROPERTIES FIXTURES_SETUP study_tiny)
  find_program(SPHAML_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT SPHAML_PYTHON)
    find_program(SPHAML_PYTHON python3)
  endif()
  add_test(NAME study_tiny_file_complete COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/check_study.py -DARGS=${tiny}/study.h5
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  add_test(NAME study_tiny_charts COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/plot_study.py "-DARGS=${tiny}/study.h5;${tiny}/charts"
           -DEXPECT_FILES=speed_accuracy.png;time_vs_particles.png;speedup.png;history.png;levels.png;fields.png;thread_scaling.png
           -DEXPECT_DIR=${tiny}/charts -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  set_tests_properties(study_tiny_file_complete study_tiny_charts PROPERTIES FIXTURES_REQUIRED study_tiny
                       SKIP_RETURN_CODE 77)
  add_test(NAME cli_study_rejects_unwritable COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:sphaml-study>
           "-DARGS=--out;/proc/sphaml-cannot-write;--max-np;8;--quiet" -DEXPECT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  add_test(NAME cli_study_rejects_bad_range COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:sphaml-study>
           "-DARGS=--min-np;64;--max-np;8" -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endif()

find_package(CLI11 REQUIRED)

add_executable(sphaml-solve sphaml_solve.cpp)
target_link_libraries(sphaml-solve PRIVATE sphaml::sphaml CLI11::CLI11 sphaml_warnings)

execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE sphaml_git_revision OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT sphaml_git_revision)
  set(sphaml_git_revision unknown)
endif()
add_executable(sphaml-study sphaml_study.cpp)
target_link_libraries(sphaml-study PRIVATE sphaml::io CLI11::CLI11 sphaml_warnings)
target_compile_definitions(sphaml-study PRIVATE SPHAML_GIT_REVISION="${sphaml_git_revision}")

install(TARGETS sphaml-solve sphaml-study RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(sphaml-bench-assembly bench_assembly.cpp)
  target_link_libraries(sphaml-bench-assembly PRIVATE sphaml::sphaml benchmark::benchmark sphaml_warnings)
endif()
if(benchmark_FOUND)
  add_executable(sphaml-bench-aml bench_aml.cpp)
  target_link_libraries(sphaml-bench-aml PRIVATE sphaml::sphaml benchmark::benchmark sphaml_warnings)
endif()

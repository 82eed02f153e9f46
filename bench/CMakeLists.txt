find_package(CLI11 REQUIRED)

add_executable(sphaml-solve sphaml_solve.cpp)
target_link_libraries(sphaml-solve PRIVATE sphaml::sphaml CLI11::CLI11 sphaml_warnings)

add_executable(sphaml-study sphaml_study.cpp)
target_link_libraries(sphaml-study PRIVATE sphaml::sphaml CLI11::CLI11 sphaml_warnings)

install(TARGETS sphaml-solve sphaml-study RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(sphaml-bench-assembly bench_assembly.cpp)
  target_link_libraries(sphaml-bench-assembly PRIVATE sphaml::sphaml benchmark::benchmark sphaml_warnings)
endif()

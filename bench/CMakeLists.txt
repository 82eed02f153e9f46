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

# sphaml-bench-peers: the same SPH system solved by sphaml, hypre BoomerAMG and Eigen CG.
# hypre from Debian (libhypre-dev: headers in /usr/include/hypre, libHYPRE) is an MPI build,
# and its headers include mpi.h, so MPI's C interface is needed too.
find_path(SPHAML_HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
find_library(SPHAML_HYPRE_LIBRARY NAMES HYPRE)
find_package(MPI QUIET COMPONENTS C)
if(SPHAML_HYPRE_INCLUDE_DIR AND SPHAML_HYPRE_LIBRARY AND MPI_C_FOUND)
  add_executable(sphaml-bench-peers bench_peers.cpp)
  # SYSTEM: hypre's headers (the internal _hypre_parcsr_ls.h included) are not -Wpedantic clean.
  target_include_directories(sphaml-bench-peers SYSTEM PRIVATE ${SPHAML_HYPRE_INCLUDE_DIR})
  target_link_libraries(sphaml-bench-peers PRIVATE sphaml::sphaml CLI11::CLI11 MPI::MPI_C ${SPHAML_HYPRE_LIBRARY}
                        sphaml_warnings)
  # Only MPI's C interface is used: keep mpi.h from pulling in the deprecated C++ bindings.
  target_compile_definitions(sphaml-bench-peers PRIVATE SPHAML_GIT_REVISION="${sphaml_git_revision}"
                             OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  message(STATUS "sphaml-bench-peers: hypre ${SPHAML_HYPRE_LIBRARY}, MPI ${MPI_C_VERSION}")
else()
  message(STATUS "sphaml-bench-peers skipped: hypre (HYPRE.h, libHYPRE) or MPI (C) not found; install libhypre-dev")
endif()

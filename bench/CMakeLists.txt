find_package(CLI11 REQUIRED)

# What every tool runs (case_runner.hpp: scenes, assembly, each solver configuration and the
# facade), compiled once instead of in each tool: the tools' largest instantiations.
add_library(sphaml_tools_runner STATIC case_runner.cpp)
target_link_libraries(sphaml_tools_runner PUBLIC sphaml::sphaml PRIVATE sphaml_warnings)

add_executable(sphaml-solve sphaml_solve.cpp)
target_link_libraries(sphaml-solve PRIVATE sphaml_tools_runner sphaml::io CLI11::CLI11 sphaml_warnings)

# The revision the study and the peers benchmark stamp on their output, taken at every build.
set(sphaml_generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(sphaml_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${sphaml_generated_dir}/sphaml_git_revision.h
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${sphaml_generated_dir}/sphaml_git_revision.h
  COMMENT "git revision for the benchmark outputs" VERBATIM)
add_executable(sphaml-study sphaml_study.cpp)
target_link_libraries(sphaml-study PRIVATE sphaml_tools_runner sphaml::io CLI11::CLI11 sphaml_warnings)
target_include_directories(sphaml-study PRIVATE ${sphaml_generated_dir})
add_dependencies(sphaml-study sphaml_git_revision)

# sphaml-tolerance: the measurement behind poisson_solver's default tolerance.
add_executable(sphaml-tolerance sphaml_tolerance.cpp)
target_link_libraries(sphaml-tolerance PRIVATE sphaml_tools_runner CLI11::CLI11 sphaml_warnings)
target_include_directories(sphaml-tolerance PRIVATE ${sphaml_generated_dir})
add_dependencies(sphaml-tolerance sphaml_git_revision)

# sphaml-richardson: repeated Richardson extrapolation at the sensors (one scene, or --all).
add_executable(sphaml-richardson sphaml_richardson.cpp)
target_link_libraries(sphaml-richardson PRIVATE sphaml_tools_runner CLI11::CLI11 sphaml_warnings)
target_include_directories(sphaml-richardson PRIVATE ${sphaml_generated_dir})
add_dependencies(sphaml-richardson sphaml_git_revision)

# sphaml-bench-reuse: one setup for several right-hand sides, and hierarchy::refresh.
add_executable(sphaml-bench-reuse sphaml_bench_reuse.cpp)
target_link_libraries(sphaml-bench-reuse PRIVATE sphaml_tools_runner CLI11::CLI11 sphaml_warnings)
target_include_directories(sphaml-bench-reuse PRIVATE ${sphaml_generated_dir})
add_dependencies(sphaml-bench-reuse sphaml_git_revision)

# sphaml-verify: every combination of features on manufactured solutions (docs/verification.md).
add_executable(sphaml-verify sphaml_verify.cpp)
target_link_libraries(sphaml-verify PRIVATE sphaml_tools_runner CLI11::CLI11 sphaml_warnings)
target_include_directories(sphaml-verify PRIVATE ${sphaml_generated_dir})
add_dependencies(sphaml-verify sphaml_git_revision)

# sphaml-timestep: implicit heat steps on moving particles, each policy of keeping the hierarchy.
add_executable(sphaml-timestep sphaml_timestep.cpp)
target_link_libraries(sphaml-timestep PRIVATE sphaml_tools_runner sphaml::io CLI11::CLI11 sphaml_warnings)
target_include_directories(sphaml-timestep PRIVATE ${sphaml_generated_dir})
add_dependencies(sphaml-timestep sphaml_git_revision)

# sphaml-solve-mpi: the scene over MPI ranks, solved by hypre BoomerAMG (the sphaml::mpi component).
if(TARGET sphaml_mpi)
  add_executable(sphaml-solve-mpi sphaml_solve_mpi.cpp)
  target_link_libraries(sphaml-solve-mpi PRIVATE sphaml::mpi CLI11::CLI11 sphaml_warnings)
  if(TARGET sphaml::mpi_io) # --h5: the fields from every rank into one file
    target_link_libraries(sphaml-solve-mpi PRIVATE sphaml::mpi_io)
    target_compile_definitions(sphaml-solve-mpi PRIVATE SPHAML_HAVE_PARALLEL_HDF5)
  endif()
  install(TARGETS sphaml-solve-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

install(TARGETS sphaml-solve sphaml-study sphaml-tolerance sphaml-richardson sphaml-bench-reuse sphaml-verify
        sphaml-timestep RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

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
  target_link_libraries(sphaml-bench-peers PRIVATE sphaml_tools_runner CLI11::CLI11 MPI::MPI_C ${SPHAML_HYPRE_LIBRARY}
                        sphaml_warnings)
  # Only MPI's C interface is used: keep mpi.h from pulling in the deprecated C++ bindings.
  target_compile_definitions(sphaml-bench-peers PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  target_include_directories(sphaml-bench-peers PRIVATE ${sphaml_generated_dir})
  add_dependencies(sphaml-bench-peers sphaml_git_revision)
  message(STATUS "sphaml-bench-peers: hypre ${SPHAML_HYPRE_LIBRARY}, MPI ${MPI_C_VERSION}")
  if(TARGET sphaml_mpi) # --reuse hypre: BoomerAMG set up afresh on the same step systems
    target_link_libraries(sphaml-timestep PRIVATE sphaml::mpi)
    target_compile_definitions(sphaml-timestep PRIVATE SPHAML_HAVE_HYPRE)
  endif()
else()
  message(STATUS "sphaml-bench-peers skipped: hypre (HYPRE.h, libHYPRE) or MPI (C) not found; install libhypre-dev")
endif()

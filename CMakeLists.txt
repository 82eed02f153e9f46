cmake_minimum_required(VERSION 3.22) # Ubuntu 22.04; the presets (CMakePresets.json) ask 3.25
project(sphaml VERSION 0.2.0 DESCRIPTION "SPH Poisson discretization with algebraic multilevel solvers"
        LANGUAGES C CXX) # C: FindHDF5 probes with a C compiler

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(SPHAML_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(SPHAML_BUILD_BENCH "Build the benchmarks and the sphaml-solve / sphaml-study executables" ${PROJECT_IS_TOP_LEVEL})
option(SPHAML_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# The header-only library. Warning flags live on the private sphaml_warnings target, never here.
add_library(sphaml INTERFACE)
add_library(sphaml::sphaml ALIAS sphaml)
target_include_directories(sphaml INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(sphaml INTERFACE cxx_std_20)
target_link_libraries(sphaml INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX
  $<$<CXX_COMPILER_ID:GNU>:quadmath>)

# sphaml::io: the result and particle files (include/sphaml/io), for users who read or write
# them: HDF5 for the HDF5 layouts, pugixml (Debian's libpugixml-dev ships its CMake config) for
# VTK XML (.vtu, .vtp). Optional: the header-only core needs neither, and installs without them.
find_package(HDF5 COMPONENTS C)
find_package(pugixml 1.11) # 1.11: the pugixml::pugixml target
if(HDF5_FOUND AND pugixml_FOUND)
  add_library(sphaml_io INTERFACE)
  add_library(sphaml::io ALIAS sphaml_io)
  set_target_properties(sphaml_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(sphaml_io INTERFACE sphaml HDF5::HDF5 pugixml::pugixml)
else()
  message(STATUS "sphaml::io skipped: HDF5 (C) or pugixml not found; install libhdf5-dev and libpugixml-dev")
  if(SPHAML_BUILD_TESTS OR SPHAML_BUILD_BENCH OR SPHAML_BUILD_EXAMPLES)
    message(FATAL_ERROR "sphaml: the tests, tools and examples need sphaml::io (HDF5 and pugixml); install "
                        "libhdf5-dev and libpugixml-dev, or configure with -DSPHAML_BUILD_TESTS=OFF "
                        "-DSPHAML_BUILD_BENCH=OFF -DSPHAML_BUILD_EXAMPLES=OFF for the header-only core alone")
  endif()
endif()

# sphaml::mpi: particles decomposed over MPI ranks, assembled in parallel and solved by hypre
# BoomerAMG (include/sphaml/mpi). Optional: defined only where MPI (C) and hypre are found, and
# the core library keeps no MPI dependency. hypre from Debian (libhypre-dev) is an Open MPI build.
find_package(MPI QUIET COMPONENTS C)
find_path(SPHAML_HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
find_library(SPHAML_HYPRE_LIBRARY NAMES HYPRE)
if(MPI_C_FOUND AND SPHAML_HYPRE_INCLUDE_DIR AND SPHAML_HYPRE_LIBRARY)
  include(cmake/sphamlHypre.cmake) # the imported target sphaml::hypre, as the package config makes it
  add_library(sphaml_mpi INTERFACE)
  add_library(sphaml::mpi ALIAS sphaml_mpi)
  set_target_properties(sphaml_mpi PROPERTIES EXPORT_NAME mpi)
  target_link_libraries(sphaml_mpi INTERFACE sphaml MPI::MPI_C sphaml::hypre)
  # Only MPI's C interface is used: keep mpi.h from pulling in the deprecated C++ bindings.
  target_compile_definitions(sphaml_mpi INTERFACE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  set(SPHAML_HAVE_MPI ON)
  message(STATUS "sphaml::mpi: hypre ${SPHAML_HYPRE_LIBRARY}, MPI ${MPI_C_VERSION}")
  # sphaml::mpi_io: one HDF5 file written by all ranks (include/sphaml/mpi/parallel_hdf5.hpp),
  # where an HDF5 built for MPI is found (libhdf5-openmpi-dev).
  include(cmake/sphamlParallelHdf5.cmake)
  if(TARGET sphaml::hdf5_mpi)
    add_library(sphaml_mpi_io INTERFACE)
    add_library(sphaml::mpi_io ALIAS sphaml_mpi_io)
    set_target_properties(sphaml_mpi_io PROPERTIES EXPORT_NAME mpi_io)
    target_link_libraries(sphaml_mpi_io INTERFACE sphaml_mpi sphaml::hdf5_mpi)
    message(STATUS "sphaml::mpi_io: parallel HDF5 ${SPHAML_PARALLEL_HDF5_LIBRARY}")
  else()
    message(STATUS "sphaml::mpi_io skipped: no HDF5 built for MPI; install libhdf5-openmpi-dev")
  endif()
else()
  set(SPHAML_HAVE_MPI OFF)
  message(STATUS "sphaml::mpi skipped: MPI (C) or hypre (HYPRE.h, libHYPRE) not found; install libhypre-dev")
endif()

add_library(sphaml_warnings INTERFACE)
target_compile_options(sphaml_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Sanitizers for the project's own test, bench and example targets (presets asan, tsan). Set as
# directory options, so they reach every executable built here but never the exported targets.
set(SPHAML_SANITIZE "" CACHE STRING "Sanitizers for the test/bench/example targets: a list such as address;undefined or thread")
option(SPHAML_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(SPHAML_SANITIZE)
  if("thread" IN_LIST SPHAML_SANITIZE AND ("address" IN_LIST SPHAML_SANITIZE OR "leak" IN_LIST SPHAML_SANITIZE))
    message(FATAL_ERROR "SPHAML_SANITIZE = ${SPHAML_SANITIZE}: thread cannot be combined with address or leak")
  endif()
  list(JOIN SPHAML_SANITIZE "," sphaml_sanitizers)
  # UBSan's pointer-overflow check (pointer arithmetic that wraps) is left out: it instruments
  # every index computation and cost 38 % of a test's ASan + UBSan compile time (94 s -> 58 s for
  # tests/sph/test_particle_fields.cpp), while an index out of its array is what ASan reports.
  set(sphaml_sanitizer_exclusions)
  if("undefined" IN_LIST SPHAML_SANITIZE)
    set(sphaml_sanitizer_exclusions -fno-sanitize=pointer-overflow)
  endif()
  add_compile_options(-fsanitize=${sphaml_sanitizers} ${sphaml_sanitizer_exclusions} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${sphaml_sanitizers})
endif()

install(TARGETS sphaml EXPORT sphamlTargets)
if(TARGET sphaml_io)
  install(TARGETS sphaml_io EXPORT sphamlIoTargets)
  install(EXPORT sphamlIoTargets NAMESPACE sphaml:: DESTINATION ${CMAKE_INSTALL_DATADIR}/sphaml/cmake)
endif()
if(SPHAML_HAVE_MPI)
  install(TARGETS sphaml_mpi EXPORT sphamlMpiTargets)
  install(EXPORT sphamlMpiTargets NAMESPACE sphaml:: DESTINATION ${CMAKE_INSTALL_DATADIR}/sphaml/cmake)
  install(FILES cmake/sphamlHypre.cmake cmake/sphamlParallelHdf5.cmake DESTINATION ${CMAKE_INSTALL_DATADIR}/sphaml/cmake)
  if(TARGET sphaml_mpi_io)
    install(TARGETS sphaml_mpi_io EXPORT sphamlMpiIoTargets)
    install(EXPORT sphamlMpiIoTargets NAMESPACE sphaml:: DESTINATION ${CMAKE_INSTALL_DATADIR}/sphaml/cmake)
  endif()
endif()
install(DIRECTORY include/sphaml DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sphamlTargets NAMESPACE sphaml:: DESTINATION ${CMAKE_INSTALL_DATADIR}/sphaml/cmake)
configure_package_config_file(cmake/sphamlConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sphamlConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/sphaml/cmake)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sphamlConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/sphamlConfig.cmake ${PROJECT_BINARY_DIR}/sphamlConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_DATADIR}/sphaml/cmake)

if(SPHAML_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SPHAML_BUILD_TESTS)
  enable_testing() # before examples/: ctest runs every example too
endif()
if(SPHAML_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SPHAML_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SPHAML_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
# The API reference (target and preset docs); nothing when doxygen is missing, see docs/CMakeLists.txt.
if(PROJECT_IS_TOP_LEVEL)
  add_subdirectory(docs)
endif()

# The sanitizer set-up checks itself: race-free OpenMP code runs without a report (no false
# positives from the OpenMP runtime), and each sanitizer's deliberate error fails its test.
if(SPHAML_SANITIZE AND SPHAML_BUILD_TESTS)
  add_executable(sanitizer_canary cmake/sanitizers/sanitizer_canary.cpp)
  target_link_libraries(sanitizer_canary PRIVATE OpenMP::OpenMP_CXX sphaml_warnings)
  target_compile_options(sanitizer_canary PRIVATE -O0) # the optimiser must not remove the errors
  add_test(NAME sanitizer_canary_clean COMMAND sanitizer_canary clean)
  set(sphaml_canaries)
  if("thread" IN_LIST SPHAML_SANITIZE)
    list(APPEND sphaml_canaries "race=ThreadSanitizer: data race")
  endif()
  if("address" IN_LIST SPHAML_SANITIZE)
    list(APPEND sphaml_canaries "overflow=AddressSanitizer: heap-buffer-overflow"
                                "leak=LeakSanitizer: detected memory leaks")
  endif()
  if("undefined" IN_LIST SPHAML_SANITIZE)
    list(APPEND sphaml_canaries "ub=runtime error: signed integer overflow")
  endif()
  foreach(canary IN LISTS sphaml_canaries)
    string(REGEX MATCH "^[^=]*" mode "${canary}")
    string(REGEX REPLACE "^[^=]*=" "" report "${canary}")
    add_test(NAME sanitizer_canary_${mode} COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:sanitizer_canary> -DARGS=${mode}
             "-DREPORT=${report}" -P ${PROJECT_SOURCE_DIR}/cmake/sanitizers/expect_report.cmake)
  endforeach()
endif()

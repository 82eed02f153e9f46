# libFuzzer targets (SPHAML_BUILD_FUZZERS, preset fuzz), hooked from the top-level CMakeLists.txt.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPHAML_BUILD_FUZZERS needs clang (libFuzzer), the C++ compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()
if("thread" IN_LIST SPHAML_SANITIZE)
  message(FATAL_ERROR "SPHAML_BUILD_FUZZERS runs under ASan + UBSan and cannot be built with SPHAML_SANITIZE = thread")
endif()

set(sphaml_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

# One libFuzzer target and its smoke run: the seed corpus (crash reproducers included) plus 20 s
# of fuzzing. New inputs go to a scratch directory in the build tree, never into the source corpus.
function(sphaml_fuzz_target name corpus)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE sphaml::sphaml sphaml_warnings)
  target_compile_options(${name} PRIVATE ${sphaml_fuzz_flags})
  target_link_options(${name} PRIVATE ${sphaml_fuzz_flags})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${corpus}-new)
  file(MAKE_DIRECTORY ${work})
  add_test(NAME ${name}_smoke
    COMMAND ${name} -seed=1 -max_total_time=20 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${work} ${CMAKE_CURRENT_SOURCE_DIR}/${corpus})
  set_tests_properties(${name}_smoke PROPERTIES TIMEOUT 120
    ENVIRONMENT "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
endfunction()

# Bytes as a CSR matrix and AML parameters: validation, setup, a cycle and aml_solve.
sphaml_fuzz_target(fuzz_aml corpus)
# The assembly: particle sets, flags, normals and scenes from bytes, assembled and solved.
sphaml_fuzz_target(fuzz_assembly corpus_assembly)
# The particle-file parsers (CSV, legacy VTK) from bytes.
sphaml_fuzz_target(fuzz_particle_files corpus_particle_files)
# The VTK XML reader (.vtu, .vtp) from bytes: pugixml (not instrumented, Debian's build) and the
# array decoding around it.
sphaml_fuzz_target(fuzz_vtk_xml corpus_vtk_xml)
target_link_libraries(fuzz_vtk_xml PRIVATE pugixml::pugixml)

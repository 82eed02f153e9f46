# libFuzzer targets (SPHAML_BUILD_FUZZERS, preset fuzz), hooked from the top-level CMakeLists.txt.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPHAML_BUILD_FUZZERS needs clang (libFuzzer), the C++ compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()
if("thread" IN_LIST SPHAML_SANITIZE)
  message(FATAL_ERROR "SPHAML_BUILD_FUZZERS runs under ASan + UBSan and cannot be built with SPHAML_SANITIZE = thread")
endif()

set(sphaml_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
add_executable(fuzz_aml fuzz_aml.cpp)
target_link_libraries(fuzz_aml PRIVATE sphaml::sphaml sphaml_warnings)
target_compile_options(fuzz_aml PRIVATE ${sphaml_fuzz_flags})
target_link_options(fuzz_aml PRIVATE ${sphaml_fuzz_flags})

# Smoke run: the seed corpus (crash reproducers included) plus 20 s of fuzzing. New inputs go to
# a scratch directory in the build tree, never into the source corpus.
set(sphaml_fuzz_work ${CMAKE_CURRENT_BINARY_DIR}/corpus-new)
file(MAKE_DIRECTORY ${sphaml_fuzz_work})
add_test(NAME fuzz_aml_smoke
  COMMAND fuzz_aml -seed=1 -max_total_time=20 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${sphaml_fuzz_work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
set_tests_properties(fuzz_aml_smoke PROPERTIES TIMEOUT 120
  ENVIRONMENT "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")

# The assembly: particle sets, flags, normals and scenes from bytes, assembled and solved.
add_executable(fuzz_assembly fuzz_assembly.cpp)
target_link_libraries(fuzz_assembly PRIVATE sphaml::sphaml sphaml_warnings)
target_compile_options(fuzz_assembly PRIVATE ${sphaml_fuzz_flags})
target_link_options(fuzz_assembly PRIVATE ${sphaml_fuzz_flags})
set(sphaml_fuzz_assembly_work ${CMAKE_CURRENT_BINARY_DIR}/corpus-assembly-new)
file(MAKE_DIRECTORY ${sphaml_fuzz_assembly_work})
add_test(NAME fuzz_assembly_smoke
  COMMAND fuzz_assembly -seed=1 -max_total_time=20 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
          -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ ${sphaml_fuzz_assembly_work}
          ${CMAKE_CURRENT_SOURCE_DIR}/corpus_assembly)
set_tests_properties(fuzz_assembly_smoke PROPERTIES TIMEOUT 120
  ENVIRONMENT "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")

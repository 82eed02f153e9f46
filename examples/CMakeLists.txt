# One program per tutorial task (docs/tutorial.md), the README's smallest program and the
# design page's custom smoother; each checks its own result against the scene's exact
# solution and exits non-zero when it misses, and ctest runs it.
function(sphaml_example name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE sphaml::sphaml sphaml_warnings ${ARGN})
endfunction()

sphaml_example(example-quickstart quickstart.cpp)
sphaml_example(example-own-scene own_scene.cpp)
sphaml_example(example-own-layout own_layout.cpp)
sphaml_example(example-choose-operator choose_operator.cpp)
sphaml_example(example-write-hdf5 write_hdf5.cpp sphaml::io)
sphaml_example(example-custom-smoother custom_smoother.cpp)
sphaml_example(example-solve-c1 solve_c1.cpp)
sphaml_example(example-quad-precision quad_precision.cpp)
sphaml_example(example-level-factors level_factors.cpp)
sphaml_example(example-error-estimate error_estimate.cpp)
sphaml_example(example-materials materials.cpp)
sphaml_example(example-sph-code-particles sph_code_particles.cpp)
sphaml_example(example-moving-heat moving_heat.cpp)

if(SPHAML_BUILD_TESTS)
  foreach(name quickstart own-scene own-layout choose-operator custom-smoother solve-c1 error-estimate materials
               sph-code-particles moving-heat)
    add_test(NAME example_${name} COMMAND example-${name})
  endforeach()
  add_test(NAME example_write-hdf5 COMMAND example-write-hdf5 ${CMAKE_CURRENT_BINARY_DIR}/tutorial_results)
  add_test(NAME example_quad-precision COMMAND example-quad-precision 16)
  set_tests_properties(example_quickstart example_own-scene example_own-layout example_choose-operator
                       example_write-hdf5 example_custom-smoother example_solve-c1 example_quad-precision
                       example_error-estimate example_materials example_sph-code-particles example_moving-heat
                       PROPERTIES LABELS example TIMEOUT 300)
endif()

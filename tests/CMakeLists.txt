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
            sph/test_least_squares.cpp sph/test_three_d.cpp sph/test_lattice_slab.cpp sph/test_curve_partition.cpp
            sph/test_conductivity.cpp sph/test_neumann.cpp sph/test_particle_fields.cpp)
# Repeated Richardson extrapolation at the sensors.
sphaml_test(test_scene scene/test_richardson.cpp scene/test_manufactured.cpp)
# Implicit heat steps on fixed and moving particles, and the hierarchy kept between steps.
sphaml_test(test_transient transient/test_heat_stepper.cpp)
sphaml_test(test_solver sparse/test_csr.cpp solver/test_single_level.cpp solver/test_poisson_solver.cpp)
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
# The package says its version: a consumer asking for another minor version is refused.
add_test(NAME consumer_rejects_other_version
  COMMAND ${CMAKE_CTEST_COMMAND}
    --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_BINARY_DIR}/consumer-version-build
    --build-generator ${CMAKE_GENERATOR}
    --build-options -DCMAKE_PREFIX_PATH=${sphaml_install_prefix} -DSPHAML_WANTED=0.1)
set_tests_properties(consumer_rejects_other_version PROPERTIES FIXTURES_REQUIRED sphaml_installed
  PASS_REGULAR_EXPRESSION "requested version \"0.1\"")
# The header-only core installs and serves a consumer where HDF5 and pugixml are not found.
add_test(NAME consumer_core_without_hdf5
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_BINARY_DIR}/core-without-hdf5
          -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/core_without_hdf5.cmake)
set_tests_properties(consumer_core_without_hdf5 PROPERTIES PASS_REGULAR_EXPRESSION "consumer: converged")

# The command-line contract of sphaml-solve.
if(TARGET sphaml-solve)
  set(solve $<TARGET_FILE:sphaml-solve>)
  add_test(NAME cli_solve_json COMMAND ${solve} --case C1 --np 16 --eta 0.499999 --solver gs --json)
  set_tests_properties(cli_solve_json PROPERTIES PASS_REGULAR_EXPRESSION
    "^\\{\"case\":\"C1\",\"operator\":\"brookshaw\",\"np\":16,\"eta\":0.499999,.*\"n\":225,.*\"status\":\"converged\".*\"psi_center_exact\":-0.03515625")
  # 2D results are those of the commit before the dimension became a template parameter.
  add_test(NAME cli_solve_2d_unchanged COMMAND ${CMAKE_COMMAND} -DCMD=${solve}
           -DREFERENCE=${CMAKE_CURRENT_SOURCE_DIR}/cli/regression_2d.txt -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/regression_2d.cmake)
  # 3D: C1-3D on the unit cube, 9³ particles, the sensor (1/2, 1/2, 1/2) and its exact value −(3/16)³.
  add_test(NAME cli_solve_json_3d COMMAND ${solve} --dim 3 --case C1 --np 8 --eta 0.499999 --solver aml-cg --json)
  set_tests_properties(cli_solve_json_3d PROPERTIES PASS_REGULAR_EXPRESSION
    "\"dim\":3,\"particles\":729,\"n\":343,.*\"status\":\"converged\".*\"psi_center_exact\":-0.006591796875")
  # the finest level coarsened aggressively: recorded in the JSON, and the solve still converges
  add_test(NAME cli_solve_json_3d_aggressive COMMAND ${solve} --dim 3 --case C1 --np 12 --eta 0.499999 --solver aml-cg
           --split pmis --interpolation extended-i --p-max 4 --aggressive-levels 1 --criterion residual --json)
  set_tests_properties(cli_solve_json_3d_aggressive PROPERTIES PASS_REGULAR_EXPRESSION
    "\"status\":\"converged\".*\"aggressive_levels\":1,\"aggressive_p_max\":4")
  # two materials at a contrast of 10^6: the treatment and k2 in the JSON, the solve converges
  add_test(NAME cli_solve_json_two_materials COMMAND ${solve} --case two-materials --k2 1e6 --operator lsq2
           --conductivity interface --np 16 --eta 0.499999 --json)
  set_tests_properties(cli_solve_json_two_materials PROPERTIES PASS_REGULAR_EXPRESSION
    "\"case\":\"two-materials\",.*\"status\":\"converged\".*\"conductivity\":\"interface\",\"k2\":1000000")
  # the same materials with the interface fit (second order for fields varying along the interface)
  add_test(NAME cli_solve_json_interface_fit COMMAND ${solve} --case two-materials --k2 1e6 --operator lsq2
           --conductivity interface-fit --np 16 --eta 0.499999 --json)
  set_tests_properties(cli_solve_json_interface_fit PROPERTIES PASS_REGULAR_EXPRESSION
    "\"case\":\"two-materials\",.*\"status\":\"converged\".*\"conductivity\":\"interface-fit\"")
  # insulated walls: the wall particles are unknowns too (15 x 17 of 17 x 17), the solve converges
  add_test(NAME cli_solve_json_insulated COMMAND ${solve} --case insulated --operator lsq2 --np 16 --eta 0.499999 --json)
  set_tests_properties(cli_solve_json_insulated PROPERTIES PASS_REGULAR_EXPRESSION
    "\"case\":\"insulated\",.*\"particles\":289,\"n\":255,.*\"status\":\"converged\"")
  # the K-cycle inside flexible GMRES, on the least-squares matrix of the insulated box
  add_test(NAME cli_solve_json_k_cycle_gmres COMMAND ${solve} --case insulated-box --operator lsq2 --np 32
           --eta 0.499999 --solver aml-gmres --cycle K --criterion residual --tol 1e-10 --json)
  set_tests_properties(cli_solve_json_k_cycle_gmres PROPERTIES PASS_REGULAR_EXPRESSION
    "\"solver\":\"aml-gmres\",.*\"status\":\"converged\".*\"cycle\":\"K\"")
  # float levels inside the double Krylov method: the coarse levels of the 3D aggressive hierarchy
  # (AML-CG), and a whole float hierarchy under GMRES on the least-squares matrix
  add_test(NAME cli_solve_json_3d_coarse_float COMMAND ${solve} --dim 3 --case C1 --np 12 --eta 0.499999
           --solver aml-cg --split pmis --interpolation extended-i --p-max 4 --aggressive-levels 1 --smoother hybrid-gs
           --backward-post --nu1 1 --nu2 1 --precision coarse-float --criterion residual --tol 1e-10 --json)
  set_tests_properties(cli_solve_json_3d_coarse_float PROPERTIES PASS_REGULAR_EXPRESSION
    "\"precision\":\"coarse-float\".*\"status\":\"converged\"|\"status\":\"converged\".*\"precision\":\"coarse-float\"")
  add_test(NAME cli_solve_json_mixed_gmres COMMAND ${solve} --case C1 --operator lsq2 --np 32 --eta 0.499999
           --solver aml-gmres --smoother hybrid-gs --precision mixed --criterion residual --tol 1e-10 --json)
  set_tests_properties(cli_solve_json_mixed_gmres PROPERTIES PASS_REGULAR_EXPRESSION
    "\"precision\":\"mixed\".*\"status\":\"converged\"|\"status\":\"converged\".*\"precision\":\"mixed\"")
  # the allocator mode is recorded in the JSON (keep by default; default on request)
  add_test(NAME cli_solve_json_malloc COMMAND ${solve} --np 16 --solver aml-cg --malloc default --json)
  set_tests_properties(cli_solve_json_malloc PROPERTIES PASS_REGULAR_EXPRESSION
    "\"status\":\"converged\".*\"malloc\":\"default\"")
  foreach(bad IN ITEMS "--np;abc" "--case;C3" "--bogus" "--np" "--eta;0.5" "--np;1" "--kappa;-1" "--solver;cg"
                       "--malloc;never" "--dim;4" "--dim;3;--np;2000"
                       "--case;two-materials;--k2;-1" "--conductivity;geometric" "--case;smooth-k;--conductivity;fit"
                       "--case;two-materials;--conductivity;interface-fit"
                       "--case;smooth-k;--operator;lsq2;--conductivity;interface-fit")
    string(REPLACE ";" "_" tag "${bad}")
    add_test(NAME cli_solve_rejects${tag} COMMAND ${CMAKE_COMMAND} -DCMD=${solve} "-DARGS=${bad}" -DEXPECT=2
             -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  endforeach()
endif()

# cli_rejects(name exe exit-code message args...): the run exits with exit-code, prints nothing
# on stdout and one line on stderr that contains message.
function(sphaml_cli_rejects name exe code message)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DCMD=${exe} "-DARGS=${ARGN}" -DEXPECT=${code}
           "-DMESSAGE=${message}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endfunction()

# Command-line bad input (issue 6): unknown options, missing values, non-numeric numbers and
# out-of-range parameters each give exit 2 and a one-line message naming the value.
if(TARGET sphaml-solve)
  set(solve $<TARGET_FILE:sphaml-solve>)
  # --particles: bad particle files, each one named error and exit 2 (the round trips and the
  # solve against the C++ layout: tests/io/test_particle_files.cpp, test_particle_solve.cpp)
  set(bad ${CMAKE_CURRENT_BINARY_DIR}/bad_particle_files)
  file(MAKE_DIRECTORY ${bad})
  file(WRITE ${bad}/short_row.csv "x,y,dirichlet\n0,0,1\n1,1\n")
  file(WRITE ${bad}/nan.csv "x,y,dirichlet\n0,0,1\n1,nan,1\n")
  file(WRITE ${bad}/flags.csv "x,y,dirichlet\n0,0,1\n1,1,3\n")
  file(WRITE ${bad}/no_flags.csv "x,y\n0,0\n1,1\n")
  file(WRITE ${bad}/truncated.vtk "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 double\n0 0 0 1 0\n")
  file(WRITE ${bad}/layout.xyz "0 0 0\n")
  set(vtp_head "<VTKFile type=\"PolyData\" byte_order=\"LittleEndian\"")
  set(vtp_body "><PolyData><Piece NumberOfPoints=\"2\"><Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 nan 0</DataArray></Points><PointData><DataArray type=\"UInt8\" Name=\"dirichlet\" format=\"ascii\">1 1</DataArray></PointData></Piece></PolyData></VTKFile>\n")
  file(WRITE ${bad}/nan.vtp "${vtp_head}${vtp_body}")
  file(WRITE ${bad}/compressed.vtp "${vtp_head} compressor=\"vtkZLibDataCompressor\"${vtp_body}")
  sphaml_cli_rejects(cli_particles_rejects_short_row ${solve} 2 "line 3 has 2 fields, expected 3" --particles ${bad}/short_row.csv)
  sphaml_cli_rejects(cli_particles_rejects_nan ${solve} 2 "array 'y' has nan at particle 1" --particles ${bad}/nan.csv)
  sphaml_cli_rejects(cli_particles_rejects_flags ${solve} 2 "flag array 'dirichlet' has 3.000000 at particle 1"
                     --particles ${bad}/flags.csv)
  sphaml_cli_rejects(cli_particles_rejects_missing_array ${solve} 2 "no array 'walls' (present: x, y)"
                     --particles ${bad}/no_flags.csv --dirichlet-array walls)
  sphaml_cli_rejects(cli_particles_rejects_truncated ${solve} 2 "truncated" --particles ${bad}/truncated.vtk)
  sphaml_cli_rejects(cli_particles_rejects_vtp_nan ${solve} 2 "array 'y' has nan at particle 1" --particles ${bad}/nan.vtp)
  sphaml_cli_rejects(cli_particles_rejects_compressed_vtp ${solve} 2 "compressor 'vtkZLibDataCompressor') is not supported"
                     --particles ${bad}/compressed.vtp)
  sphaml_cli_rejects(cli_particles_rejects_unknown_type ${solve} 2 "has no particle-file extension"
                     --particles ${bad}/layout.xyz)
  sphaml_cli_rejects(cli_particles_rejects_missing_file ${solve} 2 "cannot open" --particles ${bad}/none.csv)
  sphaml_cli_rejects(cli_solve_rejects_unknown_short_option ${solve} 2 "not expected: -x" --np 8 -x)
  sphaml_cli_rejects(cli_solve_rejects_stray_argument ${solve} 2 "not expected: extra" --np 8 extra)
  sphaml_cli_rejects(cli_solve_rejects_missing_tol_value ${solve} 2 "--tol: 1 required FLOAT missing" --np 8 --tol)
  sphaml_cli_rejects(cli_solve_rejects_mixed_without_krylov ${solve} 2 "precision = 'mixed' with solver = 'aml'"
                     --np 8 --solver aml --precision mixed)
  sphaml_cli_rejects(cli_solve_rejects_coarse_float_with_sgs ${solve} 2
                     "precision = 'coarse-float' with smoother 'sgs'" --np 8 --solver aml-cg --smoother sgs
                     --precision coarse-float)
  sphaml_cli_rejects(cli_solve_rejects_non_numeric_tol ${solve} 2 "--tol = abc" --np 8 --tol abc)
  sphaml_cli_rejects(cli_solve_rejects_non_integer_max_iter ${solve} 2 "--max-iter = 2.5" --np 8 --max-iter 2.5)
  sphaml_cli_rejects(cli_solve_rejects_non_integer_np ${solve} 2 "--np = 1e3" --np 1e3)
  sphaml_cli_rejects(cli_solve_rejects_trailing_garbage ${solve} 2 "--eta = 0.2x" --np 8 --eta 0.2x)
  sphaml_cli_rejects(cli_solve_rejects_decimal_comma ${solve} 2 "--kappa = 1,5" --np 8 --kappa 1,5)
  sphaml_cli_rejects(cli_solve_rejects_negative_threads ${solve} 2 "--threads: Value -1" --np 8 --threads -1)
  sphaml_cli_rejects(cli_solve_rejects_np_overflowing_index ${solve} 2 "np = 100000 gives (np+1)^2 particles"
                     --np 100000)
  sphaml_cli_rejects(cli_solve_rejects_nan_eta ${solve} 2 "eta = nan, expected 0 <= eta < 0.5" --np 8 --eta nan)
  sphaml_cli_rejects(cli_solve_rejects_inf_kappa ${solve} 2 "kappa = inf, expected a positive finite" --np 8
                     --kappa inf)
  sphaml_cli_rejects(cli_solve_rejects_zero_tol ${solve} 2 "tolerance = 0, expected a positive" --np 8 --tol 0)
  sphaml_cli_rejects(cli_solve_rejects_negative_max_iter ${solve} 2 "max_iterations = -5, expected >= 1" --np 8
                     --max-iter -5)
  sphaml_cli_rejects(cli_solve_rejects_theta ${solve} 2 "theta = 2, expected 0 < theta < 1" --np 8 --solver aml
                     --theta 2)
  sphaml_cli_rejects(cli_solve_rejects_epsilon ${solve} 2 "epsilon = -1, expected a finite value >= 0" --np 8
                     --solver aml --epsilon -1)
  sphaml_cli_rejects(cli_solve_rejects_nu ${solve} 2 "nu1 = 0, nu2 = 0, expected" --np 8 --solver aml --nu1 0 --nu2 0)
  sphaml_cli_rejects(cli_solve_rejects_max_levels ${solve} 2 "max_levels = 0, expected >= 1" --np 8 --solver aml
                     --max-levels 0)
  sphaml_cli_rejects(cli_solve_rejects_backward_post_jacobi ${solve} 2 "backward_post needs a smoother with a backward sweep"
                     --np 8 --solver aml --smoother jacobi --backward-post)
  sphaml_cli_rejects(cli_solve_rejects_k_cycle_in_cg ${solve} 2 "the K-cycle is not a fixed linear operator" --np 8
                     --solver aml-cg --cycle K)
  sphaml_cli_rejects(cli_solve_rejects_p_max ${solve} 2 "max_elements = -1, expected >= 0" --np 8 --solver aml
                     --p-max -1)
  sphaml_cli_rejects(cli_solve_rejects_aggressive_levels ${solve} 2 "aggressive_levels = -1, expected >= 0" --np 8
                     --solver aml --aggressive-levels -1)
endif()
# The Python of every script test: Debian's first (the set-up gives it h5py and matplotlib).
find_program(SPHAML_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPHAML_PYTHON)
  find_program(SPHAML_PYTHON python3)
endif()
# The README's and the design page's code are the example files, and every relative link resolves.
if(SPHAML_PYTHON)
  add_test(NAME docs_match_examples COMMAND ${SPHAML_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py
           ${PROJECT_SOURCE_DIR})
endif()
sphaml_test(test_aml aml/test_aml.cpp aml/test_precision.cpp aml/test_mixed_precision.cpp aml/test_aggressive.cpp)
sphaml_test(test_parallel smoother/test_parallel_smoothers.cpp aml/test_split_policies.cpp aml/test_fast_paths.cpp)
sphaml_test(test_io io/test_io.cpp io/test_particle_files.cpp io/test_particle_solve.cpp)
target_link_libraries(test_io PRIVATE sphaml::io)
# ParaView opens the VTK XML files sphaml writes (.vtu and .vtp, every encoding) and finds their
# points, vertex cells and arrays bit for bit. Skipped (77) without pvpython: ParaView is not
# part of the set-up (too large for CI), so this runs where a developer has installed it.
add_executable(write_vtk_xml_samples io/write_vtk_xml_samples.cpp)
target_link_libraries(write_vtk_xml_samples PRIVATE sphaml::io sphaml_warnings)
add_test(NAME paraview_reads_vtk_xml
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/io/paraview_reads_vtk_xml.sh $<TARGET_FILE:write_vtk_xml_samples>
                 ${CMAKE_CURRENT_SOURCE_DIR}/io/paraview_reads_vtk_xml.py ${CMAKE_CURRENT_BINARY_DIR}/paraview_vtk_xml)
set_tests_properties(paraview_reads_vtk_xml PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# --solver auto is the default: it names its choice (lattice rows: lattice-cg; least squares: GMRES).
if(TARGET sphaml-solve)
  add_test(NAME cli_solve_auto_json COMMAND $<TARGET_FILE:sphaml-solve> --np 16 --json)
  set_tests_properties(cli_solve_auto_json PROPERTIES PASS_REGULAR_EXPRESSION
    "\"solver\":\"auto\".*\"tol\":1e-12,\"status\":\"converged\".*\"configuration\":\"lattice-cg\",\"configuration_reason\":\"symmetric")
  add_test(NAME cli_solve_auto_lsq2 COMMAND $<TARGET_FILE:sphaml-solve> --np 16 --eta 0.499999 --operator lsq2 --json)
  set_tests_properties(cli_solve_auto_lsq2 PROPERTIES PASS_REGULAR_EXPRESSION
    "\"status\":\"converged\".*\"configuration\":\"fast-gmres\",\"configuration_reason\":\"not symmetric")
endif()
# sphaml-tolerance on a tiny range writes both files; a bad tolerance is refused.
if(TARGET sphaml-tolerance)
  add_test(NAME tolerance_tiny COMMAND $<TARGET_FILE:sphaml-tolerance> --min-np 8 --max-np 16 --min-np-3d 4
           --max-np-3d 4 --tols 1e-8 1e-10 --out ${CMAKE_BINARY_DIR}/tolerance-tiny --quiet)
  add_test(NAME tolerance_tiny_files COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_BINARY_DIR}/tolerance-tiny/tolerance.md
           ${CMAKE_BINARY_DIR}/tolerance-tiny/tolerance.json)
  set_tests_properties(tolerance_tiny PROPERTIES FIXTURES_SETUP tolerance_tiny)
  set_tests_properties(tolerance_tiny_files PROPERTIES FIXTURES_REQUIRED tolerance_tiny PASS_REGULAR_EXPRESSION
    "\\| 1e-10 \\| [0-9.e-]+ \\| [0-9.]+ \\| [0-9]+ of 36 \\| [0-9]+ \\| [0-9]+ \\|.*\"rows\":\\[")
  sphaml_cli_rejects(cli_tolerance_rejects_zero_tol $<TARGET_FILE:sphaml-tolerance> 2 "tolerance = 0" --tols 0
                     --out ${CMAKE_BINARY_DIR}/tolerance-unused)
endif()
# sphaml-richardson: the whole section on Np 8 ... 32 (double and quad), checked against the
# exact solutions and charted; the unit-source scene (no exact solution in the library) against
# its Fourier series; bad ranges refused.
# sphaml-verify's test subset: 186 2D combinations (both operators, every disorder, domain,
# wall and conductivity, the one-call solver) at Np 32, 64, 128: no false `converged`, every
# combination at its expected order (exit 1 otherwise).
if(TARGET sphaml-verify)
  add_test(NAME verify_subset COMMAND $<TARGET_FILE:sphaml-verify> --subset --quiet)
  set_tests_properties(verify_subset PROPERTIES PASS_REGULAR_EXPRESSION "186 combinations, 0 false converged, 0 below")
  sphaml_cli_rejects(cli_verify_rejects_odd_np $<TARGET_FILE:sphaml-verify> 2 "resolutions must be even" --np2 16 33 64)
endif()
# sphaml-timestep on a tiny lattice: every policy (hypre too, where the build has it) over the
# same steps, BDF2's order on the quadratic field, the snapshots and their XDMF time series.
if(TARGET sphaml-timestep)
  set(tse ${CMAKE_BINARY_DIR}/timestep-tiny)
  file(MAKE_DIRECTORY ${tse})
  add_test(NAME timestep_tiny COMMAND $<TARGET_FILE:sphaml-timestep> --scene quadratic --walls mixed --np 16 --steps 6
           --dt 0.02 --speed 0.8 --order --reuse all --out ${tse}/steps.h5 --out-every 2 --json ${tse}/timestep.json)
  set_tests_properties(timestep_tiny PROPERTIES FIXTURES_SETUP timestep_tiny ENVIRONMENT OMP_WAIT_POLICY=passive)
  add_test(NAME timestep_tiny_checked COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/cli/check_timestep.py "-DARGS=${tse}/timestep.json;${tse}/steps.h5;2"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  add_test(NAME timestep_tiny_chart COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/plot_timestep.py "-DARGS=${tse}/timestep.json;${tse}/charts"
           "-DEXPECT_FILES=timestep.png;timestep_order.png" -DEXPECT_DIR=${tse}/charts
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  set_tests_properties(timestep_tiny_checked timestep_tiny_chart PROPERTIES FIXTURES_REQUIRED timestep_tiny
                       SKIP_REGULAR_EXPRESSION "SKIP: ")
  set(ts $<TARGET_FILE:sphaml-timestep>)
  sphaml_cli_rejects(cli_timestep_rejects_policy ${ts} 2 "--reuse: 'sometimes', expected fresh" --reuse sometimes)
  sphaml_cli_rejects(cli_timestep_rejects_dt ${ts} 2 "--dt" --dt -1)
  sphaml_cli_rejects(cli_timestep_rejects_out ${ts} 2 "expected a file name ending in .h5" --out steps.txt)
  # A vortex too fast for its step: RK4 over dt = 0.5 at U = 40 throws particles through the walls.
  sphaml_cli_rejects(cli_timestep_rejects_escape ${ts} 1 "outside the walls" --np 8 --steps 1 --dt 0.5 --speed 40
                     --reuse fresh)
endif()
# sphaml-bench-reuse on a tiny lattice: C1 and C2 give one matrix, every solve converges.
if(TARGET sphaml-bench-reuse)
  add_test(NAME bench_reuse_tiny COMMAND $<TARGET_FILE:sphaml-bench-reuse> --np 16 --repetitions 1)
  set_tests_properties(bench_reuse_tiny PROPERTIES PASS_REGULAR_EXPRESSION "\\| 50 % \\| [0-9.]+ \\| [0-9]+ \\|"
                       ENVIRONMENT OMP_WAIT_POLICY=passive)
endif()
if(TARGET sphaml-richardson)
  set(rre ${CMAKE_BINARY_DIR}/richardson-tiny)
  add_test(NAME richardson_tiny COMMAND $<TARGET_FILE:sphaml-richardson> --all --max-np 32 --quad-max-np 32
           --out ${rre} --quiet)
  set_tests_properties(richardson_tiny PROPERTIES FIXTURES_SETUP richardson_tiny)
  add_test(NAME richardson_tiny_checked COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/cli/check_richardson.py "-DARGS=all;${rre}/richardson.json"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  add_test(NAME richardson_tiny_chart COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/plot_richardson.py "-DARGS=${rre}/richardson.json;${rre}/charts"
           -DEXPECT_FILES=richardson.png -DEXPECT_DIR=${rre}/charts -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  add_test(NAME richardson_unit_source COMMAND $<TARGET_FILE:sphaml-richardson> --case unit-source --max-np 128
           --json ${rre}-unit-source.json --quiet)
  set_tests_properties(richardson_unit_source PROPERTIES FIXTURES_SETUP richardson_unit_source)
  add_test(NAME richardson_unit_source_series COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/cli/check_richardson.py "-DARGS=unit-source;${rre}-unit-source.json"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  set_tests_properties(richardson_tiny_checked richardson_tiny_chart PROPERTIES FIXTURES_REQUIRED richardson_tiny
                       SKIP_REGULAR_EXPRESSION "SKIP: ")
  set_tests_properties(richardson_unit_source_series PROPERTIES FIXTURES_REQUIRED richardson_unit_source
                       SKIP_REGULAR_EXPRESSION "SKIP: ")
  sphaml_cli_rejects(cli_richardson_rejects_np $<TARGET_FILE:sphaml-richardson> 2
                     "--min-np = 12, expected a multiple of 8" --min-np 12 --quiet)
  sphaml_cli_rejects(cli_richardson_rejects_short_range $<TARGET_FILE:sphaml-richardson> 2
                     "--max-np = 16, expected >= 4 x --min-np = 32" --max-np 16 --quiet)
  sphaml_cli_rejects(cli_richardson_rejects_case $<TARGET_FILE:sphaml-richardson> 2
                     "--case = 'C3', expected C1, C2 or unit-source" --case C3 --quiet)
  sphaml_cli_rejects(cli_richardson_rejects_order $<TARGET_FILE:sphaml-richardson> 2
                     "first_order = -1.000000, expected > 0" --first-order -1 --quiet)
  set_tests_properties(richardson_tiny richardson_unit_source PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
endif()
# facade_bench.py on a tiny matrix: every configuration runs, both files are written.
if(TARGET sphaml-solve)
  if(SPHAML_PYTHON)
    add_test(NAME facade_bench_tiny COMMAND ${SPHAML_PYTHON} ${PROJECT_SOURCE_DIR}/bench/scripts/facade_bench.py
             --solve $<TARGET_FILE:sphaml-solve> --np 16 --repetitions 1 --out ${CMAKE_BINARY_DIR}/facade-tiny/facade
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endif()

# The study on a tiny sweep: a complete results file, every chart drawn from it.
if(TARGET sphaml-study)
  set(tiny ${CMAKE_BINARY_DIR}/study-tiny)
  add_test(NAME study_tiny_sweep COMMAND $<TARGET_FILE:sphaml-study> --out ${tiny} --max-np 32 --single-max-np 32
           --scaling-np 16 --levels-np 16 --heat-max-np-3d 16 --quiet)
  set_tests_properties(study_tiny_sweep PROPERTIES FIXTURES_SETUP study_tiny)
  add_test(NAME study_tiny_file_complete COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/check_study.py -DARGS=${tiny}/study.h5
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  add_test(NAME study_tiny_charts COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/plot_study.py "-DARGS=${tiny}/study.h5;${tiny}/charts"
           -DEXPECT_FILES=speed_accuracy.png;time_vs_particles.png;speedup.png;history.png;levels.png;fields.png;thread_scaling.png
           -DEXPECT_DIR=${tiny}/charts -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  # The tiny sweep's 3D section (Np 8 ... 32): its speed-against-accuracy chart.
  add_test(NAME study_tiny_charts_3d COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/plot_study_3d.py "-DARGS=${tiny}/study3d.h5;${tiny}/charts-3d"
           -DEXPECT_FILES=speed_accuracy_3d.png -DEXPECT_DIR=${tiny}/charts-3d -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  # Its heat section (2D Np 8 ... 32, 3D Np 8 and 16): the file complete, the least-squares order, both charts.
  add_test(NAME study_tiny_heat_complete COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/check_study.py "-DARGS=--heat;${tiny}/heat.h5"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  add_test(NAME study_tiny_charts_heat COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/plot_study_heat.py "-DARGS=${tiny}/heat.h5;${tiny}/charts-heat"
           -DEXPECT_FILES=speed_accuracy_heat.png;iterations_heat.png -DEXPECT_DIR=${tiny}/charts-heat
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  set_tests_properties(study_tiny_file_complete study_tiny_charts study_tiny_charts_3d study_tiny_heat_complete
                       study_tiny_charts_heat PROPERTIES
                       FIXTURES_REQUIRED study_tiny SKIP_REGULAR_EXPRESSION "SKIP: ")
  add_test(NAME cli_study_rejects_unwritable COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:sphaml-study>
           "-DARGS=--out;/proc/sphaml-cannot-write;--max-np;8;--quiet" -DEXPECT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  add_test(NAME cli_study_rejects_bad_range COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:sphaml-study>
           "-DARGS=--min-np;64;--max-np;8" -DEXPECT=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)

  set(study $<TARGET_FILE:sphaml-study>)
  set(quick --min-np 8 --max-np 8 --single-max-np 8 --scaling-np 8 --levels-np 8 --quiet) # a whole study in ~0.2 s
  set(scratch ${CMAKE_BINARY_DIR}/cli-study)
  # `guard` would stop a run at once (with another message) should a bad option ever parse.
  set(guard --out ${scratch}/unused --quiet --single-budget -1)
  sphaml_cli_rejects(cli_study_rejects_unknown_option ${study} 2 "not expected: --bogus" ${guard} --bogus)
  sphaml_cli_rejects(cli_study_rejects_missing_value ${study} 2 "--max-np: 1 required INT missing" ${guard} --max-np)
  sphaml_cli_rejects(cli_study_rejects_missing_out ${study} 2 "--out: 1 required TEXT missing" --single-budget -1 --out)
  sphaml_cli_rejects(cli_study_rejects_non_numeric_np ${study} 2 "--max-np = abc" ${guard} --max-np abc)
  sphaml_cli_rejects(cli_study_rejects_non_numeric_eta ${study} 2 "--eta = x" ${guard} --eta x)
  sphaml_cli_rejects(cli_study_rejects_non_numeric_budget ${study} 2 "--single-budget = fast"
                     --out ${scratch}/unused --min-np 64 --max-np 8 --single-budget fast)
  sphaml_cli_rejects(cli_study_rejects_eta_range ${study} 2 "--eta = 0.7, expected 0 <= eta < 0.5"
                     --out ${scratch}/unused ${quick} --eta 0.7)
  sphaml_cli_rejects(cli_study_rejects_unknown_section ${study} 2 "--sections: fluid not in {paper,heat}"
                     ${guard} --sections fluid)
  sphaml_cli_rejects(cli_study_rejects_heat_range ${study} 2 "--heat-max-np = 8, --heat-max-np-3d = 32, expected >= --min-np = 16"
                     --out ${scratch}/unused --min-np 16 --max-np 32 --heat-max-np 8 --quiet)
  # An output path that cannot be written: below a file, and an existing regular file.
  sphaml_cli_rejects(cli_study_rejects_out_below_a_file ${study} 1
                     "cannot create output directory /dev/null/results" --out /dev/null/results ${quick})
  sphaml_cli_rejects(cli_study_rejects_out_is_a_file ${study} 1 "cannot create output directory"
                     --out ${CMAKE_CURRENT_BINARY_DIR}/CTestTestfile.cmake ${quick})
  # A full disk: the HDF5 file (writes past 64 KiB fail) or the summary (/dev/full) cannot be
  # written — exit 1, one line, no file under the final name.
  add_test(NAME cli_study_disk_full_results COMMAND ${CMAKE_COMMAND} -DCMD=${study} -DDIR=${scratch}/disk-full-h5
           -DFSIZE_BLOCKS=128 "-DARGS=${quick}" "-DABSENT=study.h5;study.xdmf;summary.md"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_disk_full.cmake)
  add_test(NAME cli_study_disk_full_summary COMMAND ${CMAKE_COMMAND} -DCMD=${study} -DDIR=${scratch}/disk-full-md
           -DDEV_FULL=summary.md.tmp "-DARGS=${quick}" -DABSENT=summary.md "-DPRESENT=study.h5;study.xdmf"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_disk_full.cmake)
  # A run killed with SIGKILL partway leaves the previous study.h5 intact and no partial file.
  add_test(NAME cli_study_killed_leaves_no_partial_file
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/study_killed.sh ${study} ${scratch}/killed)
  # These run the (quick) study: OpenMP threads that sleep instead of spinning keep them fast
  # while other tests load both cores (measured 0.4 s alone, up to minutes when spinning).
  set_tests_properties(cli_study_disk_full_results cli_study_disk_full_summary cli_study_killed_leaves_no_partial_file
                       PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
endif()
# The 3D scripts on tiny sweeps: the study's tables and speed-against-accuracy chart, and the
# AML configuration survey (tables and failures), from sphaml-solve --dim 3.
if(TARGET sphaml-solve)
  add_test(NAME study_3d_tiny COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/study_3d.py
           "-DARGS=$<TARGET_FILE:sphaml-solve>;--np;8;16;--threads;1;--out;${CMAKE_BINARY_DIR}/study-3d/study"
           -DEXPECT_FILES=study.png -DEXPECT_DIR=${CMAKE_BINARY_DIR}/study-3d -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  add_test(NAME aml_3d_survey_tiny COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/aml_3d_survey.py
           "-DARGS=$<TARGET_FILE:sphaml-solve>;--np;8;--threads;1;--splits;rs;hmis;--interpolations;extended-i;--p-max;4;--out;${CMAKE_BINARY_DIR}/survey-3d/survey"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  set_tests_properties(study_3d_tiny aml_3d_survey_tiny PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP: " ENVIRONMENT OMP_WAIT_POLICY=passive)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/stability.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/peers.cmake)

# The MPI component (sphaml::mpi) under mpiexec with 1, 2 and 3 ranks, oversubscribed on a
# 2-core machine, one OpenMP thread a rank. Only where MPI and hypre were found.
if(TARGET sphaml_mpi)
  add_executable(test_mpi mpi/test_mpi.cpp)
  target_link_libraries(test_mpi PRIVATE sphaml::mpi Catch2::Catch2 sphaml_warnings)
  set(sphaml_mpiexec_flags ${MPIEXEC_PREFLAGS})
  set(sphaml_mpi_env OMP_NUM_THREADS=1)
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE sphaml_mpiexec_version ERROR_QUIET)
  if(sphaml_mpiexec_version MATCHES "Open MPI|OpenRTE")
    # Open MPI: more ranks than cores, as root (CI runs as root), shared memory without ptrace.
    list(APPEND sphaml_mpiexec_flags --oversubscribe)
    list(APPEND sphaml_mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
         OMPI_MCA_btl_vader_single_copy_mechanism=none)
  endif()
  if(TARGET sphaml-solve-mpi)
    set(solve_mpi ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 3 ${sphaml_mpiexec_flags} $<TARGET_FILE:sphaml-solve-mpi>)
    add_test(NAME cli_solve_mpi_json_3d COMMAND ${solve_mpi} --dim 3 --np 12 --eta 0.499999 --case C2 --json)
    # 11^3 unknowns in slabs of 4, 4 and 3 planes; rank 0 alone prints.
    set_tests_properties(cli_solve_mpi_json_3d PROPERTIES ENVIRONMENT "${sphaml_mpi_env}" PROCESSORS 2
      PASS_REGULAR_EXPRESSION "^\\{\"case\":\"C2\",.*\"dim\":3,.*\"n\":1331,.*\"ranks\":3,.*\"rank_rows_min\":363,\"rank_rows_max\":484,.*\"status\":\"converged\"[^\n]*\\}\n$")
    add_test(NAME cli_solve_mpi_json_lsq2 COMMAND ${solve_mpi} --np 32 --eta 0.499999 --operator lsq2 --json)
    set_tests_properties(cli_solve_mpi_json_lsq2 PROPERTIES ENVIRONMENT "${sphaml_mpi_env}" PROCESSORS 2
      PASS_REGULAR_EXPRESSION "^\\{\"case\":\"C1\",\"operator\":\"lsq2\",.*\"n\":961,.*\"solver\":\"boomeramg-flexgmres\",\"ranks\":3,.*\"status\":\"converged\"")
    # --h5 from 3 ranks, slab and curve partitions: the files hold every particle once, and agree.
    if(TARGET sphaml::mpi_io AND SPHAML_PYTHON)
      foreach(case "2;32" "3;8")
        list(GET case 0 dim)
        list(GET case 1 np)
        add_test(NAME cli_solve_mpi_h5_${dim}d
          COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON} -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/cli/check_mpi_h5.py
                  "-DARGS=${CMAKE_CURRENT_BINARY_DIR}/mpi_h5_${dim}d;${dim};${np};0.499999;${solve_mpi}"
                  -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
        set_tests_properties(cli_solve_mpi_h5_${dim}d PROPERTIES ENVIRONMENT "${sphaml_mpi_env}" PROCESSORS 2
          TIMEOUT 300 SKIP_REGULAR_EXPRESSION "SKIP:")
      endforeach()
    endif()
    # Bad input: every rank refuses it with the same error, rank 0 says it once, the job exits 2.
    foreach(bad "np;3|expected at most np - 1 = 2" "eta;0.5|eta = 0.5, expected 0 <= eta < 0.5"
                "theta;1.5|theta = 1.5" "case;insulated|scenes with Neumann walls run on one process")
      string(REPLACE "|" ";" bad "${bad}")
      list(GET bad 0 option)
      list(GET bad 1 value)
      list(GET bad 2 message)
      add_test(NAME cli_solve_mpi_rejects_${option}
        COMMAND ${CMAKE_COMMAND} "-DCMD=${MPIEXEC_EXECUTABLE}"
                "-DARGS=${MPIEXEC_NUMPROC_FLAG};3;${sphaml_mpiexec_flags};$<TARGET_FILE:sphaml-solve-mpi>;--${option};${value}"
                -DEXPECT=2 -DLAUNCHER_REPORT=ON "-DMESSAGE=${message}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
      set_tests_properties(cli_solve_mpi_rejects_${option} PROPERTIES ENVIRONMENT "${sphaml_mpi_env}" PROCESSORS 2
        TIMEOUT 120)
    endforeach()
  endif()
  # find_package(sphaml COMPONENTS mpi) from the installed tree, run on 2 ranks.
  add_test(NAME consumer_find_package_mpi
    COMMAND ${CMAKE_CTEST_COMMAND}
      --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer_mpi ${CMAKE_BINARY_DIR}/consumer-mpi-build
      --build-generator ${CMAKE_GENERATOR}
      --build-options -DCMAKE_PREFIX_PATH=${sphaml_install_prefix} -DCMAKE_BUILD_TYPE=Release
      --test-command ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${sphaml_mpiexec_flags} sphaml_consumer_mpi)
  set_tests_properties(consumer_find_package_mpi PROPERTIES FIXTURES_REQUIRED sphaml_installed
    ENVIRONMENT "${sphaml_mpi_env}" PROCESSORS 2 PASS_REGULAR_EXPRESSION "consumer mpi: converged")
  foreach(ranks 1 2 3)
    add_test(NAME mpi_ranks_${ranks}
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${sphaml_mpiexec_flags} $<TARGET_FILE:test_mpi>)
    set_tests_properties(mpi_ranks_${ranks} PROPERTIES TIMEOUT 300 ENVIRONMENT "${sphaml_mpi_env}"
      PROCESSORS 2)
  endforeach()
endif()

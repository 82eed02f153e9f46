# sphaml-study --stability on a tiny sweep: both files complete, every chart drawn from it.
if(TARGET sphaml-study)
  set(stab ${CMAKE_CURRENT_BINARY_DIR}/study-stability)
  add_test(NAME stability_tiny_sweep COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=2 $<TARGET_FILE:sphaml-study>
           --stability --stability-np 8 16 --stability-single-np 8 --stability-repetitions 2 --stability-seeds 1 2
           --stability-np-3d 16 --out ${stab} --quiet)
  set_tests_properties(stability_tiny_sweep PROPERTIES FIXTURES_SETUP stability_tiny)
  add_test(NAME stability_tiny_summary COMMAND ${CMAKE_COMMAND} -DFILE=${stab}/stability.md
           "-DPATTERNS=## Flagged runs;[0-9]+ flagged of 1116 runs;\\| eta_kappa \\| 16 \\| 0.499999 \\| 2 \\| 2 \\| quintic \\| lsq2;\\| gss_threads \\| 8 \\|;\\| smoother_cycle \\| 16 \\| .* AML F\\(1,1\\) jacobi w=0.5;\\| aml_3d \\| 16 \\| 0.499999 \\| .* AML-CG V\\(1,1\\) hybrid-gs, pmis \\+ extended-i P_max 4;\\| aml_3d \\| 16 \\| 0.499999 \\| .* hmis \\+ extended-i P_max 4, aggressive 1 \\(multipass P_max 4\\);\\| conductivity \\| 16 \\| 0.499999 \\| .* AML-CG V\\(2,2\\) sgs, k2=1e\\+06 interface;\\| neumann heated-wall \\| 0.499999 \\| 1 \\| 1 \\| quintic \\| lsq2 \\| 8 \\|;\\| precision \\| 16 \\| 0.499999 \\| 1 \\| 1.5 \\| quintic \\| lsq2 \\| 0.5 \\| 0.35 \\| AML-GMRES V\\(1,1\\) hybrid-gs, coarse-float \\| 1 \\| converged;\\| precision \\| 16 \\| 0 \\| 1 \\| 1 \\| quintic \\| brookshaw \\| 0.25 \\| 0.35 \\| AML-CG V\\(1,1\\) hybrid-gs, mixed \\| 1 \\| converged"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_text.cmake)
  add_test(NAME stability_tiny_charts COMMAND ${CMAKE_COMMAND} -DPYTHON=${SPHAML_PYTHON}
           -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/scripts/plot_stability.py "-DARGS=${stab}/stability.h5;${stab}/charts"
           -DEXPECT_FILES=stability_theta_epsilon.png;stability_eta_kappa.png;stability_accuracy.png;stability_smoothers.png;stability_gss_threads.png;stability_conductivity.png
           -DEXPECT_DIR=${stab}/charts -P ${CMAKE_CURRENT_SOURCE_DIR}/run_python.cmake)
  set_tests_properties(stability_tiny_summary stability_tiny_charts PROPERTIES FIXTURES_REQUIRED stability_tiny)
  set_tests_properties(stability_tiny_charts PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP: ")
endif()

# A parameter refused at the first solve (after the results file was opened) leaves neither
# the file nor its temporary behind.
if(TARGET sphaml-study)
  foreach(mode IN ITEMS study stability)
    set(dir ${CMAKE_CURRENT_BINARY_DIR}/refused-${mode})
    set(extra)
    set(file study.h5)
    if(mode STREQUAL "stability")
      set(extra --stability --stability-np 8 --stability-seeds 1)
      set(file stability.h5)
    endif()
    add_test(NAME cli_${mode}_refused_theta_leaves_no_temporary COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:sphaml-study>
             "-DARGS=--out;${dir};--max-np;8;--theta;2;--quiet;${extra}" -DEXPECT=2 "-DMESSAGE=theta = 2"
             "-DABSENT=${dir}/${file}.tmp;${dir}/${file}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  endforeach()
endif()

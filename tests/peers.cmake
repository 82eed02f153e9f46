# sphaml-bench-peers (built only when hypre is found) checks on every run that the matrix and
# right-hand side handed to hypre and Eigen equal ours entry by entry; these run it small, and
# prove the check fires. Not under sanitizers: OpenMPI's plugins leak at exit (not ours).
if(TARGET sphaml-bench-peers AND NOT SPHAML_SANITIZE)
  add_test(NAME bench_peers_self_check
           COMMAND sphaml-bench-peers --np 32 --repetitions 1 --threads 1 --quiet --spmv-seconds 0.05)
  add_test(NAME bench_peers_self_check_3d
           COMMAND sphaml-bench-peers --dim 3 --np 8 --repetitions 1 --threads 1 --quiet --spmv-seconds 0.05)
  # --only runs just the configurations it names and lists the others as skipped; a bad key is refused
  add_test(NAME bench_peers_only_aggressive
           COMMAND sphaml-bench-peers --dim 3 --np 8 --eta 0 --repetitions 1 --threads 1 --quiet --spmv-seconds 0.05
                   --only hypre-pcg-boomeramg-agg1 sphaml-aml-cg-agg1)
  set_tests_properties(bench_peers_only_aggressive PROPERTIES PASS_REGULAR_EXPRESSION
    "sphaml AML-CG fast RS, direct V\\(1,1\\) hybrid GS \\| 1 \\| 0 \\| skipped: not in --only.*sphaml AML-CG fast PMIS, aggressive 1 level \\(multipass\\), ext\\+i V\\(1,1\\) hybrid GS \\| 1 \\| 1 \\| [0-9]")
  add_test(NAME bench_peers_rejects_unknown_only COMMAND sphaml-bench-peers --only bogus)
  set_tests_properties(bench_peers_rejects_unknown_only PROPERTIES PASS_REGULAR_EXPRESSION "--only: bogus not in")
  add_test(NAME bench_peers_self_check_catches_mismatch
           COMMAND sphaml-bench-peers --np 32 --repetitions 1 --threads 1 --quiet --inject-mismatch)
  set_tests_properties(bench_peers_self_check_catches_mismatch PROPERTIES PASS_REGULAR_EXPRESSION "SELF-CHECK FAILED")
endif()

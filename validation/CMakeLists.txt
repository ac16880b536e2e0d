# Validation cases. The Hole Erosion Test campaign (validation/het/workflow, Snakemake) runs at full
# scale in ci/report; ctest runs it on its smoke configuration (every rule: packing, drilling, bonded
# coupled runs, per-run analysis, the ensemble report; removal accounting checked) under the label
# `validation`.
add_test(NAME validation.het.smoke
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/het/case.py --lbde $<TARGET_FILE:lbde>
          --reports ${CMAKE_BINARY_DIR}/reports --mode smoke --work ${CMAKE_CURRENT_BINARY_DIR}/work/het-smoke
          --cores 1)
set_tests_properties(validation.het.smoke PROPERTIES LABELS validation ENVIRONMENT "MPLBACKEND=Agg;OMP_NUM_THREADS=1"
  TIMEOUT 600)

# The workflow's cluster code path (the shipped Slurm profile with a local stand-in for Slurm: the
# job-state sources a one-node cluster cannot show) and the resume of a killed run from its checkpoint.
add_test(NAME validation.het.workflow
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/het/workflow/tests
          --ignore=${CMAKE_CURRENT_SOURCE_DIR}/het/workflow/tests/test_real_slurm.py)
set_tests_properties(validation.het.workflow PROPERTIES LABELS validation
  ENVIRONMENT "MPLBACKEND=Agg;OMP_NUM_THREADS=1;LBDE=$<TARGET_FILE:lbde>" TIMEOUT 900)

# The campaign on a real one-node Slurm started by the test (Debian's munge, slurmctld, slurmd): the
# README's command, and a run cancelled, slurmd restarted, Snakemake killed. Without root or the
# packages pytest skips it with the reason, and ctest reports it skipped (never passed).
# pytest --basetemp needs its parent: the real-Slurm test starts first (COST), before any other test
# has made the work folder of a fresh build tree.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME validation.het.slurm
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -s -p no:cacheprovider
          --basetemp=${CMAKE_CURRENT_BINARY_DIR}/work/het-slurm ${CMAKE_CURRENT_SOURCE_DIR}/het/workflow/tests/test_real_slurm.py)
set_tests_properties(validation.het.slurm PROPERTIES LABELS validation
  ENVIRONMENT "MPLBACKEND=Agg;OMP_NUM_THREADS=1;LBDE=$<TARGET_FILE:lbde>" TIMEOUT 900
  COST 1000  # about 4 min, mostly waiting on Slurm: started first, beside the other tests
  SKIP_REGULAR_EXPRESSION "SKIPPED \\[[0-9]+\\] .*no real Slurm")

# The HET analysis chain (diameter, rate, least-squares fits, Bonelli-Brivois synthetic series to 1e-6) and the
# ensemble statistics (bootstrap intervals, censoring, verdicts).
add_test(NAME validation.het.analysis.pytest
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/het/analysis/tests)
set_tests_properties(validation.het.analysis.pytest PROPERTIES LABELS unit ENVIRONMENT MPLBACKEND=Agg TIMEOUT 300)

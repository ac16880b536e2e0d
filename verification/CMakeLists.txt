# Verification suite: every fluid case runs as a ctest in gate mode (label "verification"), and
# compares its figures with its committed gate-mode baseline (<case>/baseline.json): a figure worse
# than its baseline beyond its tolerance fails the case. The harness unit tests run as
# "harness.pytest" (label "unit", JUnit XML in build/<preset>/junit/harness-pytest.xml);
# "verification.baseline_gate_can_fail" shows on a real case that a stricter baseline fails it.
# Full sweeps and the report index: verification/run_all.py --mode full (ci/report).
set(LBDE_VERIFICATION_CASES poiseuille couette zouhe_channel)

foreach(case IN LISTS LBDE_VERIFICATION_CASES)
  add_test(NAME verification.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${case}/case.py
                   --lbde $<TARGET_FILE:lbde> --reports ${CMAKE_BINARY_DIR}/reports --mode gate
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work/${case})
  set_tests_properties(verification.${case} PROPERTIES
                       LABELS verification ENVIRONMENT MPLBACKEND=Agg TIMEOUT 600)
endforeach()

add_test(NAME harness.pytest
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                 --junitxml=${CMAKE_BINARY_DIR}/junit/harness-pytest.xml
                 ${CMAKE_CURRENT_SOURCE_DIR}/harness/tests)
set_tests_properties(harness.pytest PROPERTIES LABELS unit ENVIRONMENT MPLBACKEND=Agg TIMEOUT 300)

# The baseline gate can fail: poiseuille in gate mode against a copy of its committed baseline made
# stricter than the solver must exit 1 with one WORSE line per tightened figure
# (harness/gate_selftest.py checks the exit status and the lines).
add_test(NAME verification.baseline_gate_can_fail
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/harness/gate_selftest.py
                 --case poiseuille --lbde $<TARGET_FILE:lbde>
                 --reports ${CMAKE_CURRENT_BINARY_DIR}/work/gate_selftest/reports
                 --work ${CMAKE_CURRENT_BINARY_DIR}/work/gate_selftest)
set_tests_properties(verification.baseline_gate_can_fail PROPERTIES
                     LABELS verification ENVIRONMENT MPLBACKEND=Agg TIMEOUT 600)

# The DEM verification cases live in their own folder, added when present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dem/CMakeLists.txt)
  add_subdirectory(dem)
endif()

# DEM verification cases (DEM-only scenes through `lbde run`), gate mode, label "verification".
foreach(case IN ITEMS dem_impact dem_damped_impact dem_oblique_impact dem_bond dem_gas dem_stability)
  add_test(NAME verification.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${case}/case.py
                   --lbde $<TARGET_FILE:lbde> --reports ${CMAKE_BINARY_DIR}/reports --mode gate
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work/${case})
  set_tests_properties(verification.${case} PROPERTIES
                       LABELS verification ENVIRONMENT MPLBACKEND=Agg TIMEOUT 600)
endforeach()

# LB-DE coupling verification cases (solver/coupling), gate mode, label "verification".
# lbde_coupling_probe runs a coupled scene through sim::Model and measures the exact momentum and
# mass balances of the coupling and its timers (coupling_conservation/probe.cpp).
add_executable(lbde_coupling_probe coupling_conservation/probe.cpp)
target_link_libraries(lbde_coupling_probe PRIVATE lbde_sim)
foreach(case IN ITEMS disk_drag moving_disk disk_torque coupling_conservation free_disk)
  add_test(NAME verification.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${case}/case.py
                   --lbde $<TARGET_FILE:lbde> --reports ${CMAKE_BINARY_DIR}/reports --mode gate
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work/${case})
  set_tests_properties(verification.${case} PROPERTIES LABELS verification TIMEOUT 900
                       ENVIRONMENT "MPLBACKEND=Agg;LBDE_COUPLING_PROBE=$<TARGET_FILE:lbde_coupling_probe>")
endforeach()

# Performance benchmark (solver/bench/lbde_bench, verification/performance/case.py). Gate mode runs
# `lbde_bench --smoke`: it checks that the benchmark runs and writes its JSON and that the LB state
# is bitwise identical with 1 and 2 threads; timings are never judged. Label "benchmark".
if(TARGET lbde_bench)
  add_test(NAME performance.benchmark
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/performance/case.py
                   --lbde $<TARGET_FILE:lbde> --reports ${CMAKE_BINARY_DIR}/reports --mode gate
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work/performance)
  set_tests_properties(performance.benchmark PROPERTIES LABELS benchmark
                       ENVIRONMENT "MPLBACKEND=Agg;LBDE_BENCH=$<TARGET_FILE:lbde_bench>" TIMEOUT 900)
endif()

# Stability on hard cases (verification/stability/case.py): BGK/TRT stability maps over lambda and Mach
# on a doubly periodic shear wave and the disk-drag scene, hard-input refusals, divergence-scan cost. Gate mode
# runs a coarse map; label "verification".
add_test(NAME verification.stability
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stability/case.py
                 --lbde $<TARGET_FILE:lbde> --reports ${CMAKE_BINARY_DIR}/reports --mode gate
                 --work ${CMAKE_CURRENT_BINARY_DIR}/work/stability)
set_tests_properties(verification.stability PROPERTIES LABELS verification ENVIRONMENT MPLBACKEND=Agg TIMEOUT 600)

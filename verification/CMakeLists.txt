# Verification suite: every case of cases.txt runs as a ctest in gate mode (label "verification"), and
# compares its figures with its committed gate-mode baseline (<case>/baseline.json): a figure worse
# than its baseline beyond its tolerance fails the case. The harness unit tests run as
# "harness.pytest" (label "unit", JUnit XML in build/<preset>/junit/harness-pytest.xml);
# "verification.baseline_gate_can_fail" shows on a real case that a stricter baseline fails it.
# Full sweeps and the report index: verification/run_all.py --mode full (ci/report).

# lbde_coupling_probe runs a coupled scene through sim::Model and measures the exact momentum and
# mass balances of the coupling and its timers (coupling_conservation/probe.cpp).
add_executable(lbde_coupling_probe coupling_conservation/probe.cpp)
target_link_libraries(lbde_coupling_probe PRIVATE lbde_sim)

# One ctest per line of cases.txt: verification.<case>, its label and timeout. The performance case
# (label "benchmark", gate mode = `lbde_bench --smoke`: it runs and its LB state is bitwise identical
# with 1 and 2 threads; timings never judged) needs lbde_bench.
set(LBDE_CASE_ENV "MPLBACKEND=Agg;LBDE_COUPLING_PROBE=$<TARGET_FILE:lbde_coupling_probe>;LBDE_OPERATOR=$<TARGET_FILE:lbde_operator>;LBDE_DEM_MODES=$<TARGET_FILE:lbde_dem_modes>;LBDE_ROTATING_REFERENCE=$<TARGET_FILE:lbde_rotating_reference>")
if(TARGET lbde_bench)
  string(APPEND LBDE_CASE_ENV ";LBDE_BENCH=$<TARGET_FILE:lbde_bench>")
endif()
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/cases.txt LBDE_CASE_LINES REGEX "^[a-z]")
foreach(line IN LISTS LBDE_CASE_LINES)
  string(REGEX REPLACE "[ \t]+" ";" fields "${line}")
  list(GET fields 0 case)
  list(GET fields 1 label)
  list(GET fields 2 timeout)
  if("bench" IN_LIST fields AND NOT TARGET lbde_bench)
    continue()
  endif()
  add_test(NAME verification.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${case}/case.py
                   --lbde $<TARGET_FILE:lbde> --reports ${CMAKE_BINARY_DIR}/reports --mode gate
                   --work ${CMAKE_CURRENT_BINARY_DIR}/work/${case})
  set_tests_properties(verification.${case} PROPERTIES LABELS ${label} TIMEOUT ${timeout}
                       ENVIRONMENT "${LBDE_CASE_ENV}")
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

# lbde_operator builds the solver's one-step LB operator from lb::Fluid::step() and analyses it
# with Eigen (operator/): Fourier symbol, dispersion, linear stability, exact steady states.
add_executable(lbde_operator operator/operator_main.cpp operator/solver_step.cpp operator/lattice_symbol.cpp
  operator/fluid_spec.cpp operator/spectra.cpp operator/periodic_check.cpp operator/dispersion.cpp
  operator/growth.cpp operator/steady_state.cpp)
target_link_libraries(lbde_operator PRIVATE lbde_lb lbde_coupling Eigen3::Eigen nlohmann_json::nlohmann_json)

# lbde_dem_modes: normal modes of bonded packings (Eigen's generalized self-adjoint solver) against
# the DE engine's critical step and its runs (dem_modes/).
add_executable(lbde_dem_modes dem_modes/modes_main.cpp dem_modes/stiffness.cpp)
target_link_libraries(lbde_dem_modes PRIVATE lbde_dem Eigen3::Eigen nlohmann_json::nlohmann_json)

# lbde_rotating_reference: analytic transients of rotating circular walls (GSL's Bessel functions,
# quadrature and Brent root finder) for the rotating_walls case.
add_executable(lbde_rotating_reference rotating_walls/transient_reference.cpp)
target_link_libraries(lbde_rotating_reference PRIVATE GSL::gsl nlohmann_json::nlohmann_json)

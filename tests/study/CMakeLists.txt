gr_test(test_sweep SOURCES test_sweep.c LIBS gr_config gr_study gr_solve gr_analysis gr_model)
gr_test(test_gear_lyapunov SOURCES test_gear_lyapunov.c LIBS gr_config gr_study gr_modal gr_solve gr_analysis gr_model)
gr_test(test_criteria SOURCES test_criteria.c LIBS gr_study gr_modal)
gr_test(test_gear_orbit SOURCES test_gear_orbit.c LIBS gr_config gr_study gr_orbit gr_modal gr_solve gr_analysis gr_model)
gr_test(test_memory_estimate SOURCES test_memory_estimate.c LIBS gr_config gr_study gr_modal gr_solve gr_analysis gr_model)
gr_test(test_reduce_sparse SOURCES test_reduce_sparse.c LIBS gr_config gr_study gr_modal gr_solve gr_analysis gr_model)
# The settledness check is module-internal (sweep_internal.h).
gr_test(test_sweep_settled SOURCES test_sweep_settled.c LIBS gr_study gr_analysis)
target_include_directories(test_sweep_settled PRIVATE ${PROJECT_SOURCE_DIR}/src/study)
# Gear loads of sweeps (docs/gear-loads.md); the journal round trip uses the chunk records (sweep_internal.h).
gr_test(test_gear_loads SOURCES test_gear_loads.c LIBS gr_config gr_study gr_modal gr_solve gr_analysis gr_model)
target_include_directories(test_gear_loads PRIVATE ${PROJECT_SOURCE_DIR}/src/study)
gr_test(test_response_unbalance SOURCES test_response_unbalance.c LIBS gr_config gr_study gr_modal gr_solve gr_analysis gr_model)
gr_test(test_min_log_dec SOURCES test_min_log_dec.c LIBS gr_config gr_study gr_modal gr_model)
gr_test(test_harmonic SOURCES test_harmonic.c LIBS gr_config gr_study gr_orbit gr_modal gr_solve gr_analysis gr_model)
gr_test(test_map SOURCES test_map.c LIBS gr_config gr_study gr_orbit gr_modal gr_solve gr_analysis gr_model)
gr_test(test_harmonic_orbit SOURCES test_harmonic_orbit.c LIBS gr_config gr_study gr_orbit gr_modal gr_solve gr_analysis gr_model)
# Long integrations run in the Release pass only (CI's 20 minutes); their code paths run under the
# sanitizers through test_cli and test_report_run (gear loads), test_gear_orbit and test_continuation_run
# (shooting, continuation) and test_harmonic (the ripple and excitation forces).
set_tests_properties(test_reduce_sparse test_gear_lyapunov test_sweep test_gear_loads test_harmonic_orbit test_map
                     PROPERTIES LABELS heavy)

# Solve module: integrators against exact solutions, stability guard, nonlinear (tangent) path,
# output-time contract. All together run in a few seconds.
gr_test(test_solve_api SOURCES test_solve_api.c fixtures.c LIBS gr_solve)
gr_test(test_solve_accuracy SOURCES test_solve_accuracy.c fixtures.c LIBS gr_solve)
gr_test(test_solve_nonlinear SOURCES test_solve_nonlinear.c LIBS gr_solve)
# White-box tests of the module internals (Jacobian, substep rule, RHS cost).
gr_test(test_solve_internal SOURCES test_solve_internal.c LIBS gr_solve)
target_include_directories(test_solve_internal PRIVATE ${PROJECT_SOURCE_DIR}/src/solve)
# The LAPACK dense SUNLinearSolver against SUNDIALS' own dense solver.
gr_test(test_solve_linsol SOURCES test_solve_linsol.c LIBS gr_solve)
target_include_directories(test_solve_linsol PRIVATE ${PROJECT_SOURCE_DIR}/src/solve)
# The reduced model in time: linear response and a nonlinear sweep point against the full model.
gr_test(test_reduced_response SOURCES test_reduced_response.c LIBS gr_study gr_solve gr_config gr_model)
set_tests_properties(test_reduced_response PROPERTIES LABELS heavy)
# Event location of rk4 at the contact switches: order on a dead-zone oscillator, bit-identity of the
# plain path, the paper's gear model with the teeth separating, and a transient ended by its check
# (gr_transient_stop_t).
gr_test(test_solve_events SOURCES test_solve_events.c LIBS gr_study gr_solve gr_config gr_model)

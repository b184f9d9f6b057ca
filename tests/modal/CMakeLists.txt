gr_test(test_modal SOURCES test_modal.c fixture.c LIBS gr_modal)
gr_test(test_modal_campbell SOURCES test_campbell.c fixture.c LIBS gr_modal)

# Timing of one solve and a 100-speed Campbell on a random 132-DOF model (not a test: run by hand).
add_executable(modal_perf perf_modal.c fixture.c)
target_link_libraries(modal_perf PRIVATE gr_modal ${GR_LIBM})

# The sparse path against the dense one on the seed system at 500 DOF.
gr_test(test_modal_sparse SOURCES test_modal_sparse.c LIBS gr_study gr_config gr_modal gr_model)
target_include_directories(test_modal_sparse PRIVATE ${PROJECT_SOURCE_DIR}/src/modal)
set_tests_properties(test_modal_sparse PROPERTIES LABELS heavy)

# Linear forced response: the Jeffcott rotor's closed form, half-power AF, FRFs of the seed system.
gr_test(test_modal_forced SOURCES test_forced.c fixture.c LIBS gr_study gr_config gr_modal gr_model)
# Damping ratios below the eigensolver's accuracy are 0 (friswell-5.9.1 undamped, seed-baseline damped).
gr_test(test_modal_damping SOURCES test_modal_damping.c LIBS gr_study gr_config gr_modal gr_model)
target_include_directories(test_modal_damping PRIVATE ${PROJECT_SOURCE_DIR}/src/modal)
# Undamped critical-speed map: pinned and rigid-body limits, monotonic in k, the Campbell crossing.
gr_test(test_modal_ucs SOURCES test_ucs.c LIBS gr_study gr_config gr_modal gr_model)

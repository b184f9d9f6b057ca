gr_test(test_modal SOURCES test_modal.c fixture.c LIBS gr_modal)
gr_test(test_modal_campbell SOURCES test_campbell.c fixture.c LIBS gr_modal)

# Timing of one solve and a 100-speed Campbell on a random 132-DOF model (not a test: run by hand).
add_executable(modal_perf perf_modal.c fixture.c)
target_link_libraries(modal_perf PRIVATE gr_modal ${GR_LIBM})

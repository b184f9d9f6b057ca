gr_test(test_sweep SOURCES test_sweep.c LIBS gr_config gr_study gr_solve gr_analysis gr_model)
gr_test(test_gear_lyapunov SOURCES test_gear_lyapunov.c LIBS gr_config gr_study gr_modal gr_solve gr_analysis gr_model)
gr_test(test_criteria SOURCES test_criteria.c LIBS gr_study gr_modal)
gr_test(test_gear_orbit SOURCES test_gear_orbit.c LIBS gr_config gr_study gr_orbit gr_modal gr_solve gr_analysis gr_model)

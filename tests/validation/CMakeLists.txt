# Validation against published values (docs/validation.md); each test cites its source.
gr_test(test_friswell SOURCES test_friswell.c LIBS gr_study gr_config gr_modal gr_model)
gr_test(test_seed_model SOURCES test_seed_model.c LIBS gr_study gr_config gr_modal gr_model)
gr_test(test_linear_response SOURCES test_linear_response.c LIBS gr_study gr_config gr_solve gr_model)
gr_test(test_solver_agreement SOURCES test_solver_agreement.c LIBS gr_study gr_config gr_solve gr_model)
gr_test(test_energy SOURCES test_energy.c LIBS gr_study gr_config gr_solve gr_model)
gr_test(test_rigid_rotation SOURCES test_rigid_rotation.c LIBS gr_study gr_config gr_solve gr_model)
set_tests_properties(test_solver_agreement test_rigid_rotation PROPERTIES LABELS heavy)
gr_test(test_backlash_band SOURCES test_backlash_band.c LIBS gr_study gr_config gr_modal gr_solve gr_model)

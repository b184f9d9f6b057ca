gr_test(test_orbit_linear SOURCES test_orbit_linear.c LIBS gr_orbit PkgConfig::GR_LAPACKE)
gr_test(test_orbit_duffing SOURCES test_orbit_duffing.c LIBS gr_orbit)
gr_test(test_orbit_subperiod SOURCES test_orbit_subperiod.c LIBS gr_orbit)

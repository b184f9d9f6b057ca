gr_test(test_beam SOURCES test_beam.c LIBS gr_model)
gr_test(test_mesh SOURCES test_mesh.c fixtures.c LIBS gr_model gr_config)
gr_test(test_assembly SOURCES test_assembly.c fixtures.c LIBS gr_model gr_config)

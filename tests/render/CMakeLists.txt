# The mesh generators' tests (written alongside the mesh module).
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh_tests.cmake OPTIONAL)

# Deformation mapping, colour map, views and camera: pure functions, no GL context.
gr_test(test_render_deform SOURCES test_render_deform.c LIBS gr_study gr_render gr_config)
# OSMesa frames: the golden image of a small scene (GR_UPDATE_GOLDEN=1 rewrites it), overlay, PNG I/O, and
# the first-use load of libOSMesa failing (src/render/backend.h's gr__osmesa_load).
gr_test(test_render_frame SOURCES test_render_frame.c LIBS gr_study gr_render gr_config)
target_include_directories(test_render_frame PRIVATE ${PROJECT_SOURCE_DIR}/src/render)
target_compile_definitions(test_render_frame PRIVATE GR_TEST_OSMESA_SONAME="${GR_OSMESA_SONAME}")
# `gearrotor render` as a user meets it: usage errors, a PNG, an MP4 with its frames, an operating deflection.
gr_test(test_render_cli SOURCES test_render_cli.c LIBS gr_render)
target_compile_definitions(test_render_cli PRIVATE GR_CLI_PATH="$<TARGET_FILE:gearrotor-cli>")
add_dependencies(test_render_cli gearrotor-cli)
# Parts drawn from the user's mesh files (the study's `mesh:` keys): placement, binding, a frame, assimp errors.
gr_test(test_render_user_mesh SOURCES test_render_user_mesh.c LIBS gr_study gr_render gr_config)
# Whirl orbits without GL: signed area and whirl sense of a path, the orbit nodes, their place and spin, a mode's paths.
gr_test(test_render_orbit SOURCES test_render_orbit.c LIBS gr_study gr_render gr_config)
# Animations and orbits through OSMesa: one colour scale and one camera over all frames, the frame info, a sink's
# failure, orbits in their whirl's colour.
gr_test(test_render_animate SOURCES test_render_animate.c LIBS gr_study gr_render gr_config)

# One static library per module, linked only to the modules to its left in the data flow of the design
# document (docs/architecture.md); `gearrotor` aggregates them and is what programs link.
# DLOPEN: libraries whose headers the module compiles against but that are not linked: the module opens
# them at first use with dlopen (libOSMesa, libav: docs/architecture.md), so a process that never renders
# or encodes does not load them.
function(gr_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;DLOPEN" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.c)
  if(NOT sources)
    message(WARNING "module src/${name} has no sources yet; skipped")
    return()
  endif()
  add_library(gr_${name} STATIC ${sources})
  target_include_directories(gr_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  target_link_libraries(gr_${name} PUBLIC ${ARG_DEPS})
  foreach(lib ${ARG_DLOPEN})
    target_include_directories(gr_${name} SYSTEM PRIVATE $<TARGET_PROPERTY:${lib},INTERFACE_INCLUDE_DIRECTORIES>)
    target_compile_options(gr_${name} PRIVATE $<TARGET_PROPERTY:${lib},INTERFACE_COMPILE_OPTIONS>)
  endforeach()
  if(ARG_DLOPEN)
    target_link_libraries(gr_${name} PUBLIC ${CMAKE_DL_LIBS})
  endif()
endfunction()

gr_module(core DEPS ${GR_LIBM} Threads::Threads)
gr_module(ode DEPS gr_core PkgConfig::GR_BLAS)
gr_module(config DEPS gr_core gr_model PkgConfig::GR_YAML)
gr_module(model DEPS gr_core PkgConfig::GR_LAPACKE PkgConfig::GR_BLAS PkgConfig::GR_ARPACK)
gr_module(modal DEPS gr_model PkgConfig::GR_LAPACKE PkgConfig::GR_BLAS PkgConfig::GR_ARPACK GR_UMFPACK
          Threads::Threads)
gr_module(study DEPS gr_orbit gr_modal gr_solve gr_analysis gr_model gr_config Threads::Threads
          PkgConfig::GR_NETTLE PkgConfig::GR_MPI)
gr_module(analysis DEPS gr_ode gr_core PkgConfig::GR_FFTW PkgConfig::GR_LAPACKE PkgConfig::GR_BLAS Threads::Threads)
gr_module(orbit DEPS gr_ode gr_core SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared PkgConfig::GR_LAPACKE PkgConfig::GR_BLAS)
gr_module(plot DEPS gr_core PkgConfig::GR_CAIRO PkgConfig::GR_PANGOCAIRO PkgConfig::GR_PNG)
gr_module(render DEPS gr_modal gr_model PkgConfig::GR_ASSIMP PkgConfig::GR_PNG PkgConfig::GR_CAIRO
          PkgConfig::GR_PANGOCAIRO Threads::Threads DLOPEN PkgConfig::GR_OSMESA)
if(TARGET gr_render)
  target_compile_definitions(gr_render PRIVATE GR_OSMESA_SONAME="${GR_OSMESA_SONAME}")
endif()
gr_module(video DEPS gr_core Threads::Threads DLOPEN PkgConfig::GR_AVCODEC PkgConfig::GR_AVFORMAT
          PkgConfig::GR_AVUTIL PkgConfig::GR_SWSCALE)
gr_module(report DEPS gr_study gr_modal gr_plot gr_render gr_video gr_config PkgConfig::GR_JANSSON
          PkgConfig::GR_NETTLE)
gr_module(solve DEPS gr_ode gr_model PkgConfig::GR_LAPACKE PkgConfig::GR_BLAS SUNDIALS::arkode_shared
          SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared)

add_library(gearrotor INTERFACE)
foreach(module config report video render plot study orbit solve analysis ode modal model core)
  if(TARGET gr_${module})
    target_link_libraries(gearrotor INTERFACE gr_${module})
  endif()
endforeach()

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.c)
add_executable(gearrotor-cli ${cli_sources})
set_target_properties(gearrotor-cli PROPERTIES OUTPUT_NAME gearrotor RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(gearrotor-cli PRIVATE gearrotor PkgConfig::GR_JANSSON)
# The commit a report names in its provenance (configure time; "unknown" outside a git checkout).
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE GR_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
if(NOT git_rc EQUAL 0 OR NOT GR_GIT_COMMIT)
  set(GR_GIT_COMMIT unknown)
endif()
target_compile_definitions(gearrotor-cli PRIVATE GR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GR_VERSION="${PROJECT_VERSION}"
                                                 GR_GIT_COMMIT="${GR_GIT_COMMIT}")
install(TARGETS gearrotor-cli RUNTIME DESTINATION bin)

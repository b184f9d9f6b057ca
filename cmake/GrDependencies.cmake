# Finds every external dependency through pkg-config. A missing one stops the configure step
# with the Debian package that provides it (scripts/install-deps.sh installs them all).
find_package(PkgConfig)
if(NOT PKG_CONFIG_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package 'pkg-config' (or run scripts/install-deps.sh)")
endif()

function(gr_require target module debian_package)
  pkg_check_modules(${target} QUIET IMPORTED_TARGET GLOBAL ${module})
  if(NOT ${target}_FOUND)
    message(FATAL_ERROR "gearrotor needs '${module}' (pkg-config): install the Debian package "
                        "'${debian_package}' (apt-get install ${debian_package}) or run scripts/install-deps.sh")
  endif()
  message(STATUS "Found ${module} ${${target}_VERSION}")
endfunction()

gr_require(GR_YAML yaml-0.1 libyaml-dev)
gr_require(GR_LAPACKE lapacke liblapacke-dev)
gr_require(GR_BLAS openblas libopenblas-dev)
gr_require(GR_JANSSON jansson libjansson-dev)
gr_require(GR_FFTW fftw3 libfftw3-dev)
# The lowest modes of large models (src/modal/sparse.c): shift-invert Arnoldi on a sparse LU.
gr_require(GR_ARPACK arpack libarpack2-dev)
# Figures (plot), 3D frames (render) and videos (video).
gr_require(GR_CAIRO cairo libcairo2-dev)
gr_require(GR_PANGOCAIRO pangocairo libpango1.0-dev)
gr_require(GR_PNG libpng libpng-dev)
gr_require(GR_OSMESA osmesa libosmesa6-dev)
# libOSMesa is not linked but opened at the first render (src/render/backend_osmesa.c), by the SONAME of
# the library pkg-config names: the one these headers belong to (libOSMesa.so.8 on Debian 12).
get_target_property(_gr_osmesa_libs PkgConfig::GR_OSMESA INTERFACE_LINK_LIBRARIES)
list(FILTER _gr_osmesa_libs INCLUDE REGEX "OSMesa")
if(_gr_osmesa_libs AND CMAKE_READELF)
  list(GET _gr_osmesa_libs 0 _gr_osmesa_lib)
  execute_process(COMMAND ${CMAKE_READELF} -d ${_gr_osmesa_lib} OUTPUT_VARIABLE _gr_osmesa_dynamic ERROR_QUIET)
  string(REGEX MATCH "\\(SONAME\\)[^[]*\\[([^]]+)\\]" _gr_match "${_gr_osmesa_dynamic}")
  set(GR_OSMESA_SONAME "${CMAKE_MATCH_1}")
endif()
if(NOT GR_OSMESA_SONAME)
  message(FATAL_ERROR "cannot find the SONAME of libOSMesa (pkg-config osmesa names '${_gr_osmesa_libs}'; "
                      "readelf: '${CMAKE_READELF}', from the Debian package 'binutils')")
endif()
message(STATUS "libOSMesa is opened at first use as ${GR_OSMESA_SONAME}")
gr_require(GR_ASSIMP assimp libassimp-dev)
gr_require(GR_AVCODEC libavcodec libavcodec-dev)
gr_require(GR_AVFORMAT libavformat libavformat-dev)
gr_require(GR_AVUTIL libavutil libavutil-dev)
gr_require(GR_SWSCALE libswscale libswscale-dev)
gr_require(GR_NETTLE nettle nettle-dev)
# Sweeps across MPI ranks (src/study/distribute.c); MPI is initialised only under mpirun.
gr_require(GR_MPI ompi-c libopenmpi-dev)
if(GR_BUILD_TESTS)
  gr_require(GR_CMOCKA cmocka libcmocka-dev)
endif()
# SuiteSparse 5 ships neither pkg-config files nor a CMake config in Debian 12.
find_path(GR_UMFPACK_INCLUDE umfpack.h PATH_SUFFIXES suitesparse)
find_library(GR_UMFPACK_LIB umfpack)
if(NOT GR_UMFPACK_INCLUDE OR NOT GR_UMFPACK_LIB)
  message(FATAL_ERROR "gearrotor needs UMFPACK (SuiteSparse): install the Debian package 'libsuitesparse-dev' "
                      "(apt-get install libsuitesparse-dev) or run scripts/install-deps.sh")
endif()
add_library(GR_UMFPACK INTERFACE IMPORTED GLOBAL)
target_include_directories(GR_UMFPACK INTERFACE ${GR_UMFPACK_INCLUDE})
target_link_libraries(GR_UMFPACK INTERFACE ${GR_UMFPACK_LIB})
message(STATUS "Found UMFPACK ${GR_UMFPACK_LIB}")
find_library(GR_LIBM m REQUIRED)
find_package(Threads REQUIRED)

# SUNDIALS ships a CMake package config (not pkg-config) in Debian.
find_package(SUNDIALS 6.0 CONFIG QUIET)
if(NOT SUNDIALS_FOUND)
  message(FATAL_ERROR "gearrotor needs SUNDIALS >= 6 (ARKODE, CVODE): install the Debian package "
                      "'libsundials-dev' (apt-get install libsundials-dev) or run scripts/install-deps.sh")
endif()
message(STATUS "Found SUNDIALS ${SUNDIALS_VERSION}")

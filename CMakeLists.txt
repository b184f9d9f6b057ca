cmake_minimum_required(VERSION 3.20)
project(gearrotor VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(GR_WERROR "Treat compiler warnings as errors" ON)
option(GR_BUILD_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(GR_WERROR)
  add_compile_options(-Werror)
endif()
# POSIX APIs (mkstemp, strdup, clock_gettime) in a strict C17 build.
add_compile_definitions(_POSIX_C_SOURCE=200809L)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GrDependencies)

# Where the CLI finds the default study when run from the build tree.
set(GR_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(src)

if(GR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)

cmake_minimum_required(VERSION 3.22)
project(rotpatch VERSION 0.1.0 LANGUAGES CXX)

# rotpatch: free-form surface approximation by rotational patches
# (Liu, Xie, Lee, Wang, Pietroni, ACM TOG 2025), carried to fabrication output.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags")
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(PREPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
set(ROTPATCH_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/rotpatch")
include(RotpatchDependencies)
include(RotpatchWarnings)
include(RotpatchThreeJs)

option(ROTPATCH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ROTPATCH_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(ROTPATCH_BUILD_PYTHON "Build the Python module rotpatch (python/, pybind11)" ON)

# The Python module links the static libraries into a shared object: they are then built as
# position-independent code. Debian's python3 (not another one on PATH) is the one it is for.
if(ROTPATCH_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "pybind11 not found: no Python module (scripts/install_deps.sh installs it)")
    set(ROTPATCH_BUILD_PYTHON OFF)
  endif()
endif()

# Modules, left to right: each links only the modules before it.
add_subdirectory(geometry)
add_subdirectory(examples)
add_subdirectory(fabrication)
add_subdirectory(exporters)
add_subdirectory(cli)
include(RotpatchInstall)

if(ROTPATCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROTPATCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ROTPATCH_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Status/Result, progress, atomic files, the mesh type: the vocabulary of every module.
rotpatch_geometry_stage(core
  SOURCES abort_cleanup.cpp atomic_file.cpp json_format.cpp sampling.cpp
  PUBLIC Eigen3::Eigen OpenMeshCore)

# geometry/core/version.h, generated: rotpatch::kVersion from project(rotpatch VERSION ...).
# Its own target, linked where it is used (the CLI, the Python module, tests), so that a new
# version recompiles only those; installed beside the other headers.
set(ROTPATCH_VERSION_INCLUDE_DIR "${PROJECT_BINARY_DIR}/generated/include" CACHE INTERNAL "")
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in
  ${ROTPATCH_VERSION_INCLUDE_DIR}/geometry/core/version.h @ONLY)
add_library(rotpatch_version INTERFACE)
add_library(rotpatch::version ALIAS rotpatch_version)
set_target_properties(rotpatch_version PROPERTIES EXPORT_NAME version)
target_include_directories(rotpatch_version INTERFACE
  $<BUILD_INTERFACE:${ROTPATCH_VERSION_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:${ROTPATCH_INSTALL_INCLUDEDIR}>)

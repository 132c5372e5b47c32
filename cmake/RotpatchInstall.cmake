# `cmake --install` / `make install PREFIX=...`: the libraries, their public headers, the CLI
# and a CMake package, so that another project can
#   find_package(rotpatch REQUIRED)
#   target_link_libraries(app PRIVATE rotpatch::exporters)   # or rotpatch::geometry, ::fabrication
# Headers go to include/rotpatch/ with the same paths as in the source tree
# (#include "geometry/pipeline/pipeline.h"). The libraries are static: the package finds their
# third-party dependencies again (rotpatchConfig.cmake, find_dependency).
include(CMakePackageConfigHelpers)

set(ROTPATCH_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/rotpatch")

set(ROTPATCH_EXPORTED_TARGETS
  rotpatch_core rotpatch_model rotpatch_input rotpatch_fitting rotpatch_segmentation
  rotpatch_optimisation rotpatch_meshing rotpatch_pipeline rotpatch_geometry rotpatch_cad_input
  rotpatch_version rotpatch_fabrication rotpatch_occt rotpatch_exporters)
install(TARGETS ${ROTPATCH_EXPORTED_TARGETS} EXPORT rotpatchTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${ROTPATCH_INSTALL_INCLUDEDIR})
install(TARGETS rotpatch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

foreach(module geometry fabrication exporters)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/
    DESTINATION ${ROTPATCH_INSTALL_INCLUDEDIR}/${module}
    FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${ROTPATCH_VERSION_INCLUDE_DIR}/geometry/core/version.h
  DESTINATION ${ROTPATCH_INSTALL_INCLUDEDIR}/geometry/core)

install(EXPORT rotpatchTargets NAMESPACE rotpatch:: DESTINATION ${ROTPATCH_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rotpatchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rotpatchConfig.cmake
  INSTALL_DESTINATION ${ROTPATCH_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rotpatchConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rotpatchConfig.cmake
  ${PROJECT_BINARY_DIR}/rotpatchConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/Findclipper.cmake
  DESTINATION ${ROTPATCH_INSTALL_CMAKEDIR})

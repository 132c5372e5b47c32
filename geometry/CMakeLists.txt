# rotpatch::geometry: the method, one library per stage in pipeline order. A stage links only
# the stages before it (tests/architecture checks the includes):
#   core -> model -> input -> fitting -> segmentation -> optimisation -> meshing -> pipeline
# rotpatch::geometry is all of them; input/cad (rotpatch::cad_input) adds OpenCASCADE.

# rotpatch_geometry_stage(<stage> SOURCES ... [PUBLIC ...] [PRIVATE ...]): the library
# rotpatch_<stage> (alias rotpatch::<stage>), with the project root as its include directory.
function(rotpatch_geometry_stage stage)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(rotpatch_${stage} ${ARG_SOURCES})
  add_library(rotpatch::${stage} ALIAS rotpatch_${stage})
  target_include_directories(rotpatch_${stage} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${ROTPATCH_INSTALL_INCLUDEDIR}>)
  set_target_properties(rotpatch_${stage} PROPERTIES EXPORT_NAME ${stage})
  target_link_libraries(rotpatch_${stage} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  rotpatch_warnings(rotpatch_${stage})
endfunction()

add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(input)
add_subdirectory(fitting)
add_subdirectory(segmentation)
add_subdirectory(optimisation)
add_subdirectory(meshing)
add_subdirectory(pipeline)

add_library(rotpatch_geometry INTERFACE)
add_library(rotpatch::geometry ALIAS rotpatch_geometry)
set_target_properties(rotpatch_geometry PROPERTIES EXPORT_NAME geometry)
target_link_libraries(rotpatch_geometry INTERFACE rotpatch::core rotpatch::model rotpatch::input
  rotpatch::fitting rotpatch::segmentation rotpatch::optimisation rotpatch::meshing
  rotpatch::pipeline)

add_subdirectory(input/cad)

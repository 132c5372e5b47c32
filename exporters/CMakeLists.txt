# rotpatch::exporters — STEP, DXF, schedules, pictures.
add_library(rotpatch_exporters
  picture.cpp
)
add_library(rotpatch::exporters ALIAS rotpatch_exporters)
target_include_directories(rotpatch_exporters PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rotpatch_exporters
  PUBLIC rotpatch::geometry
  PRIVATE PkgConfig::CAIRO)
rotpatch_warnings(rotpatch_exporters)

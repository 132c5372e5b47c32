# rotpatch::exporters — STEP, DXF, schedules, pictures.
# OpenCASCADE, libnest2d and cairo are private to this module.
find_package(Libnest2D REQUIRED)

add_library(rotpatch_exporters
  class_colours.cpp
  cutting_sheets.cpp
  dxf_writer.cpp
  export_fabrication.cpp
  flat_pattern.cpp
  gltf_view.cpp
  nesting.cpp
  picture.cpp
  schedule.cpp
  step_assembly.cpp
  step_parts.cpp
  step_writer.cpp
)
add_library(rotpatch::exporters ALIAS rotpatch_exporters)
target_include_directories(rotpatch_exporters PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rotpatch_exporters
  PUBLIC rotpatch::fabrication rotpatch::geometry
  PRIVATE rotpatch::occt Libnest2D::libnest2d nlohmann_json::nlohmann_json PkgConfig::CAIRO)
rotpatch_warnings(rotpatch_exporters)

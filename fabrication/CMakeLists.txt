# rotpatch::fabrication — parts, congruence classes, space frames, panel surfaces.
add_library(rotpatch_fabrication
  congruence.cpp
  fabricate.cpp
  fabrication_io.cpp
  panel_surface.cpp
  parts.cpp
  quad_topology.cpp
  rows.cpp
  run_input.cpp
  space_frame.cpp
  structure.cpp
  verify.cpp
)
add_library(rotpatch::fabrication ALIAS rotpatch_fabrication)
set_target_properties(rotpatch_fabrication PROPERTIES EXPORT_NAME fabrication)
target_link_libraries(rotpatch_fabrication
  PUBLIC rotpatch::geometry
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
rotpatch_warnings(rotpatch_fabrication)

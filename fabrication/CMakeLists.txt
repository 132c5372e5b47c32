# rotpatch::fabrication — parts, congruence classes, space frames, panel surfaces.
add_library(rotpatch_fabrication
  structure.cpp
)
add_library(rotpatch::fabrication ALIAS rotpatch_fabrication)
target_link_libraries(rotpatch_fabrication
  PUBLIC rotpatch::geometry
  PRIVATE nlohmann_json::nlohmann_json)
rotpatch_warnings(rotpatch_fabrication)

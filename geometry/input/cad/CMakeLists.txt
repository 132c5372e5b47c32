# rotpatch::cad_input — STEP and IGES surfaces read, sewn and meshed with OpenCASCADE.
# A target of its own so that rotpatch::geometry never links OpenCASCADE; it links the input
# stage and is linked only by the CLI and the tests (modules still flow one way).
add_library(rotpatch_cad_input
  cad_input.cpp
  load_surface.cpp
)
add_library(rotpatch::cad_input ALIAS rotpatch_cad_input)
set_target_properties(rotpatch_cad_input PROPERTIES EXPORT_NAME cad_input)
target_link_libraries(rotpatch_cad_input
  PUBLIC rotpatch::input
  PRIVATE rotpatch::occt)
rotpatch_warnings(rotpatch_cad_input)

# The rotpatch executable: parse options, call the libraries, turn failures into exit codes.
add_executable(rotpatch
  main.cpp
  cli_common.cpp
  progress_reporter.cpp
  cmd_example.cpp
  cmd_export.cpp
  cmd_fabricate.cpp
  cmd_fit.cpp
  cmd_info.cpp
  cmd_run.cpp
  cmd_verify.cpp
  export_options.cpp
  fabricate_export.cpp
)
target_link_libraries(rotpatch PRIVATE rotpatch::geometry rotpatch::cad_input rotpatch::fabrication
  rotpatch::exporters rotpatch::examples CLI11::CLI11
  nlohmann_json::nlohmann_json)
rotpatch_warnings(rotpatch)

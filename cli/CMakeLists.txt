# The rotpatch executable: parse options, call the libraries, turn failures into exit codes.
add_executable(rotpatch
  main.cpp
  cli_common.cpp
  cmd_config.cpp
  cmd_example.cpp
  cmd_export.cpp
  cmd_fabricate.cpp
  cmd_fit.cpp
  cmd_info.cpp
  cmd_segment.cpp
  cmd_remesh.cpp
  cmd_report.cpp
  cmd_run.cpp
  cmd_sweep.cpp
  cmd_verify.cpp
  export_options.cpp
  fabricate_export.cpp
  progress_reporter.cpp
  run_config.cpp
  run_output_dir.cpp
)
target_link_libraries(rotpatch PRIVATE rotpatch::geometry rotpatch::cad_input rotpatch::fabrication
  rotpatch::exporters rotpatch::examples CLI11::CLI11 toml11::toml11
  nlohmann_json::nlohmann_json)
rotpatch_warnings(rotpatch)

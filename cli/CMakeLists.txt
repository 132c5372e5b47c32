# The configuration of a run and the shared pieces of the commands (options table, export flags,
# messages and warnings): a library of their own, linked by the executable and the Python module.
add_library(rotpatch_cli_config STATIC
  cli_common.cpp
  export_options.cpp
  run_config.cpp
)
target_link_libraries(rotpatch_cli_config
  PUBLIC rotpatch::geometry rotpatch::cad_input rotpatch::fabrication rotpatch::exporters
    CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE toml11::toml11)
rotpatch_warnings(rotpatch_cli_config)

# The rotpatch executable: parse options, call the libraries, turn failures into exit codes.
add_executable(rotpatch
  main.cpp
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
  fabricate_export.cpp
  help_format.cpp
  progress_reporter.cpp
  run_output_dir.cpp
)
target_link_libraries(rotpatch PRIVATE rotpatch_cli_config rotpatch::geometry rotpatch::cad_input
  rotpatch::fabrication rotpatch::exporters rotpatch::examples CLI11::CLI11 toml11::toml11
  nlohmann_json::nlohmann_json TBB::tbb rotpatch::version)
rotpatch_warnings(rotpatch)

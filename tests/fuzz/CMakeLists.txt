# libFuzzer targets (make fuzz): a project of its own, built with clang and
# -fsanitize=fuzzer,address,undefined from the few sources each target exercises, so that the
# main build (g++) and `make test` need no clang. Configure from the repository root:
#   cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14
# Run: scripts/fuzz.sh (FUZZ_SECONDS per target), corpora in tests/fuzz/corpus/<target>/.
cmake_minimum_required(VERSION 3.22)
project(rotpatch_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
get_filename_component(ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Sanitizers everywhere; libFuzzer's main only in the targets. -fno-sanitize-recover: the first
# undefined behaviour is a crash that libFuzzer records.
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# Whole sources are compiled where a target needs one function of them; lld's --gc-sections drops
# the code they do not reach (and its references to OpenCASCADE, CGAL, ...).
add_compile_options(-g -O1 ${SANITIZE} -fsanitize=fuzzer-no-link -ffunction-sections
  -fdata-sections)
add_link_options(${SANITIZE} -fuse-ld=lld -Wl,--gc-sections)
find_path(OCCT_INCLUDE_DIR Standard.hxx PATH_SUFFIXES opencascade REQUIRED)

# The project's sources each target needs (compiled here with the sanitizers).
add_library(fuzz_mesh_io STATIC
  ${ROOT}/geometry/core/atomic_file.cpp
  ${ROOT}/geometry/input/mesh_io.cpp
  ${ROOT}/geometry/input/mesh_check.cpp
  ${ROOT}/geometry/input/input_surface.cpp
  ${ROOT}/geometry/input/polygon_soup.cpp
  ${ROOT}/geometry/model/bspline.cpp
  ${ROOT}/geometry/model/rotational_patch.cpp)
target_include_directories(fuzz_mesh_io PUBLIC ${ROOT})
target_link_libraries(fuzz_mesh_io PUBLIC Eigen3::Eigen OpenMeshCore)

function(rotpatch_fuzz_target name source)
  cmake_parse_arguments(ARG "" "EXT" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  if(DEFINED ARG_EXT)
    target_compile_definitions(${name} PRIVATE ROTPATCH_FUZZ_EXT="${ARG_EXT}")
  endif()
endfunction()

foreach(ext obj ply off stl)
  rotpatch_fuzz_target(fuzz_mesh_${ext} fuzz_mesh.cpp EXT ${ext} LIBS fuzz_mesh_io)
endforeach()

# The configuration of `rotpatch run` and the flags of `run` and `export` (cli/).
add_library(fuzz_cli_options STATIC
  ${ROOT}/cli/cli_common.cpp
  ${ROOT}/cli/export_options.cpp
  ${ROOT}/cli/run_config.cpp
  ${ROOT}/exporters/export_fabrication.cpp
  ${ROOT}/exporters/part_solids.cpp
  ${ROOT}/exporters/step_writer.cpp)
target_include_directories(fuzz_cli_options SYSTEM PRIVATE ${OCCT_INCLUDE_DIR})
# What step_writer.cpp's live code still names (uninstrumented shared libraries).
target_link_libraries(fuzz_cli_options PUBLIC TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep
  TKGeomAlgo TKTopAlgo TKPrim TKBO TKOffset TKShHealing TKXSBase TKSTEP TKLCAF TKXCAF TKXDESTEP)
target_link_libraries(fuzz_cli_options PUBLIC fuzz_mesh_io nlohmann_json::nlohmann_json
  toml11::toml11 CLI11::CLI11)
rotpatch_fuzz_target(fuzz_config_toml fuzz_config.cpp EXT toml LIBS fuzz_cli_options)
rotpatch_fuzz_target(fuzz_config_json fuzz_config.cpp EXT json LIBS fuzz_cli_options)
rotpatch_fuzz_target(fuzz_cli fuzz_cli.cpp LIBS fuzz_cli_options)

# parts.json and model.json of a FABDIR (fabrication/), as `verify` and `export` read them.
add_library(fuzz_fabrication_io STATIC
  ${ROOT}/fabrication/congruence.cpp
  ${ROOT}/fabrication/fabrication_io.cpp
  ${ROOT}/fabrication/structure.cpp
  ${ROOT}/fabrication/verify.cpp)
target_link_libraries(fuzz_fabrication_io PUBLIC fuzz_mesh_io nlohmann_json::nlohmann_json)
rotpatch_fuzz_target(fuzz_fabrication fuzz_fabrication.cpp LIBS fuzz_fabrication_io)

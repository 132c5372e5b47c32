# Third-party packages, all from Debian 12 (see scripts/install_deps.sh).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# OpenMesh before CGAL, and with CONFIG: CGAL's own FindOpenMesh otherwise takes over.
find_package(OpenMesh REQUIRED CONFIG)
find_package(CGAL 5.5 REQUIRED)
include(CGAL_Eigen3_support)
find_package(Ceres REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

# OpenCASCADE: the targets carry no include directories; link TK libraries by name.
find_package(OpenCASCADE REQUIRED COMPONENTS FoundationClasses ModelingData
  ModelingAlgorithms Visualization ApplicationFramework DataExchange)
add_library(rotpatch_occt INTERFACE)
target_include_directories(rotpatch_occt SYSTEM INTERFACE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(rotpatch_occt INTERFACE TKernel TKMath TKG2d TKG3d TKGeomBase
  TKBRep TKGeomAlgo TKTopAlgo TKPrim TKBO TKBool TKOffset TKFillet TKShHealing TKMesh
  TKLCAF TKCAF TKXCAF TKXSBase TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKXDESTEP
  TKIGES TKXDEIGES)
add_library(rotpatch::occt ALIAS rotpatch_occt)
set_target_properties(rotpatch_occt PROPERTIES EXPORT_NAME occt)

# cairo draws the pictures (PNG and SVG) of exporters/picture.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# toml11 (header-only) reads TOML configuration files (cli/run_config.cpp).
find_package(toml11 REQUIRED)

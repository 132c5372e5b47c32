# rotpatch::geometry — input, the rotational-patch model, fitting, field, layout, optimisation.
add_library(rotpatch_geometry
  atomic_file.cpp
  axis_fit.cpp
  bspline.cpp
  ceres_support.cpp
  closest_point.cpp
  global_optimization.cpp
  input_surface.cpp
  laplacian_smoothing.cpp
  mesh_check.cpp
  mesh_io.cpp
  patch_assembly.cpp
  patch_fit.cpp
  pipeline.cpp
  polygon_soup.cpp
  post_process.cpp
  profile_fit.cpp
  remesh.cpp
  rotational_patch.cpp
  run_output.cpp
  run_statistics.cpp
  seam_snapping.cpp
  symmetry.cpp
  tessellation.cpp
)
add_library(rotpatch::geometry ALIAS rotpatch_geometry)
target_include_directories(rotpatch_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rotpatch_geometry
  PUBLIC Eigen3::Eigen OpenMeshCore
  PRIVATE CGAL::CGAL Ceres::ceres TBB::tbb nlohmann_json::nlohmann_json)
rotpatch_warnings(rotpatch_geometry)

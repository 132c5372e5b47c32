# rotpatch::geometry — input, the rotational-patch model, fitting, field, layout, optimisation.
add_library(rotpatch_geometry
  atomic_file.cpp
  axis_fit.cpp
  bspline.cpp
  candidate_paths.cpp
  ceres_support.cpp
  closest_point.cpp
  cross_field.cpp
  face_directions.cpp
  global_optimization.cpp
  input_surface.cpp
  laplacian_smoothing.cpp
  layout_construction.cpp
  layout_io.cpp
  layout_simplification.cpp
  layout_state.cpp
  layout_topology.cpp
  mesh_check.cpp
  mesh_io.cpp
  patch_assembly.cpp
  patch_assessment.cpp
  patch_fit.cpp
  patch_parameterization.cpp
  path_embedding.cpp
  path_tracer.cpp
  pipeline.cpp
  polygon_soup.cpp
  post_process.cpp
  profile_fit.cpp
  quad_region.cpp
  quad_subdivision.cpp
  remesh.cpp
  rotational_patch.cpp
  run_output.cpp
  run_statistics.cpp
  seam_snapping.cpp
  segmentation.cpp
  symmetry.cpp
  tessellation.cpp
)
add_library(rotpatch::geometry ALIAS rotpatch_geometry)
target_include_directories(rotpatch_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rotpatch_geometry
  PUBLIC Eigen3::Eigen OpenMeshCore
  PRIVATE CGAL::CGAL CGAL::Eigen3_support Ceres::ceres TBB::tbb nlohmann_json::nlohmann_json)
rotpatch_warnings(rotpatch_geometry)
add_subdirectory(cad)

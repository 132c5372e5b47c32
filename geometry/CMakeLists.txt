# rotpatch::geometry — input, the rotational-patch model, fitting, field, layout, optimisation.
add_library(rotpatch_geometry
  atomic_file.cpp
  axis_fit.cpp
  bspline.cpp
  ceres_support.cpp
  closest_point.cpp
  input_surface.cpp
  mesh_check.cpp
  mesh_io.cpp
  patch_fit.cpp
  polygon_soup.cpp
  profile_fit.cpp
  quad_region.cpp
  remesh.cpp
  rotational_patch.cpp
)
add_library(rotpatch::geometry ALIAS rotpatch_geometry)
target_include_directories(rotpatch_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rotpatch_geometry
  PUBLIC Eigen3::Eigen OpenMeshCore
  PRIVATE CGAL::CGAL Ceres::ceres TBB::tbb)
rotpatch_warnings(rotpatch_geometry)
add_subdirectory(cad)

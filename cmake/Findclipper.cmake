# Findclipper: Debian's libpolyclipping-dev as the target clipper::clipper, which libnest2d's
# config expects (its own Findclipper.cmake sets the wrong variable and fails).
find_path(clipper_INCLUDE_DIR polyclipping/clipper.hpp)
find_library(clipper_LIBRARY NAMES polyclipping)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(clipper REQUIRED_VARS clipper_LIBRARY clipper_INCLUDE_DIR)
if(clipper_FOUND AND NOT TARGET clipper::clipper)
  add_library(clipper::clipper UNKNOWN IMPORTED)
  set_target_properties(clipper::clipper PROPERTIES IMPORTED_LOCATION "${clipper_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${clipper_INCLUDE_DIR}")
endif()
mark_as_advanced(clipper_INCLUDE_DIR clipper_LIBRARY)

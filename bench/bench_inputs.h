// The benchmarks' inputs: a named surface, and where ../shared's meshes are from the build tree.
#pragma once

#include <filesystem>
#include <string>

#include "geometry/core/status.h"
#include "geometry/input/input_surface.h"

namespace rotpatch::bench {

struct Input {
  std::string name;
  Result<geometry::InputSurface> surface;
};

/// ../shared/data/meshes as seen from the working directory (up to three levels up), or "".
inline std::string sharedMeshes() {
  for (const char* d : {"../shared/data/meshes", "../../shared/data/meshes", "../../../shared/data/meshes"})
    if (std::filesystem::is_directory(d)) return d;
  return "";
}

}  // namespace rotpatch::bench

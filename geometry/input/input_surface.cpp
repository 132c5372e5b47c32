#include "geometry/input/input_surface.h"

#include <map>
#include <utility>

#include "geometry/input/mesh_io.h"

namespace rotpatch::geometry {

namespace {

// "" or the problem of a triangulated soup that OpenMesh would refuse although its polygons
// passed repairAndValidate: a diagonal of one polygon on an edge of another face (an edge in
// more than two triangles, or twice in one direction). Found by fuzzing (fuzz_mesh_obj).
std::string overlappingTriangulation(const PolygonSoup& tris) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : tris.faces)
    for (size_t i = 0; i < 3; ++i) {
      const int a = t[i], b = t[(i + 1) % 3];
      if (++directed[{a, b}] > 1)  // a third face on an edge runs one way twice
        return "polygons whose triangulation overlaps another face (edge between vertices " +
               std::to_string(std::min(a, b) + 1) + " and " + std::to_string(std::max(a, b) + 1) +
               ")";
    }
  return "";
}

}  // namespace

Result<InputSurface> makeInputSurface(PolygonSoup soup, const std::string& name,
                                      const SurfaceCheckOptions& options) {
  InputSurface in;
  in.path = name;
  auto repaired = repairAndValidate(std::move(soup), name, options, &in.report);
  if (!repaired) return repaired.status();
  in.original = std::move(repaired.value());
  in.transform = Normalization::fromPoints(in.original.points);
  PolygonSoup tris = triangulate(in.original);
  if (std::string problem = overlappingTriangulation(tris); !problem.empty())
    return Status::invalidInput(name + ": " + problem);
  for (auto& p : tris.points) p = in.transform.toNormalized(p);
  in.mesh = toTriMesh(tris);
  return in;
}

Result<InputSurface> loadInputSurface(const std::string& path, const SurfaceCheckOptions& options) {
  auto soup = readPolygonSoup(path);
  if (!soup) return soup.status();
  return makeInputSurface(std::move(soup.value()), path, options);
}

}  // namespace rotpatch::geometry

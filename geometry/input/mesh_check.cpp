#include "geometry/input/mesh_check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <numeric>
#include <queue>
#include <unordered_map>

#include "geometry/core/union_find.h"

namespace rotpatch::geometry {

namespace {

// Cell size of the spatial hash that finds duplicate vertices, in merge tolerances: a vertex's
// duplicates lie in its cell or the 26 around it.
constexpr double kDuplicateCellFactor = 4;

uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b);
}

double polygonArea(const std::vector<Vec3>& pts, const std::vector<int>& f) {
  Vec3 n = Vec3::Zero();
  for (size_t i = 1; i + 1 < f.size(); ++i)
    n += (pts[f[i]] - pts[f[0]]).cross(pts[f[i + 1]] - pts[f[0]]);
  return 0.5 * n.norm();
}

// Faces incident to each undirected edge, in the order met.
std::unordered_map<uint64_t, std::vector<int>> edgeFaces(const PolygonSoup& soup) {
  std::unordered_map<uint64_t, std::vector<int>> ef;
  ef.reserve(soup.faces.size() * 3);
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& face = soup.faces[f];
    for (size_t i = 0; i < face.size(); ++i)
      ef[edgeKey(face[i], face[(i + 1) % face.size()])].push_back(static_cast<int>(f));
  }
  return ef;
}

// +1 if face f runs a -> b, -1 if b -> a, 0 if it has no such edge.
int direction(const std::vector<int>& face, int a, int b) {
  for (size_t i = 0; i < face.size(); ++i) {
    int u = face[i], v = face[(i + 1) % face.size()];
    if (u == a && v == b) return 1;
    if (u == b && v == a) return -1;
  }
  return 0;
}

}  // namespace

int faceComponents(const PolygonSoup& soup, std::vector<int>& component) {
  UnionFind uf(soup.faces.size());
  for (const auto& [key, faces] : edgeFaces(soup))
    for (size_t i = 1; i < faces.size(); ++i) uf.unite(faces[0], faces[i]);
  std::map<int, int> id;
  component.assign(soup.faces.size(), -1);
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    auto [it, inserted] = id.emplace(uf.find(static_cast<int>(f)), static_cast<int>(id.size()));
    component[f] = it->second;
  }
  return static_cast<int>(id.size());
}

namespace {

// Step 1: merges vertices closer than the duplicate tolerance (a grid of cells of 4 tol,
// neighbours compared in the 27 cells around), remapping the faces; fills rep.vertexMap.
void mergeDuplicateVertices(PolygonSoup& soup, const Eigen::AlignedBox3d& box, double diag,
                            const SurfaceCheckOptions& options, SurfaceReport& rep) {
  const double tol = options.duplicateTolerance * diag;
  const double cell = std::max(tol * kDuplicateCellFactor, 1e-300);
  std::unordered_map<uint64_t, std::vector<int>> grid;
  auto cellKey = [&](long x, long y, long z) {
    return (static_cast<uint64_t>(x & 0x1fffff) << 42) |
           (static_cast<uint64_t>(y & 0x1fffff) << 21) | static_cast<uint64_t>(z & 0x1fffff);
  };
  std::vector<int> remap(soup.points.size());
  std::vector<Vec3> kept;
  for (size_t i = 0; i < soup.points.size(); ++i) {
    Vec3 q = (soup.points[i] - box.min()) / cell;
    long cx = static_cast<long>(std::floor(q.x())), cy = static_cast<long>(std::floor(q.y())),
         cz = static_cast<long>(std::floor(q.z()));
    int found = -1;
    for (long dx = -1; dx <= 1 && found < 0; ++dx)
      for (long dy = -1; dy <= 1 && found < 0; ++dy)
        for (long dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find(cellKey(cx + dx, cy + dy, cz + dz));
          if (it == grid.end()) continue;
          for (int j : it->second)
            if ((kept[j] - soup.points[i]).norm() <= tol) {
              found = j;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int>(kept.size());
      kept.push_back(soup.points[i]);
      grid[cellKey(cx, cy, cz)].push_back(found);
    } else {
      ++rep.mergedVertices;
    }
    remap[i] = found;
  }
  for (auto& f : soup.faces)
    for (int& v : f) v = remap[v];
  soup.points = std::move(kept);
  rep.vertexMap = remap;
}

// Step 2: removes repeated corners, then faces that collapse (fewer than 3 corners, a corner
// twice) or have zero area (relative to the squared diagonal); keeps the groups.
void removeDegenerateFaces(PolygonSoup& soup, double diag, const SurfaceCheckOptions& options,
                           SurfaceReport& rep) {
  PolygonSoup out;
  out.points = soup.points;
  out.groups = soup.groups;
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    std::vector<int> face;
    for (int v : soup.faces[f])
      if (face.empty() || face.back() != v) face.push_back(v);
    while (face.size() > 1 && face.front() == face.back()) face.pop_back();
    bool repeated = false;
    {
      std::vector<int> sorted = face;
      std::sort(sorted.begin(), sorted.end());
      repeated = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
    }
    if (face.size() < 3 || repeated ||
        polygonArea(soup.points, face) <= options.zeroAreaTolerance * diag * diag) {
      ++rep.removedFaces;
      continue;
    }
    if (soup.faceGroup.empty())
      out.addFace(face);
    else
      out.addFace(face, soup.groupOf(f));
  }
  soup = std::move(out);
}

// Step 3: drops the vertices no face uses, keeping the order of the others; updates
// rep.vertexMap.
void dropUnreferencedVertices(PolygonSoup& soup, SurfaceReport& rep) {
  std::vector<int> remap(soup.points.size(), -1);
  for (const auto& f : soup.faces)
    for (int v : f) remap[v] = 0;
  std::vector<Vec3> pts;
  for (size_t v = 0; v < remap.size(); ++v)
    if (remap[v] == 0) {
      remap[v] = static_cast<int>(pts.size());
      pts.push_back(soup.points[v]);
    }
  for (auto& f : soup.faces)
    for (int& v : f) v = remap[v];
  rep.unreferencedVertices = static_cast<int>(soup.points.size() - pts.size());
  for (int& m : rep.vertexMap)
    if (m >= 0) m = remap[m];
  soup.points = std::move(pts);
}

// Step 4: the problem with the edges shared by more than two faces (naming the smallest edge
// key), or "" if there is none.
std::string nonManifoldEdges(const std::unordered_map<uint64_t, std::vector<int>>& ef) {
  int bad = 0;
  uint64_t first = 0;
  for (const auto& [key, faces] : ef)
    if (faces.size() > 2) {
      if (bad == 0 || key < first) first = key;
      ++bad;
    }
  if (bad > 0)
    return std::to_string(bad) + " non-manifold edge" + (bad > 1 ? "s" : "") +
           " (more than two faces; first between vertices " + std::to_string((first >> 32) + 1) +
           " and " + std::to_string((first & 0xffffffffu) + 1) + ")";
  return "";
}

// Step 5: the problem with the vertices whose faces form more than one fan (faces meeting only
// at the vertex), or "" if there is none.
std::string nonManifoldVertices(const PolygonSoup& soup,
                                std::unordered_map<uint64_t, std::vector<int>>& ef) {
  const size_t nv = soup.points.size();
  std::vector<std::vector<int>> vf(nv);
  for (size_t f = 0; f < soup.faces.size(); ++f)
    for (int v : soup.faces[f]) vf[v].push_back(static_cast<int>(f));
  int bad = 0;
  int firstBad = -1;
  for (size_t v = 0; v < nv; ++v) {
    const auto& faces = vf[v];
    if (faces.size() <= 1) continue;
    std::unordered_map<int, int> local;
    for (size_t i = 0; i < faces.size(); ++i) local[faces[i]] = static_cast<int>(i);
    UnionFind uf(faces.size());
    for (int f : faces) {
      const auto& face = soup.faces[f];
      for (size_t i = 0; i < face.size(); ++i) {
        int a = face[i], b = face[(i + 1) % face.size()];
        if (a != static_cast<int>(v) && b != static_cast<int>(v)) continue;
        for (int g : ef[edgeKey(a, b)])
          if (local.count(g)) uf.unite(local[f], local[g]);
      }
    }
    int roots = 0;
    for (size_t i = 0; i < faces.size(); ++i)
      if (uf.find(static_cast<int>(i)) == static_cast<int>(i)) ++roots;
    if (roots > 1) {
      if (firstBad < 0) firstBad = static_cast<int>(v);
      ++bad;
    }
  }
  if (bad > 0)
    return std::to_string(bad) + " non-manifold vertex" + (bad > 1 ? "es" : "") +
           " (faces meeting only at a corner; first: vertex " + std::to_string(firstBad + 1) + ")";
  return "";
}

// Step 6: orients the faces consistently, breadth-first per component from its first face
// (reversing the faces that disagree with the face they are reached from); false if the surface
// is not orientable.
bool orientConsistently(PolygonSoup& soup, std::unordered_map<uint64_t, std::vector<int>>& ef,
                        SurfaceReport& rep) {
  const size_t nf = soup.faces.size();
  std::vector<int> state(nf, 0);  // 0 unvisited, 1 visited
  for (size_t seed = 0; seed < nf; ++seed) {
    if (state[seed]) continue;
    std::queue<int> q;
    q.push(static_cast<int>(seed));
    state[seed] = 1;
    while (!q.empty()) {
      int f = q.front();
      q.pop();
      const auto face = soup.faces[f];
      for (size_t i = 0; i < face.size(); ++i) {
        int a = face[i], b = face[(i + 1) % face.size()];
        for (int g : ef[edgeKey(a, b)]) {
          if (g == f) continue;
          int d = direction(soup.faces[g], a, b);
          if (!state[g]) {
            if (d == 1) {
              std::reverse(soup.faces[g].begin(), soup.faces[g].end());
              ++rep.flippedFaces;
            }
            state[g] = 1;
            q.push(g);
          } else if (d == 1) {
            return false;
          }
        }
      }
    }
  }
  return true;
}

// Step 7: keeps the component comp[f] of the largest area (faces, their vertices in order and
// the groups), updates rep.vertexMap and warns of what was dropped.
void keepLargestComponent(PolygonSoup& soup, const std::vector<int>& comp, const std::string& name,
                          SurfaceReport& rep) {
  std::vector<double> area(rep.components, 0.0);
  for (size_t f = 0; f < soup.faces.size(); ++f)
    area[comp[f]] += polygonArea(soup.points, soup.faces[f]);
  int best = static_cast<int>(std::max_element(area.begin(), area.end()) - area.begin());
  PolygonSoup out;
  out.groups = soup.groups;
  std::vector<int> remap(soup.points.size(), -1);
  for (size_t f = 0; f < soup.faces.size(); ++f)
    if (comp[f] == best)
      for (int v : soup.faces[f]) remap[v] = 0;
  for (size_t v = 0; v < remap.size(); ++v)
    if (remap[v] == 0) {
      remap[v] = static_cast<int>(out.points.size());
      out.points.push_back(soup.points[v]);
    }
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    if (comp[f] != best) continue;
    std::vector<int> face = soup.faces[f];
    for (int& v : face) v = remap[v];
    if (soup.faceGroup.empty())
      out.addFace(face);
    else
      out.addFace(face, soup.groupOf(f));
  }
  for (int& m : rep.vertexMap)
    if (m >= 0) m = remap[m];
  rep.warnings.push_back(name + ": kept the largest of " + std::to_string(rep.components) +
                         " components (" + std::to_string(out.faces.size()) + " of " +
                         std::to_string(soup.faces.size()) + " faces)");
  soup = std::move(out);
}

// Step 8: counts the boundary loops into rep.boundaryLoops (edges with one face, walked from
// each unseen start); returns the number of boundary edges.
int countBoundary(const PolygonSoup& soup, std::unordered_map<uint64_t, std::vector<int>>& ef,
                  SurfaceReport& rep) {
  std::unordered_map<int, int> next;  // boundary edges, one loop walk per start
  int boundaryEdges = 0;
  for (const auto& face : soup.faces)
    for (size_t i = 0; i < face.size(); ++i) {
      int a = face[i], b = face[(i + 1) % face.size()];
      if (ef[edgeKey(a, b)].size() == 1) {
        next[a] = b;
        ++boundaryEdges;
      }
    }
  std::unordered_map<int, bool> seen;
  int loops = 0;
  for (const auto& [start, nx] : next) {
    if (seen[start]) continue;
    ++loops;
    int v = start;
    while (!seen[v]) {
      seen[v] = true;
      v = next[v];
    }
  }
  rep.boundaryLoops = loops;
  return boundaryEdges;
}

// One warning line per kind of repair that changed something.
void addRepairWarnings(const std::string& name, SurfaceReport& rep) {
  if (rep.mergedVertices > 0)
    rep.warnings.push_back(name + ": merged " + std::to_string(rep.mergedVertices) +
                           " duplicate vertices");
  if (rep.unreferencedVertices > 0)
    rep.warnings.push_back(name + ": dropped " + std::to_string(rep.unreferencedVertices) +
                           " vertices used by no face");
  if (rep.removedFaces > 0)
    rep.warnings.push_back(name + ": removed " + std::to_string(rep.removedFaces) +
                           " zero-area or collapsed faces");
  if (rep.flippedFaces > 0)
    rep.warnings.push_back(name + ": reoriented " + std::to_string(rep.flippedFaces) +
                           " faces to agree with their neighbours");
}

}  // namespace

Result<PolygonSoup> repairAndValidate(PolygonSoup soup, const std::string& name,
                                      const SurfaceCheckOptions& options, SurfaceReport* report) {
  SurfaceReport local;
  SurfaceReport& rep = report ? *report : local;
  rep = SurfaceReport{};
  rep.inputVertices = static_cast<int>(soup.points.size());
  rep.inputFaces = static_cast<int>(soup.faces.size());
  auto fail = [&](const std::string& what) { return Status::invalidInput(name + ": " + what); };

  if (soup.faces.empty()) return fail("no faces");
  for (size_t i = 0; i < soup.points.size(); ++i)
    if (!soup.points[i].allFinite())
      return fail("non-finite coordinate at vertex " + std::to_string(i + 1));

  Eigen::AlignedBox3d box;
  for (const auto& p : soup.points) box.extend(p);
  const double diag = box.diagonal().norm();
  if (!(diag > 0)) return fail("all vertices coincide");

  // 1. Merge duplicate vertices.
  mergeDuplicateVertices(soup, box, diag, options, rep);
  // 2. Remove repeated corners, collapsed and zero-area faces.
  removeDegenerateFaces(soup, diag, options, rep);
  if (soup.faces.empty()) return fail("no faces of non-zero area");
  // 3. Drop unreferenced vertices, keeping the order of the others.
  dropUnreferencedVertices(soup, rep);

  // 4. Non-manifold edges.
  auto ef = edgeFaces(soup);
  if (std::string problem = nonManifoldEdges(ef); !problem.empty()) return fail(problem);
  // 5. Non-manifold vertices: the faces around a vertex must form one fan.
  if (std::string problem = nonManifoldVertices(soup, ef); !problem.empty()) return fail(problem);
  // 6. Consistent orientation (breadth-first per component).
  if (!orientConsistently(soup, ef, rep))
    return fail("non-orientable surface (like a Moebius strip)");

  // 7. Components.
  std::vector<int> comp;
  rep.components = faceComponents(soup, comp);
  if (rep.components > 1) {
    if (!options.largestComponent)
      return fail(std::to_string(rep.components) +
                  " connected components (use --largest-component to keep the largest)");
    keepLargestComponent(soup, comp, name, rep);
    ef = edgeFaces(soup);
  }

  // 8. Boundary.
  const int boundaryEdges = countBoundary(soup, ef, rep);
  if (boundaryEdges == 0 && options.requireBoundary)
    return fail("closed surface (no boundary); rotational patches need an open sheet");

  addRepairWarnings(name, rep);
  return soup;
}

}  // namespace rotpatch::geometry

#include "geometry/optimisation/patch_assembly.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "geometry/core/minimize_1d.h"

namespace rotpatch::geometry {

Vec2 sideUV(int side, double t) {
  switch (side) {
    case 0:
      return {t, 0.0};
    case 1:
      return {1.0, t};
    case 2:
      return {1.0 - t, 1.0};
    default:
      return {0.0, 1.0 - t};
  }
}

Vec3 sideTangent(const RotationalPatch& patch, int side, double t) {
  Vec2 uv = sideUV(side, t);
  switch (side) {
    case 0:
      return patch.du(uv.x(), uv.y());
    case 1:
      return patch.dv(uv.x(), uv.y());
    case 2:
      return -patch.du(uv.x(), uv.y());
    default:
      return -patch.dv(uv.x(), uv.y());
  }
}

RotationalPatch mirroredPatch(const RotationalPatch& p, const Vec3& planePoint,
                              const Vec3& planeNormal) {
  const Vec3 n = planeNormal.normalized();
  auto reflectPoint = [&](const Vec3& x) -> Vec3 { return x - 2.0 * (x - planePoint).dot(n) * n; };
  RotationalPatch q;
  q.axisPoint = reflectPoint(p.axisPoint);
  q.axisDir = p.axisDir - 2.0 * p.axisDir.dot(n) * n;
  MatX3 ctrl = p.profile.controlPoints();
  for (int i = 0; i < ctrl.rows(); ++i)
    ctrl.row(i) = reflectPoint(ctrl.row(i).transpose()).transpose();
  q.profile = CubicBSpline(ctrl);
  // M R(a, theta) M^-1 = R(M a, -theta); with u reversed the angles become (-angle1, -angle0).
  q.angle0 = -p.angle1;
  q.angle1 = -p.angle0;
  return q;
}

RotationalPatch transformedPatch(const RotationalPatch& p, double scale, const Mat3& R,
                                 const Vec3& t) {
  RotationalPatch q = p;
  q.axisPoint = scale * (R * p.axisPoint) + t;
  q.axisDir = (R * p.axisDir).normalized();
  MatX3 ctrl = p.profile.controlPoints();
  for (int i = 0; i < ctrl.rows(); ++i)
    ctrl.row(i) = (scale * (R * ctrl.row(i).transpose()) + t).transpose();
  q.profile = CubicBSpline(ctrl);
  return q;
}

RotationalPatch withZeroStartAngle(const RotationalPatch& p) {
  RotationalPatch q = p;
  if (p.angle0 == 0.0) return q;
  const Mat3 R = rotationAbout(p.axisDir, p.angle0);
  MatX3 ctrl = p.profile.controlPoints();
  for (int i = 0; i < ctrl.rows(); ++i)
    ctrl.row(i) = (p.axisPoint + R * (ctrl.row(i).transpose() - p.axisPoint)).transpose();
  q.profile = CubicBSpline(ctrl);
  q.angle0 = 0.0;
  q.angle1 = p.angle1 - p.angle0;
  return q;
}

Result<std::vector<std::array<SidePartition, 4>>> partitionSides(const PatchAssembly& assembly) {
  const int np = assembly.numPatches();
  std::vector<std::array<SidePartition, 4>> parts(np);
  auto add = [&](const SidePiece& piece, int contact, int end, int boundary) -> Status {
    if (piece.patch < 0 || piece.patch >= np || piece.side < 0 || piece.side > 3)
      return Status::internal("patch assembly: a side piece names no patch side");
    SidePartition::Entry e;
    e.t0 = std::min(piece.t0, piece.t1);
    e.t1 = std::max(piece.t0, piece.t1);
    e.contact = contact;
    e.end = end;
    e.boundary = boundary;
    parts[piece.patch][piece.side].entries.push_back(e);
    return Status::ok();
  };
  for (size_t c = 0; c < assembly.contacts.size(); ++c) {
    ROTPATCH_RETURN_IF_ERROR(add(assembly.contacts[c].a, static_cast<int>(c), 0, -1));
    ROTPATCH_RETURN_IF_ERROR(add(assembly.contacts[c].b, static_cast<int>(c), 1, -1));
  }
  for (size_t b = 0; b < assembly.boundary.size(); ++b)
    ROTPATCH_RETURN_IF_ERROR(add(assembly.boundary[b], -1, 0, static_cast<int>(b)));
  const double tol = 1e-9;
  for (int p = 0; p < np; ++p)
    for (int k = 0; k < 4; ++k) {
      auto& entries = parts[p][k].entries;
      std::sort(
          entries.begin(), entries.end(),
          [](const SidePartition::Entry& x, const SidePartition::Entry& y) { return x.t0 < y.t0; });
      double t = 0.0;
      for (const auto& e : entries) {
        if (std::abs(e.t0 - t) > tol || e.t1 <= e.t0)
          return Status::internal("patch assembly: side " + std::to_string(k) + " of patch " +
                                  std::to_string(p) + " is not covered once by its pieces");
        t = e.t1;
      }
      if (entries.empty() || std::abs(t - 1.0) > tol)
        return Status::internal("patch assembly: side " + std::to_string(k) + " of patch " +
                                std::to_string(p) + " is not covered up to its end");
    }
  return parts;
}

double largestGap(const PatchAssembly& assembly, int samples) {
  double gap = 0.0;
  for (const SideContact& c : assembly.contacts)
    for (int j = 0; j <= samples; ++j) {
      double s = static_cast<double>(j) / samples;
      Vec3 pa = sidePoint(assembly.patches[c.a.patch], c.a.side, c.a.at(s));
      Vec3 pb = sidePoint(assembly.patches[c.b.patch], c.b.side, c.b.at(s));
      gap = std::max(gap, (pa - pb).norm());
    }
  return gap;
}

namespace {

// Scan samples of closestSideParameter: fine enough that the closest point's neighbourhood
// (two samples wide) holds one minimum.
constexpr int kSideScanSamples = 64;
// Golden-section steps of closestSideParameter: 60 shrink the 2/64 bracket below 1e-14.
constexpr int kSideGoldenSteps = 60;

// The parameter of the point of a patch side closest to x: a scan, then golden-section search.
double closestSideParameter(const RotationalPatch& patch, int side, const Vec3& x) {
  const int n = kSideScanSamples;
  int best = 0;
  double bestD = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    double d = (sidePoint(patch, side, static_cast<double>(i) / n) - x).squaredNorm();
    if (d < bestD) {
      bestD = d;
      best = i;
    }
  }
  const double lo = std::max(0.0, (best - 1.0) / n), hi = std::min(1.0, (best + 1.0) / n);
  return goldenSectionMinimum(
      [&](double t) { return (sidePoint(patch, side, t) - x).squaredNorm(); }, lo, hi,
      kSideGoldenSteps);
}

}  // namespace

QuadRegion quadRegionOf(const PatchLayout& layout, int patch) {
  const LayoutPatch& lp = layout.patches[patch];
  return quadRegionOfFaces(layout.mesh, lp.faces, lp.sides);
}

Result<PatchAssembly> assemblyFromLayout(const PatchLayout& layout) {
  const int np = static_cast<int>(layout.patches.size());
  if (np == 0) return Status::invalidInput("patch layout: no patches");
  const TriMesh& mesh = layout.mesh;
  const int nvMesh = static_cast<int>(mesh.n_vertices());
  PatchAssembly as;
  as.patches.resize(np);
  as.targets.resize(np);
  // Per patch side (in patch-side numbering): the vertex chain.
  std::vector<std::array<std::vector<int>, 4>> chains(np);
  for (int p = 0; p < np; ++p) {
    const LayoutPatch& lp = layout.patches[p];
    const std::string name = "patch layout: patch " + std::to_string(p);
    if (lp.fit.patch.profile.numControlPoints() < 4)
      return Status::invalidInput(name + " has no fitted rotational patch");
    const int o = lp.fit.orientation;
    if (o != 0 && o != 1) return Status::invalidInput(name + " has an invalid orientation");
    as.patches[p] = withZeroStartAngle(lp.fit.patch);
    for (int k = 0; k < 4; ++k) {
      const std::vector<int>& chain = lp.sides[(k + o) % 4];
      if (chain.size() < 2)
        return Status::invalidInput(name + " has a side with fewer than 2 vertices");
      for (int v : chain)
        if (v < 0 || v >= nvMesh)
          return Status::invalidInput(name + " has a side vertex out of range");
      chains[p][k] = chain;
    }
    for (int k = 0; k < 4; ++k)
      if (chains[p][k].back() != chains[p][(k + 1) % 4].front())
        return Status::invalidInput(name + ": its sides do not form a loop");
    PatchTargets& tg = as.targets[p];
    tg.faces = lp.faces;
    for (int k = 0; k < 4; ++k) {
      tg.corners[k] = toEigen(mesh.point(TriMesh::VertexHandle(chains[p][k].front())));
      const auto& chain = chains[p][k];
      tg.sides[k].resize(static_cast<Eigen::Index>(chain.size()), 3);
      for (size_t i = 0; i < chain.size(); ++i)
        tg.sides[k].row(static_cast<Eigen::Index>(i)) =
            toEigen(mesh.point(TriMesh::VertexHandle(chain[i]))).transpose();
    }
  }
  // Edge -> occurrences (patch, side, edge index along the chain).
  std::map<std::pair<int, int>, std::vector<std::tuple<int, int, int>>> edges;
  for (int p = 0; p < np; ++p)
    for (int k = 0; k < 4; ++k) {
      const auto& chain = chains[p][k];
      for (size_t i = 0; i + 1 < chain.size(); ++i) {
        int a = chain[i], b = chain[i + 1];
        if (a == b) return Status::invalidInput("patch layout: a side repeats a vertex");
        edges[{std::min(a, b), std::max(a, b)}].emplace_back(p, k, static_cast<int>(i));
      }
    }
  for (const auto& [e, occ] : edges)
    if (occ.size() > 2)
      return Status::invalidInput("patch layout: an edge lies on more than two patch sides");
  // Parameters of chain vertices on the fitted sides (corners exact).
  std::map<std::tuple<int, int, int>, double> tCache;
  auto paramOf = [&](int p, int k, int i) {
    const auto& chain = chains[p][k];
    if (i == 0) return 0.0;
    if (i + 1 == static_cast<int>(chain.size())) return 1.0;
    auto key = std::make_tuple(p, k, i);
    auto it = tCache.find(key);
    if (it != tCache.end()) return it->second;
    double t = closestSideParameter(as.patches[p], k,
                                    toEigen(mesh.point(TriMesh::VertexHandle(chain[i]))));
    tCache[key] = t;
    return t;
  };
  // Vertex -> how the patches around it meet there (a corner counts 1, a side interior 2).
  std::vector<int> angleSum(nvMesh, 0);
  for (int p = 0; p < np; ++p) {
    std::set<int> seen;
    for (int k = 0; k < 4; ++k) {
      const auto& chain = chains[p][k];
      for (size_t i = 0; i < chain.size(); ++i) {
        if (!seen.insert(chain[i]).second) continue;
        bool corner = (i == 0 || i + 1 == chain.size());
        angleSum[chain[i]] += corner ? 1 : 2;
      }
    }
  }
  auto regularVertex = [&](int v) {
    if (mesh.is_boundary(TriMesh::VertexHandle(v))) return true;
    return angleSum[v] == 4;
  };
  for (int p = 0; p < np; ++p)
    for (int k = 0; k < 4; ++k) {
      const auto& chain = chains[p][k];
      const int ne = static_cast<int>(chain.size()) - 1;
      int i = 0;
      while (i < ne) {
        auto key =
            std::make_pair(std::min(chain[i], chain[i + 1]), std::max(chain[i], chain[i + 1]));
        const auto& occ = edges[key];
        int q = -1, l = -1, j = -1;
        for (const auto& [pp, kk, ii] : occ)
          if (pp != p || kk != k || ii != i) std::tie(q, l, j) = std::tie(pp, kk, ii);
        int i1 = i;
        if (q < 0) {
          if (!mesh.is_boundary(mesh.find_halfedge(TriMesh::VertexHandle(chain[i]),
                                                   TriMesh::VertexHandle(chain[i + 1]))) &&
              !mesh.is_boundary(mesh.find_halfedge(TriMesh::VertexHandle(chain[i + 1]),
                                                   TriMesh::VertexHandle(chain[i]))))
            return Status::invalidInput("patch layout: side " + std::to_string(k) + " of patch " +
                                        std::to_string(p) +
                                        " has an interior edge no other patch shares");
          while (i1 + 1 < ne) {
            auto key2 = std::make_pair(std::min(chain[i1 + 1], chain[i1 + 2]),
                                       std::max(chain[i1 + 1], chain[i1 + 2]));
            if (edges[key2].size() != 1) break;
            ++i1;
          }
          SidePiece piece{p, k, paramOf(p, k, i), paramOf(p, k, i1 + 1)};
          as.boundary.push_back(piece);
        } else {
          const auto& other = chains[q][l];
          if (other[j] != chain[i + 1])
            return Status::invalidInput("patch layout: patches " + std::to_string(p) + " and " +
                                        std::to_string(q) + " are not consistently oriented");
          int j1 = j;
          while (i1 + 1 < ne && j1 - 1 >= 0) {
            if (other[j1 - 1] != chain[i1 + 2] || other[j1] != chain[i1 + 1]) break;
            ++i1;
            --j1;
          }
          if (std::make_pair(p, k) < std::make_pair(q, l)) {
            SideContact c;
            c.a = SidePiece{p, k, paramOf(p, k, i), paramOf(p, k, i1 + 1)};
            c.b = SidePiece{q, l, paramOf(q, l, j + 1), paramOf(q, l, j1)};
            c.regularEnd = {regularVertex(chain[i]), regularVertex(chain[i1 + 1])};
            as.contacts.push_back(c);
          }
        }
        i = i1 + 1;
      }
    }
  as.target.vertices = vertexMatrix(mesh);
  as.target.faces.resize(static_cast<Eigen::Index>(mesh.n_faces()), 3);
  for (auto f : mesh.faces()) {
    int c = 0;
    for (auto v : mesh.fv_range(f)) as.target.faces(f.idx(), c++) = v.idx();
  }
  auto parts = partitionSides(as);
  if (!parts) return Status::invalidInput(parts.status().message());
  return as;
}

}  // namespace rotpatch::geometry

#include "geometry/optimisation/symmetry.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "geometry/input/mesh_check.h"
#include "geometry/model/closest_point.h"

namespace rotpatch::geometry {

namespace {

// A cut by the symmetry plane within this fraction of an edge from its end moves that vertex
// onto the plane instead (no slivers).
constexpr double kCutSnapFraction = 1e-3;

double diagonalOf(const MatX3& V) {
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

}  // namespace

SymmetryDetection detectSymmetry(const TriMesh& mesh, SymmetryMode mode, double tolerance) {
  SymmetryDetection det;
  if (mode == SymmetryMode::kNone || mesh.n_vertices() == 0) return det;
  const MatX3 V = vertexMatrix(mesh);
  const Vec3 center = 0.5 * (V.colwise().maxCoeff() + V.colwise().minCoeff()).transpose();
  const double diag = diagonalOf(V);
  const TriangleSet set(mesh);
  auto errorOf = [&](const MirrorPlane& pl) {
    double s = 0.0;
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      Vec3 y = pl.reflect(V.row(i).transpose());
      s += set.squaredDistance(y);
    }
    return std::sqrt(s / static_cast<double>(V.rows())) / diag;
  };
  std::vector<char> axes;
  if (mode == SymmetryMode::kAuto)
    axes = {'x', 'y', 'z'};
  else
    axes = {mode == SymmetryMode::kX ? 'x' : mode == SymmetryMode::kY ? 'y' : 'z'};
  double best = std::numeric_limits<double>::infinity();
  for (char a : axes) {
    MirrorPlane pl;
    pl.point = center;
    pl.normal = a == 'x' ? Vec3::UnitX() : a == 'y' ? Vec3::UnitY() : Vec3::UnitZ();
    const double e = errorOf(pl);
    if (e < best) {
      best = e;
      det.plane = pl;
      det.axis = a;
      det.error = e;
    }
  }
  det.found = mode != SymmetryMode::kAuto || best <= tolerance;
  if (!det.found) det.axis = ' ';
  return det;
}

Result<TriMesh> halfMesh(const TriMesh& mesh, const MirrorPlane& plane) {
  MatX3 V = vertexMatrix(mesh);
  std::vector<std::array<int, 3>> F;
  for (auto f : mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : mesh.fv_range(f)) t[k++] = v.idx();
    F.push_back(t);
  }
  const double diag = diagonalOf(V);
  const double tol = 1e-9 * diag;
  const int nv = static_cast<int>(V.rows());
  std::vector<double> d(nv);
  auto update = [&](int i) { d[i] = plane.signedDistance(V.row(i).transpose()); };
  for (int i = 0; i < nv; ++i) update(i);
  auto putOnPlane = [&](int i) {
    V.row(i) = (V.row(i).transpose() - d[i] * plane.normal).transpose();
    d[i] = 0.0;
  };
  for (int i = 0; i < nv; ++i)
    if (std::abs(d[i]) <= tol) putOnPlane(i);
  // Cuts very near a vertex would make slivers: move that vertex onto the plane instead.
  for (const auto& t : F)
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      if ((d[a] < 0 && d[b] > 0) || (d[a] > 0 && d[b] < 0)) {
        double s = d[a] / (d[a] - d[b]);
        if (s < kCutSnapFraction)
          putOnPlane(a);
        else if (s > 1 - kCutSnapFraction)
          putOnPlane(b);
      }
    }
  PolygonSoup soup;
  std::vector<int> newIndex(nv, -1);
  auto keep = [&](int i) {
    if (newIndex[i] < 0) {
      newIndex[i] = static_cast<int>(soup.points.size());
      soup.points.push_back(V.row(i).transpose());
    }
    return newIndex[i];
  };
  std::map<std::pair<int, int>, int> cutVertex;
  auto cut = [&](int a, int b) {
    auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto it = cutVertex.find(key);
    if (it != cutVertex.end()) return it->second;
    double s = d[a] / (d[a] - d[b]);
    Vec3 x = V.row(a).transpose() + s * (V.row(b) - V.row(a)).transpose();
    x -= plane.signedDistance(x) * plane.normal;
    int id = static_cast<int>(soup.points.size());
    soup.points.push_back(x);
    cutVertex[key] = id;
    return id;
  };
  int above = 0;
  for (const auto& t : F) {
    bool allNeg = true, allPos = true;
    for (int k = 0; k < 3; ++k) {
      allNeg &= d[t[k]] <= 0;
      allPos &= d[t[k]] >= 0;
    }
    if (allNeg && !allPos) {
      soup.faces.push_back({keep(t[0]), keep(t[1]), keep(t[2])});
      continue;
    }
    if (allPos) {
      ++above;
      continue;
    }
    std::vector<int> poly;
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      if (d[a] <= 0) poly.push_back(keep(a));
      if ((d[a] < 0 && d[b] > 0) || (d[a] > 0 && d[b] < 0)) poly.push_back(cut(a, b));
    }
    for (size_t k = 1; k + 1 < poly.size(); ++k)
      soup.faces.push_back({poly[0], poly[k], poly[k + 1]});
  }
  if (soup.faces.empty() || above == 0)
    return Status::invalidInput("symmetry: the plane does not cut the surface into two halves");
  SurfaceReport rep;
  auto checked = repairAndValidate(soup, "half surface", SurfaceCheckOptions{}, &rep);
  if (!checked) return checked.status();
  return toTriMesh(checked.value());
}

Result<PatchLayout> mirrorLayout(const PatchLayout& half, const MirrorPlane& plane,
                                 AssemblySymmetry& sym) {
  const int n = static_cast<int>(half.patches.size());
  if (n == 0) return Status::invalidInput("symmetry: the half layout has no patches");
  MatX3 V = vertexMatrix(half.mesh);
  const int nv = static_cast<int>(V.rows());
  const int nf = static_cast<int>(half.mesh.n_faces());
  const double tol = 1e-9 * diagonalOf(V);
  std::vector<int> image(nv);
  PolygonSoup soup;
  for (int i = 0; i < nv; ++i) {
    double d = plane.signedDistance(V.row(i).transpose());
    if (d > tol) return Status::invalidInput("symmetry: the half layout crosses the plane");
    if (std::abs(d) <= tol) V.row(i) = (V.row(i).transpose() - d * plane.normal).transpose();
    soup.points.push_back(V.row(i).transpose());
  }
  for (int i = 0; i < nv; ++i) {
    if (std::abs(plane.signedDistance(V.row(i).transpose())) <= tol) {
      if (!half.mesh.is_boundary(TriMesh::VertexHandle(i)))
        return Status::invalidInput("symmetry: an interior vertex of the half lies on the plane");
      image[i] = i;
    } else {
      image[i] = static_cast<int>(soup.points.size());
      soup.points.push_back(plane.reflect(V.row(i).transpose()));
    }
  }
  std::vector<std::array<int, 3>> F;
  for (auto f : half.mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : half.mesh.fv_range(f)) t[k++] = v.idx();
    F.push_back(t);
    soup.faces.push_back({t[0], t[1], t[2]});
  }
  for (const auto& t : F) soup.faces.push_back({image[t[0]], image[t[2]], image[t[1]]});
  SurfaceReport rep;
  SurfaceCheckOptions opts;
  opts.requireBoundary = false;
  auto checked = repairAndValidate(soup, "mirrored layout", opts, &rep);
  if (!checked) return checked.status();
  if (rep.mergedVertices != 0 || rep.removedFaces != 0 || rep.flippedFaces != 0 ||
      checked->faces.size() != soup.faces.size())
    return Status::invalidInput(
        "symmetry: the half and its mirror image do not glue into a manifold");
  PatchLayout full;
  full.mesh = toTriMesh(soup);
  full.facePatch = half.facePatch;
  for (int f = 0; f < nf; ++f) full.facePatch.push_back(half.facePatch[f] + n);
  full.patches = half.patches;
  for (int p = 0; p < n; ++p) full.patches[p].id = p;
  for (int p = 0; p < n; ++p) {
    const LayoutPatch& src = half.patches[p];
    LayoutPatch lp;
    lp.id = p + n;
    for (int f : src.faces) lp.faces.push_back(f + nf);
    const int o = src.fit.orientation;
    for (int k = 0; k < 4; ++k) {
      lp.corners[k] = image[src.corners[((2 * o + 1 - k) % 4 + 4) % 4]];
      const auto& s = src.sides[((2 * o - k) % 4 + 4) % 4];
      for (auto it = s.rbegin(); it != s.rend(); ++it) lp.sides[k].push_back(image[*it]);
    }
    lp.deltaB = src.deltaB;
    lp.fit = src.fit;
    lp.fit.patch = mirroredPatch(src.fit.patch, plane.point, plane.normal);
    full.patches.push_back(lp);
  }
  full.singularities = half.singularities;
  for (const Singularity& s : half.singularities) {
    Singularity m = s;
    m.face = s.face + nf;
    m.position = plane.reflect(s.position);
    m.vertex = s.vertex >= 0 && s.vertex < nv ? image[s.vertex] : -1;
    full.singularities.push_back(m);
  }
  const Eigen::Index nl = half.fieldLines.rows();
  full.fieldLines.resize(2 * nl, 6);
  for (Eigen::Index i = 0; i < nl; ++i) {
    full.fieldLines.row(i) = half.fieldLines.row(i);
    full.fieldLines.row(nl + i).head<3>() =
        plane.reflect(half.fieldLines.row(i).head<3>().transpose()).transpose();
    full.fieldLines.row(nl + i).tail<3>() =
        plane.reflect(half.fieldLines.row(i).tail<3>().transpose()).transpose();
  }
  full.epsS = half.epsS;
  full.converged = half.converged;
  full.message = half.message + " (mirrored)";
  sym = AssemblySymmetry{};
  sym.enabled = true;
  sym.planePoint = plane.point;
  sym.planeNormal = plane.normal;
  sym.mirrorOf.resize(2 * n);
  sym.primary.assign(2 * n, false);
  for (int p = 0; p < n; ++p) {
    sym.mirrorOf[p] = p + n;
    sym.mirrorOf[p + n] = p;
    sym.primary[p] = true;
  }
  return full;
}

}  // namespace rotpatch::geometry

#include "geometry/pipeline/run_statistics.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "geometry/core/mesh_connectivity.h"
#include "geometry/model/closest_point.h"

namespace rotpatch::geometry {

void countShapes(const QuadMesh& mesh, RunStatistics& s) {
  s.nf = mesh.numFaces();
  s.nt = mesh.numTransitionFaces();
  s.kf = mesh.numFixedRows();
  s.r = s.nf > 0 ? 1.0 - static_cast<double>(s.kf + s.nt) / s.nf : 0.0;
}

namespace {

DistanceSummary summarise(const std::vector<double>& d, double diagonal) {
  DistanceSummary s;
  if (d.empty() || !(diagonal > 0)) return s;
  double sum = 0.0;
  for (double x : d) {
    sum += x * x;
    s.max = std::max(s.max, x);
  }
  s.rms = std::sqrt(sum / d.size()) / diagonal;
  s.max /= diagonal;
  return s;
}

// Interior sample (a, b) in (0, 1)^2 of the bilinear quad q.
Vec3 bilinear(const QuadMesh& mesh, const std::array<int, 4>& q, double a, double b) {
  auto X = [&](int i) -> Vec3 { return mesh.vertices.row(q[i]).transpose(); };
  return (1 - a) * (1 - b) * X(0) + a * (1 - b) * X(1) + a * b * X(2) + (1 - a) * b * X(3);
}

// Samples per face side of mesh_to_input: 3 x 3 interior points at 1/4, 1/2, 3/4.
constexpr int kFaceSamples = 3;

}  // namespace

IndexedTriangles quadMeshTriangles(const QuadMesh& mesh) {
  IndexedTriangles t;
  t.vertices = mesh.vertices;
  t.faces.resize(2 * static_cast<Eigen::Index>(mesh.faces.size()), 3);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& q = mesh.faces[f];
    auto X = [&](int i) -> Vec3 { return mesh.vertices.row(q[i]).transpose(); };
    const Eigen::Index r = 2 * static_cast<Eigen::Index>(f);
    if ((X(2) - X(0)).norm() <= (X(3) - X(1)).norm()) {
      t.faces.row(r) << q[0], q[1], q[2];
      t.faces.row(r + 1) << q[0], q[2], q[3];
    } else {
      t.faces.row(r) << q[0], q[1], q[3];
      t.faces.row(r + 1) << q[1], q[2], q[3];
    }
  }
  return t;
}

TwoSidedDeviation twoSidedDeviation(const QuadMesh& mesh, const ClosestPointFn& closest,
                                    const MatX3& inputVertices, double diagonal) {
  TwoSidedDeviation out;
  // Mesh to input: every vertex and kFaceSamples^2 interior points of every face.
  std::vector<Vec3> pts;
  pts.reserve(mesh.vertices.rows() + kFaceSamples * kFaceSamples * mesh.faces.size());
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    pts.push_back(mesh.vertices.row(v).transpose());
  for (const auto& q : mesh.faces)
    for (int i = 1; i <= kFaceSamples; ++i)
      for (int j = 1; j <= kFaceSamples; ++j)
        pts.push_back(bilinear(mesh, q, i / (kFaceSamples + 1.0), j / (kFaceSamples + 1.0)));
  std::vector<double> d(pts.size());
  tbb::parallel_for(size_t(0), pts.size(),
                    [&](size_t i) { d[i] = (closest(pts[i]) - pts[i]).norm(); });
  out.meshToInput = summarise(d, diagonal);
  // Input to mesh: every input vertex to the mesh's triangles.
  if (mesh.faces.empty()) return out;
  const IndexedTriangles tri = quadMeshTriangles(mesh);
  const TriangleSet set(tri.vertices, tri.faces);
  std::vector<double> e(inputVertices.rows());
  tbb::parallel_for(Eigen::Index(0), inputVertices.rows(), [&](Eigen::Index i) {
    e[i] = std::sqrt(set.squaredDistance(inputVertices.row(i).transpose()));
  });
  out.inputToMesh = summarise(e, diagonal);
  return out;
}

namespace {

// The unit normal of quad f from its diagonals (zero for a degenerate quad).
Vec3 quadNormal(const QuadMesh& mesh, int f) {
  const auto& q = mesh.faces[f];
  const Vec3 n = (mesh.vertices.row(q[2]) - mesh.vertices.row(q[0]))
                     .transpose()
                     .cross((mesh.vertices.row(q[3]) - mesh.vertices.row(q[1])).transpose());
  return n.norm() > 0 ? Vec3(n.normalized()) : n;
}

}  // namespace

double maxDihedralDegrees(const QuadMesh& mesh) {
  auto normal = [&](int f) { return quadNormal(mesh, f); };
  double mx = 0.0;
  for (const auto& [e, fs] : edgeFaceMap(mesh.faces))
    for (size_t a = 0; a < fs.size(); ++a)
      for (size_t b = a + 1; b < fs.size(); ++b)
        mx = std::max(mx, std::acos(std::clamp(normal(fs[a]).dot(normal(fs[b])), -1.0, 1.0)) *
                              180.0 / M_PI);
  return mx;
}

double maxKinkDegrees(const QuadMesh& mesh) {
  auto normal = [&](int f) { return quadNormal(mesh, f); };
  auto angle = [&](int f, int g) {
    return std::acos(std::clamp(normal(f).dot(normal(g)), -1.0, 1.0)) * 180.0 / M_PI;
  };
  const auto edgeFaces = edgeFaceMap(mesh.faces);
  // The face across the edge of f opposite to edge (a, b), or -1.
  auto beyond = [&](int f, int a, int b) {
    const auto& q = mesh.faces[f];
    for (int k = 0; k < 4; ++k) {
      int c = q[k], d = q[(k + 1) % 4];
      if (c == a || c == b || d == a || d == b) continue;
      const auto& fs = edgeFaces.at(edgeKey(c, d));
      for (int g : fs)
        if (g != f) return g;
    }
    return -1;
  };
  double mx = 0.0;
  for (const auto& [e, fs] : edgeFaces) {
    if (fs.size() != 2 || mesh.facePatch[fs[0]] == mesh.facePatch[fs[1]]) continue;
    const int L = fs[0], R = fs[1];
    double ref = 0.0;
    int nref = 0;
    int LL = beyond(L, e.first, e.second), RR = beyond(R, e.first, e.second);
    if (LL >= 0) {
      ref += angle(LL, L);
      ++nref;
    }
    if (RR >= 0) {
      ref += angle(R, RR);
      ++nref;
    }
    double kink = angle(L, R) - (nref > 0 ? ref / nref : 0.0);
    mx = std::max(mx, kink);
  }
  return mx;
}

}  // namespace rotpatch::geometry

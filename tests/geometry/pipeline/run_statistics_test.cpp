// The run's distances both ways (twoSidedDeviation) against a brute-force distance written
// here independently (point to triangle by projection and edge clamping, over every triangle),
// after random rigid motions; and the largest dihedral angle on meshes whose answer is known.

#include "geometry/pipeline/run_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/model/closest_point.h"

namespace rotpatch::geometry {
namespace {

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Distance of p to triangle (a, b, c): the plane distance if the projection falls inside, else
// the nearest edge.
double triangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  if (n.norm() > 0) {
    const Vec3 u = n.normalized();
    const Vec3 q = p - u * (p - a).dot(u);
    const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                        (a - c).cross(q - c).dot(n) >= 0;
    if (inside) return std::abs((p - a).dot(u));
  }
  return std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
}

double bruteDistance(const Vec3& p, const MatX3& V, const Eigen::Matrix<int, Eigen::Dynamic, 3>& F) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    best = std::min(best, triangleDistance(p, V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                                           V.row(F(f, 2)).transpose()));
  return best;
}

Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

// The design: z = 0.1 sin(3x) cos(2y) on [0, 1]^2 as an n x n grid of triangle pairs.
IndexedTriangles design(int n, const Mat3& R, const Vec3& t) {
  IndexedTriangles d;
  d.vertices.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      d.vertices.row(j * (n + 1) + i) = (R * Vec3(x, y, 0.1 * std::sin(3 * x) * std::cos(2 * y)) + t).transpose();
    }
  d.faces.resize(2 * n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, e = a + n + 1;
      d.faces.row(2 * (j * n + i)) << a, b, c;
      d.faces.row(2 * (j * n + i) + 1) << a, c, e;
    }
  return d;
}

// The result: an m x m quad grid over [0.1, 0.9]^2 (smaller than the design, as a result that
// shrinks from the boundary), at z = 0.02 + 0.08 x y.
QuadMesh result(int m, const Mat3& R, const Vec3& t) {
  QuadMesh q;
  q.vertices.resize((m + 1) * (m + 1), 3);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= m; ++i) {
      const double x = 0.1 + 0.8 * i / m, y = 0.1 + 0.8 * j / m;
      q.vertices.row(j * (m + 1) + i) = (R * Vec3(x, y, 0.02 + 0.08 * x * y) + t).transpose();
    }
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const int a = j * (m + 1) + i;
      q.faces.push_back({a, a + 1, a + m + 2, a + m + 1});
      q.facePatch.push_back(0);
    }
  return q;
}

TEST(TwoSidedDeviation, MatchesABruteForceDistanceBothWaysAfterRigidMotions) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    const Mat3 R = randomRotation(rng);
    const Vec3 t(std::uniform_real_distribution<double>(-5, 5)(rng), 2.0, -1.0);
    for (auto [n, m] : {std::pair{6, 4}, std::pair{10, 7}}) {
      const IndexedTriangles in = design(n, R, t);
      const QuadMesh mesh = result(m, R, t);
      const TriangleSet set(in.vertices, in.faces);
      const double diag = 2.0;
      const TwoSidedDeviation d = twoSidedDeviation(
          mesh, [&](const Vec3& x) { return set.closest(x).point; }, in.vertices, diag);
      // Brute force, mesh to input: the vertices and the 3 x 3 interior bilinear samples.
      double sum = 0, mx = 0;
      int count = 0;
      auto add = [&](double dist) {
        sum += dist * dist;
        mx = std::max(mx, dist);
        ++count;
      };
      for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
        add(bruteDistance(mesh.vertices.row(v).transpose(), in.vertices, in.faces));
      for (const auto& q : mesh.faces)
        for (int i = 1; i <= 3; ++i)
          for (int j = 1; j <= 3; ++j) {
            const double a = i / 4.0, b = j / 4.0;
            auto X = [&](int k) -> Vec3 { return mesh.vertices.row(q[k]).transpose(); };
            add(bruteDistance((1 - a) * (1 - b) * X(0) + a * (1 - b) * X(1) + a * b * X(2) + (1 - a) * b * X(3),
                              in.vertices, in.faces));
          }
      EXPECT_NEAR(d.meshToInput.max, mx / diag, 1e-12);
      EXPECT_NEAR(d.meshToInput.rms, std::sqrt(sum / count) / diag, 1e-12);
      // Brute force, input to mesh: every input vertex to the quads split along the shorter
      // diagonal.
      const IndexedTriangles tri = quadMeshTriangles(mesh);
      EXPECT_EQ(tri.faces.rows(), 2 * static_cast<Eigen::Index>(mesh.faces.size()));
      sum = mx = 0;
      count = 0;
      for (Eigen::Index v = 0; v < in.vertices.rows(); ++v)
        add(bruteDistance(in.vertices.row(v).transpose(), tri.vertices, tri.faces));
      EXPECT_NEAR(d.inputToMesh.max, mx / diag, 1e-12);
      EXPECT_NEAR(d.inputToMesh.rms, std::sqrt(sum / count) / diag, 1e-12);
      // The design reaches beyond the result: the input-to-mesh side is the larger, and it is
      // the Hausdorff distance (the corner (0, 0) is about 0.1 sqrt(2) from the result).
      EXPECT_GT(d.inputToMesh.max, d.meshToInput.max);
      EXPECT_EQ(d.hausdorff(), d.inputToMesh.max);
      EXPECT_GT(d.hausdorff() * diag, 0.1 * std::sqrt(2.0) - 0.02);
    }
  }
}

TEST(TwoSidedDeviation, IsZeroForTheSameSurface) {
  const QuadMesh mesh = result(5, Mat3::Identity(), Vec3::Zero());
  const IndexedTriangles tri = quadMeshTriangles(mesh);
  const TriangleSet set(tri.vertices, tri.faces);
  const TwoSidedDeviation d = twoSidedDeviation(
      mesh, [&](const Vec3& x) { return set.closest(x).point; }, tri.vertices, 1.0);
  EXPECT_NEAR(d.inputToMesh.max, 0.0, 1e-12);
  // The bilinear interior samples of a twisted quad leave its two triangles a little.
  EXPECT_LT(d.meshToInput.max, 1e-3);
}

TEST(MaxDihedral, IsZeroOnAPlaneAndTheFoldAngleAtAFold) {
  QuadMesh flat = result(4, Mat3::Identity(), Vec3::Zero());
  for (Eigen::Index v = 0; v < flat.vertices.rows(); ++v) flat.vertices(v, 2) = 0.0;
  EXPECT_NEAR(maxDihedralDegrees(flat), 0.0, 1e-9);
  for (double fold : {30.0, 90.0, 150.0}) {
    // Two unit quads sharing the edge x = 0, the second turned up by `fold` degrees.
    const double a = fold * M_PI / 180.0;
    QuadMesh m;
    m.vertices.resize(6, 3);
    m.vertices << -1, 0, 0, 0, 0, 0, 0, 1, 0, -1, 1, 0, std::cos(a), 0, std::sin(a), std::cos(a), 1,
        std::sin(a);
    m.faces = {{0, 1, 2, 3}, {1, 4, 5, 2}};
    m.facePatch = {0, 1};
    EXPECT_NEAR(maxDihedralDegrees(m), fold, 1e-9) << fold;
  }
}

}  // namespace
}  // namespace rotpatch::geometry

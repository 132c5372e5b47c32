#include "geometry/meshing/post_process.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "examples/generators/c1_sweep.h"
#include "geometry/meshing/laplacian_smoothing.h"
#include "geometry/pipeline/run_output.h"
#include "tests/support/c1_case.h"
#include "tests/support/quad_checks.h"
#include "tests/support/t_junction_case.h"

namespace rotpatch::geometry {
namespace {

struct Processed {
  SideCounts counts;
  std::vector<PatchGrid> grids;
  QuadMesh mesh;
};

Processed process(const PatchAssembly& as, double l, const PostProcessOptions& po = {}) {
  Processed out;
  TessellationOptions to;
  to.edgeLength = l;
  auto sc = computeSideCounts(as, to);
  EXPECT_TRUE(sc.isOk()) << sc.status().message();
  out.counts = sc.value();
  out.grids = tessellate(as, out.counts);
  auto qm = postProcess(as, out.counts, out.grids, po);
  EXPECT_TRUE(qm.isOk()) << qm.status().message();
  out.mesh = qm.value();
  return out;
}

double bboxDiagonal(const MatX3& X) {
  return (X.colwise().maxCoeff() - X.colwise().minCoeff()).norm();
}

TEST(PostProcess, ExactC1AssemblyNeedsNoTransition) {
  for (bool closed : {false, true})
    for (double l : {0.02, 0.01}) {
      SCOPED_TRACE(std::string(closed ? "ring " : "canopy ") + std::to_string(l));
      auto c = testing::makeC1Case(closed ? examples::c1Ring() : examples::c1Canopy(), 4000, 3, 5);
      Processed r = process(c.assembly, l);
      EXPECT_EQ(r.mesh.numTransitionFaces(), 0);
      EXPECT_TRUE(r.mesh.converged);
      int nf = 0;
      for (const auto& g : r.grids) nf += g.nu * g.nv;
      EXPECT_EQ(r.mesh.numFaces(), nf);
      PolygonSoup soup = quadMeshSoup(r.mesh, Normalization{});
      const double diag = bboxDiagonal(r.mesh.vertices);
      const int euler = testing::expectSeamless(soup, 1e-6 * diag);
      EXPECT_EQ(euler, closed ? 0 : 1);  // a band or a disk
      EXPECT_GT(testing::expectRowsCongruent(soup, "row_", 1e-9), 0);
    }
}

TEST(PostProcess, TJunctionMergesIntoOneManifoldMesh) {
  PatchAssembly as = testing::tJunctionAssembly(300);
  // l = 0.1: 6 + 9 columns put the tessellation's junction vertex where the patches meet.
  Processed r = process(as, 0.1);
  EXPECT_EQ(r.counts.nu[0], 15);
  EXPECT_EQ(r.mesh.numTransitionFaces(), 0);
  PolygonSoup soup = quadMeshSoup(r.mesh, Normalization{});
  EXPECT_EQ(testing::expectSeamless(soup, 1e-6), 1);
  // One vertex fewer than the grids' vertex count for each shared boundary position.
  int gridVertices = 0;
  for (const auto& g : r.grids) gridVertices += static_cast<int>(g.points.rows());
  // A's top side: 16 positions, one of them shared by three patches (the junction); the B-C
  // seam: nv more.
  const int shared = 17 + r.counts.nv[1];
  EXPECT_EQ(r.mesh.vertices.rows(), gridVertices - shared);
}

TEST(PostProcess, GapsGiveASmoothSeamlessTransitionAndFixedRowsStayCongruent) {
  PatchAssembly as = testing::tJunctionAssembly(300);
  // Open gaps: shift patch C sideways and shrink patch B's radius a little.
  as.patches[2].axisPoint += Vec3(0.004, 0, 0);
  MatX3 P = as.patches[1].profile.controlPoints();
  P.col(0) *= 0.995;
  as.patches[1].profile = CubicBSpline(P);
  Processed r = process(as, 0.04);
  const QuadMesh& m = r.mesh;
  EXPECT_GT(m.numTransitionFaces(), 0);
  EXPECT_LT(m.numTransitionFaces(), m.numFaces() / 2);
  PolygonSoup soup = quadMeshSoup(m, Normalization{});
  EXPECT_EQ(testing::expectSeamless(soup, 1e-6), 1);
  EXPECT_GT(testing::expectRowsCongruent(soup, "row_", 1e-9), 0);
  // Fixed vertices keep their tessellation position exactly.
  for (int p = 0; p < 3; ++p)
    for (int i = 0; i < r.grids[p].points.rows(); ++i) {
      int v = m.gridVertex[p][i];
      if (!m.vertexFree[v] && !m.vertexMerged[v]) {
        EXPECT_EQ((m.vertices.row(v) - r.grids[p].points.row(i)).norm(), 0.0);
      }
    }
  // Transition faces have a free or moved vertex; fixed faces none.
  for (int f = 0; f < m.numFaces(); ++f) {
    bool disturbed = false;
    for (int v : m.faces[f]) disturbed |= m.vertexFree[v] || m.vertexMoved[v];
    EXPECT_EQ(m.faceFixed[f] != 0, !disturbed);
  }
}

TEST(PostProcess, SmallerDeltaSGivesAWiderTransitionRegion) {
  PatchAssembly as = testing::tJunctionAssembly(300);
  as.patches[2].axisPoint += Vec3(0.01, 0, 0);
  int previous = -1, first = -1;
  for (double ds : {0.5, 0.05, 0.01, 0.002}) {
    SCOPED_TRACE(ds);
    PostProcessOptions po;
    po.deltaS = ds;
    po.maxIterations = 100;
    Processed r = process(as, 0.03, po);
    EXPECT_GE(r.mesh.numTransitionFaces(), previous);
    EXPECT_TRUE(r.mesh.converged);
    previous = r.mesh.numTransitionFaces();
    if (first < 0) first = previous;
  }
  EXPECT_GT(first, 0);
  EXPECT_GT(previous, 2 * first);
}

// The largest angle (degrees) between the normals of two faces sharing an edge.
double largestDihedral(const QuadMesh& m) {
  auto normal = [&](int f) -> Vec3 {
    const auto& q = m.faces[f];
    return (m.vertices.row(q[2]) - m.vertices.row(q[0]))
        .transpose()
        .cross((m.vertices.row(q[3]) - m.vertices.row(q[1])).transpose())
        .normalized();
  };
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 4; ++k) {
      int a = m.faces[f][k], b = m.faces[f][(k + 1) % 4];
      edges[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  double mx = 0;
  for (const auto& [e, fs] : edges)
    if (fs.size() == 2)
      mx = std::max(mx, std::acos(std::clamp(normal(fs[0]).dot(normal(fs[1])), -1.0, 1.0)) * 180 /
                            M_PI);
  return mx;
}

// Patches of different radii meet with a gap and different face sizes across the seams. The
// umbrella test (the paper's) also counts the change of spacing, so its region grows until the
// smoothing's spacing matches each patch's; the normal test stops where the mesh is smooth. Its
// region is narrower, the mesh as smooth (no fold, its largest dihedral angle within 1.5 degrees
// of the umbrella's), seamless, and its fixed rows stay congruent.
TEST(PostProcess, NormalGrowthTestGivesANarrowerRegionThatIsAsSmooth) {
  PatchAssembly as = testing::tJunctionAssembly(300);
  // Patch C turned about its own axis: it stays on its surface of revolution, so its seams open
  // along the surface (its rows no longer meet A's and B's), plus a small gap across.
  as.patches[2].angle0 += 0.02;
  as.patches[2].angle1 += 0.02;
  MatX3 P = as.patches[1].profile.controlPoints();
  P.col(0) *= 0.998;
  as.patches[1].profile = CubicBSpline(P);
  for (double l : {0.04, 0.02}) {
    SCOPED_TRACE(l);
    PostProcessOptions umbrella, normal;
    umbrella.growthTest = GrowthTest::kUmbrella;
    normal.growthTest = GrowthTest::kNormal;
    umbrella.maxIterations = normal.maxIterations = 200;
    Processed u = process(as, l, umbrella);
    Processed n = process(as, l, normal);
    ASSERT_TRUE(u.mesh.converged && n.mesh.converged);
    SCOPED_TRACE(::testing::Message() << "n_t umbrella " << u.mesh.numTransitionFaces()
                                      << ", normal " << n.mesh.numTransitionFaces()
                                      << "; largest dihedral " << largestDihedral(u.mesh) << ", "
                                      << largestDihedral(n.mesh));
    // Measured: n_t 159 -> 102 (l 0.04) and 435 -> 207 (l 0.02); dihedral 3.3 -> 4.1 and
    // 2.9 -> 3.7 degrees.
    EXPECT_GT(n.mesh.numTransitionFaces(), 0);
    EXPECT_LT(n.mesh.numTransitionFaces(), 0.8 * u.mesh.numTransitionFaces());
    EXPECT_EQ(foldedEdges(n.mesh), 0);
    EXPECT_LE(largestDihedral(n.mesh), largestDihedral(u.mesh) + 1.5);
    PolygonSoup soup = quadMeshSoup(n.mesh, Normalization{});
    EXPECT_EQ(testing::expectSeamless(soup, 1e-6), 1);
    EXPECT_GT(testing::expectRowsCongruent(soup, "row_", 1e-9), 0);
  }
}

// Without a boundary curve to pull to (PostProcessOptions::closestOnBoundary), preserved boundary
// vertices stay fixed.
TEST(PostProcess, PreservedBoundaryVerticesAreNeverFreed) {
  PatchAssembly as = testing::tJunctionAssembly(300);
  as.patches[2].axisPoint += Vec3(0.01, 0, 0);
  PostProcessOptions po;
  po.preserveBoundary = true;
  Processed r = process(as, 0.04, po);
  int boundary = 0;
  for (int v = 0; v < r.mesh.vertices.rows(); ++v)
    if (r.mesh.vertexBoundary[v]) {
      ++boundary;
      EXPECT_FALSE(r.mesh.vertexFree[v]) << "vertex " << v;
    }
  EXPECT_GT(boundary, 0);
  PolygonSoup soup = quadMeshSoup(r.mesh, Normalization{});
  EXPECT_EQ(testing::expectSeamless(soup, 1e-6), 1);
}

// A 20 x 20 grid on the plane z = 0.3 x - 0.2 y with 4-neighbour umbrellas, its middle 8 x 8
// free and lifted off the plane.
struct PlaneGrid {
  static constexpr int n = 20;
  MatX3 X{n * n, 3};
  std::vector<std::vector<int>> nb = std::vector<std::vector<int>>(n * n);
  std::vector<bool> free = std::vector<bool>(n * n, false);
  static int id(int i, int j) { return j * n + i; }
  static double z(int i, int j) { return 0.3 * i - 0.2 * j; }
  PlaneGrid() {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        X.row(id(i, j)) << i, j, z(i, j);
        if (i > 0) nb[id(i, j)].push_back(id(i - 1, j));
        if (i + 1 < n) nb[id(i, j)].push_back(id(i + 1, j));
        if (j > 0) nb[id(i, j)].push_back(id(i, j - 1));
        if (j + 1 < n) nb[id(i, j)].push_back(id(i, j + 1));
        if (i >= 6 && i < 14 && j >= 6 && j < 14) {
          free[id(i, j)] = true;
          X(id(i, j), 2) += 0.5 * std::sin(i * j);
        }
      }
  }
};

// L^3 x = 0 reproduces affine functions: free vertices of a planar grid return to the plane.
TEST(LaplacianSmoothing, ThirdOrderSmoothingRestoresAPlane) {
  PlaneGrid g;
  ASSERT_TRUE(smoothThirdOrder(g.nb, g.free, g.X).isOk());
  for (int j = 0; j < g.n; ++j)
    for (int i = 0; i < g.n; ++i) EXPECT_NEAR(g.X(g.id(i, j), 2), g.z(i, j), 1e-9) << i << "," << j;
}

// L^3 X, each row from three umbrellas (independent of the sparse rows of the smoothing).
MatX3 thirdOrderResidual(const std::vector<std::vector<int>>& nb, const MatX3& X) {
  MatX3 U = X;
  for (int k = 0; k < 3; ++k) {
    MatX3 next(U.rows(), 3);
    for (int v = 0; v < U.rows(); ++v) next.row(v) = umbrella(nb, U, v).transpose();
    U = next;
  }
  return U;
}

// A grid on a cylinder of radius R (angle step a, height step h) with the uniform umbrellas of
// the post-processing: the two boundary neighbours on the boundary.
struct CylinderGrid {
  int n = 24;
  double R = 5.0, a = 0.1, h = 0.5;
  MatX3 X;
  std::vector<std::vector<int>> nb;
  int id(int i, int j) const { return j * n + i; }
  CylinderGrid() {
    X.resize(n * n, 3);
    nb.resize(n * n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        X.row(id(i, j)) << R * std::cos(a * i), R * std::sin(a * i), h * j;
        const bool boundary = i == 0 || j == 0 || i == n - 1 || j == n - 1;
        auto add = [&](int ii, int jj) {
          if (ii < 0 || jj < 0 || ii >= n || jj >= n) return;
          const bool nbBoundary = ii == 0 || jj == 0 || ii == n - 1 || jj == n - 1;
          if (!boundary || nbBoundary) nb[id(i, j)].push_back(id(ii, jj));
        };
        add(i - 1, j);
        add(i + 1, j);
        add(i, j - 1);
        add(i, j + 1);
      }
  }
  Vec3 closest(const Vec3& p) const {
    Vec3 q(p.x(), p.y(), 0.0);
    if (q.norm() == 0) q = Vec3::UnitX();
    return R * q.normalized() + Vec3(0, 0, p.z());
  }
  // Frees the vertices i in [i0, i1), j in [j0, j1) and moves them radially by up to 5% (noise).
  std::vector<bool> freeNoisyBlock(int i0, int i1, int j0, int j1) {
    std::vector<bool> free(n * n, false);
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) {
        free[id(i, j)] = true;
        X.row(id(i, j)) *= 1.0 + 0.05 * std::sin(0.7 * i + 1.3 * j);
      }
    return free;
  }
  double largestDeviation() const {
    double d = 0;
    for (int v = 0; v < X.rows(); ++v)
      d = std::max(d, (X.row(v).transpose() - closest(X.row(v).transpose())).norm());
    return d;
  }
};

// With the closeness of SmoothingCloseness an affine design is still reproduced exactly (both
// terms vanish on the plane), for any weight.
TEST(LaplacianSmoothing, ClosenessKeepsAPlaneExact) {
  PlaneGrid g;
  const Vec3 normal = Vec3(0.3, -0.2, -1.0).normalized();
  SmoothingCloseness c;
  c.closest = [&](const Vec3& p) { return Vec3(p - p.dot(normal) * normal); };
  for (double lambda : {1e-7, 1e-3, 1.0}) {
    SCOPED_TRACE(lambda);
    MatX3 Y = g.X;
    c.lambda = lambda;
    ASSERT_TRUE(smoothThirdOrder(g.nb, g.free, Y, c).isOk());
    for (int j = 0; j < g.n; ++j)
      for (int i = 0; i < g.n; ++i) EXPECT_NEAR(Y(g.id(i, j), 2), g.z(i, j), 1e-9) << i << "," << j;
  }
}

// A wide free region reaching the boundary of a cylinder grid: the plain fill ignores the
// cylinder; the closeness pulls it back, the more the larger lambda, and a larger lambda costs
// smoothness (a larger L^3 residual at the free vertices).
TEST(LaplacianSmoothing, ClosenessPullsAWideFillToTheDesign) {
  CylinderGrid g;
  const std::vector<bool> free = g.freeNoisyBlock(4, 20, 0, 14);
  const MatX3 start = g.X;
  std::vector<double> deviation, residual;
  for (double lambda : {0.0, 1e-7, 1e-5, 1e-3}) {
    g.X = start;
    SmoothingCloseness c;
    c.closest = [&](const Vec3& p) { return g.closest(p); };
    c.lambda = lambda;
    c.rounds = 5;
    ASSERT_TRUE(smoothThirdOrder(g.nb, free, g.X, c).isOk());
    deviation.push_back(g.largestDeviation());
    const MatX3 U = thirdOrderResidual(g.nb, g.X);
    double r = 0;
    for (int v = 0; v < U.rows(); ++v)
      if (free[v]) r = std::max(r, U.row(v).norm());
    residual.push_back(r);
  }
  SCOPED_TRACE(::testing::Message()
               << "deviations " << deviation[0] << " " << deviation[1] << " " << deviation[2] << " "
               << deviation[3] << ", L^3 residuals " << residual[0] << " " << residual[1] << " "
               << residual[2] << " " << residual[3]);
  // The noise (5% of R) is gone in every case: the fill is smooth at the scale of a few rings.
  for (double d : deviation) EXPECT_LT(d, 0.05 * g.R);
  EXPECT_LT(deviation[1], deviation[0]);
  EXPECT_LT(deviation[2], deviation[1]);
  EXPECT_LT(deviation[3], deviation[2]);
  EXPECT_LT(residual[1], residual[2]);
  EXPECT_LT(residual[2], residual[3]);
}

// The plain smoothing solves (L^3 X)_v = 0 at every free vertex, also where the umbrellas are
// not symmetric (the boundary vertices see only their two boundary neighbours, so L is not a
// symmetric matrix): the residual, from three umbrellas, vanishes on a free region that meets
// the boundary, and the fixed vertices do not move.
TEST(LaplacianSmoothing, ThirdOrderSmoothingSolvesTheFreeRowsWithBoundaryUmbrellas) {
  CylinderGrid g;
  const std::vector<bool> free = g.freeNoisyBlock(6, 18, 0, 6);
  const MatX3 start = g.X;
  ASSERT_TRUE(smoothThirdOrder(g.nb, free, g.X).isOk());
  const MatX3 U = thirdOrderResidual(g.nb, g.X);
  int boundaryFree = 0;
  for (int v = 0; v < g.X.rows(); ++v) {
    if (free[v]) {
      EXPECT_LT(U.row(v).norm(), 1e-9 * g.R) << v;
      boundaryFree += g.nb[v].size() == 2;
    } else {
      EXPECT_EQ((g.X.row(v) - start.row(v)).norm(), 0.0) << v;
    }
  }
  EXPECT_EQ(boundaryFree, 12);  // the free run of the boundary row j = 0
}

// Step 4's automatic cap: 30 rounds up to 3,500 faces, then growing with the rings a region of
// fixed width has (the square root of the face count); an explicit cap is used as given.
TEST(PostProcess, GrowthRoundsFollowTheResolution) {
  EXPECT_EQ(growthRounds(0, 800), 30);
  EXPECT_EQ(growthRounds(0, 3500), 30);
  EXPECT_EQ(growthRounds(0, 14000), 60);
  EXPECT_EQ(growthRounds(0, 20000), 72);
  EXPECT_EQ(growthRounds(7, 20000), 7);
}

// Boundary preservation in the smoothing: a free run of the cylinder grid's boundary row whose
// fixed ends overshoot the design's boundary (the circle z = 0) by 0.2. The pull to the surface
// alone keeps the run on the cylinder but off its boundary; the pull to the boundary curve
// brings it back, the more the larger its weight, while the interior stays on the cylinder.
TEST(LaplacianSmoothing, BoundaryPullKeepsAFreedBoundaryOnTheDesignBoundary) {
  CylinderGrid g;
  std::vector<bool> free(g.n * g.n, false);
  std::vector<char> onBoundary(g.n * g.n, 0);
  for (int i = 0; i < g.n; ++i) {
    onBoundary[g.id(i, 0)] = 1;
    g.X(g.id(i, 0), 2) = 0.2;  // the fixed ends overshoot the design's boundary
  }
  for (int j = 0; j < 10; ++j)
    for (int i = 6; i < 18; ++i) free[g.id(i, j)] = true;
  auto toCircle = [&](const Vec3& p) { return Vec3(g.R * Vec3(p.x(), p.y(), 0).normalized()); };
  const MatX3 start = g.X;
  std::vector<double> offBoundary;
  for (double lambdaB : {0.0, 1e-3, 1.0}) {
    SCOPED_TRACE(lambdaB);
    g.X = start;
    SmoothingCloseness c;
    c.closest = [&](const Vec3& p) { return g.closest(p); };
    c.lambda = 1e-7;
    c.rounds = 5;
    if (lambdaB > 0) {
      c.onBoundary = onBoundary;
      c.closestOnBoundary = toCircle;
      c.boundaryLambda = lambdaB;
    }
    ASSERT_TRUE(smoothThirdOrder(g.nb, free, g.X, c).isOk());
    const Vec3 mid = g.X.row(g.id(12, 0)).transpose();
    offBoundary.push_back((mid - toCircle(mid)).norm());
    for (int v = 0; v < g.X.rows(); ++v)
      if (free[v] && !onBoundary[v]) {
        const Vec3 x = g.X.row(v).transpose();
        EXPECT_LT((x - g.closest(x)).norm(), 0.05 * g.R);
      }
  }
  SCOPED_TRACE(::testing::Message() << "off the boundary curve: " << offBoundary[0] << " "
                                    << offBoundary[1] << " " << offBoundary[2]);
  EXPECT_GT(offBoundary[0], 0.15);
  EXPECT_LT(offBoundary[1], 0.5 * offBoundary[0]);
  EXPECT_LT(offBoundary[2], offBoundary[1]);
  EXPECT_LT(offBoundary[2], 0.02);
}

}  // namespace
}  // namespace rotpatch::geometry

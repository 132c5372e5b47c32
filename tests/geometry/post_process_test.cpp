#include "geometry/post_process.h"

#include <gtest/gtest.h>

#include "examples/generators/c1_sweep.h"
#include "geometry/laplacian_smoothing.h"
#include "geometry/run_output.h"
#include "tests/support/c1_case.h"
#include "tests/support/quad_checks.h"
#include "tests/support/t_junction_case.h"

namespace rotpatch {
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

// L^3 x = 0 reproduces affine functions: free vertices of a planar grid return to the plane.
TEST(LaplacianSmoothing, ThirdOrderSmoothingRestoresAPlane) {
  const int n = 20;
  MatX3 X(n * n, 3);
  std::vector<std::vector<int>> nb(n * n);
  std::vector<bool> free(n * n, false);
  auto id = [&](int i, int j) { return j * n + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      X.row(id(i, j)) << i, j, 0.3 * i - 0.2 * j;
      if (i > 0) nb[id(i, j)].push_back(id(i - 1, j));
      if (i + 1 < n) nb[id(i, j)].push_back(id(i + 1, j));
      if (j > 0) nb[id(i, j)].push_back(id(i, j - 1));
      if (j + 1 < n) nb[id(i, j)].push_back(id(i, j + 1));
      if (i >= 6 && i < 14 && j >= 6 && j < 14) {
        free[id(i, j)] = true;
        X(id(i, j), 2) += 0.5 * std::sin(i * j);
      }
    }
  ASSERT_TRUE(smoothThirdOrder(nb, free, X).isOk());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) EXPECT_NEAR(X(id(i, j), 2), 0.3 * i - 0.2 * j, 1e-9) << i << "," << j;
}

}  // namespace
}  // namespace rotpatch

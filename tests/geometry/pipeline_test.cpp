#include "geometry/pipeline.h"

#include "geometry/closest_point.h"

#include <gtest/gtest.h>

#include "examples/generators/c1_sweep.h"
#include "examples/generators/surfaces.h"
#include "geometry/input_surface.h"
#include "geometry/run_output.h"
#include "geometry/tessellation.h"
#include "tests/support/c1_case.h"
#include "tests/support/c1_layout_case.h"
#include "tests/support/grid_layout_case.h"
#include "tests/support/quad_checks.h"
#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

// How far the exact sweep is from its triangulation (the input's own error), relative to the
// diagonal: the result cannot be expected closer to the input than this.
double inputDiscretisationError(const testing::C1LayoutCase& c) {
  const TriangleSet set(c.input.mesh);
  double d = 0.0;
  for (const auto& p : c.sweep.patches)
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        Vec3 x = p.point(i / 40.0, j / 40.0);
        d = std::max(d, (set.closest(x).point - x).norm());
      }
  return d / c.diagonal;
}

// Item 8: on exact C1 assemblies, n_t <= 2% of n_f and the optimised patches' largest gap below
// 1e-3 of the diagonal; rows congruent; one seamless mesh.
// compas__hypar (../shared, skipped without it): one patch's profile doubled back after the
// optimisation (33 folded edges); the pipeline detects it, optimises again with the fold term and
// keeps that result: no two faces of the final mesh with opposite normals remain.
TEST(Pipeline, AFoldedProfileIsOptimisedAgainWithTheFoldTerm) {
  const std::string shared = testing::sharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is absent";
  auto input = loadInputSurface(shared + "/data/meshes/compas__hypar.obj");
  ASSERT_TRUE(input.isOk()) << input.status().message();
  auto res = runPipeline(input.value(), PipelineOptions{});
  ASSERT_TRUE(res.isOk()) << res.status().message();
  EXPECT_TRUE(res->foldTermUsed);
  EXPECT_EQ(res->foldedPatches, 0);
  EXPECT_TRUE(foldedPatches(res->grids).empty());
  EXPECT_EQ(res->stats.foldedEdges, 0);
  PipelineOptions never;
  never.foldWeight = 0;
  auto plain = runPipeline(input.value(), never);
  ASSERT_TRUE(plain.isOk()) << plain.status().message();
  EXPECT_FALSE(plain->foldTermUsed);
  EXPECT_GT(plain->foldedPatches, 0) << "the case no longer folds: the test needs another input";
  EXPECT_GT(plain->stats.foldedEdges, 0);
}

TEST(Pipeline, C1LayoutsNeedAlmostNoTransition) {
  const std::vector<std::pair<std::string, examples::C1Sweep>> sweeps = {
      {"canopy", examples::c1Canopy()}, {"ring", examples::c1Ring()}, {"saddle ring", examples::c1SaddleRing()}};
  for (const auto& [name, sweep] : sweeps)
    for (int columns : {60, 120})
      for (unsigned motion : {3u, 8u}) {
        const bool closed = sweep.closed;
        SCOPED_TRACE(name + " " + std::to_string(columns) + " " + std::to_string(motion));
        auto c = testing::makeC1LayoutCase(sweep, columns, columns / 3, 2, motion, 0.003);
        auto r = runFromLayout(c.input, c.layout, PipelineOptions{});
        ASSERT_TRUE(r.isOk()) << r.status().message();
        const RunStatistics& s = r->stats;
        EXPECT_LE(s.nt, 0.02 * s.nf) << "n_t " << s.nt << " of " << s.nf;
        EXPECT_LT(s.largestGap, 1e-3);
        EXPECT_LT(s.maxDeviation, 2.0 * inputDiscretisationError(c) + 2e-4);
        EXPECT_LT(s.maxKinkDeg, 1.0);
        EXPECT_GT(s.r, 0.9);
        EXPECT_EQ(s.np, static_cast<int>(c.sweep.patches.size()));
        PolygonSoup soup = quadMeshSoup(r->mesh, c.input.transform);
        const double diag = c.diagonal / c.input.transform.scale;
        EXPECT_EQ(testing::expectSeamless(soup, 1e-6 * diag), closed ? 0 : 1);
        EXPECT_EQ(testing::expectRowsCongruent(soup, "row_", 1e-9), s.kf);
      }
}

TEST(Pipeline, SameInputGivesIdenticalResults) {
  auto c = testing::makeC1LayoutCase(examples::c1Canopy(), 60, 20, 2, 3, 0.003);
  auto a = runFromLayout(c.input, c.layout, PipelineOptions{});
  auto b = runFromLayout(c.input, c.layout, PipelineOptions{});
  ASSERT_TRUE(a.isOk() && b.isOk());
  EXPECT_EQ(a->mesh.vertices, b->mesh.vertices);
  EXPECT_EQ(a->mesh.faces, b->mesh.faces);
  EXPECT_EQ(a->mesh.faceFixed, b->mesh.faceFixed);
}

TEST(Pipeline, IterativeStrategyKeepsTheMeshClose) {
  auto c = testing::makeC1LayoutCase(examples::c1Ring(), 60, 20, 2, 3, 0.003);
  PipelineOptions o;
  o.iterate = 2;
  auto r = runFromLayout(c.input, c.layout, o);
  ASSERT_TRUE(r.isOk()) << r.status().message();
  EXPECT_EQ(r->rounds, 3);
  EXPECT_LT(r->stats.maxDeviation, 2.0 * inputDiscretisationError(c) + 2e-4);
  EXPECT_LE(r->stats.nt, 0.02 * r->stats.nf);
}

TEST(Pipeline, RejectsImpossibleOptions) {
  auto c = testing::makeC1LayoutCase(examples::c1Canopy(), 30, 10, 2, 3);
  PipelineOptions o;
  o.edgeLength = -1;
  auto r = runFromLayout(c.input, c.layout, o);
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.status().code(), ErrorCode::kInvalidInput);
  o = PipelineOptions{};
  o.post.deltaS = 0;
  r = runFromLayout(c.input, c.layout, o);
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.status().code(), ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace rotpatch

namespace rotpatch {
namespace {

// The largest distance of the mesh's boundary vertices from the input's boundary edges,
// relative to the diagonal.
double boundaryDeviation(const QuadMesh& m, const TriMesh& input, double diag) {
  std::vector<std::pair<Vec3, Vec3>> edges;
  for (auto h : input.halfedges())
    if (input.is_boundary(h))
      edges.emplace_back(toEigen(input.point(input.from_vertex_handle(h))), toEigen(input.point(input.to_vertex_handle(h))));
  double worst = 0.0;
  for (int v = 0; v < m.vertices.rows(); ++v) {
    if (!m.vertexBoundary[v]) continue;
    const Vec3 x = m.vertices.row(v).transpose();
    double best = 1e300;
    for (const auto& [a, b] : edges) {
      const Vec3 ab = b - a;
      double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * ab - x).norm());
    }
    worst = std::max(worst, best);
  }
  return worst / diag;
}

struct FreeForm {
  std::string name;
  examples::SurfaceFn f;
};

std::vector<FreeForm> freeForms() {
  return {{"roof", examples::waveRoof()}, {"dome", examples::skewedDome()}, {"saddle", examples::saddle()}};
}

// Free-form surfaces with a 4 x 3 grid layout (the segmentation aside; a grid is not aligned
// with the surfaces' rotational directions, so the patches conflict and need transitions): one
// seamless mesh of congruent rows, close to the input; on the saddle, item 9's targets (r >= 0.5,
// largest deviation under 1% of the diagonal).
TEST(Pipeline, FreeFormGridLayoutsGiveSeamlessMeshesOfCongruentRows) {
  for (const auto& ff : freeForms()) {
    SCOPED_TRACE(ff.name);
    auto c = testing::makeGridLayoutCase(ff.f, 48, 36, {12, 24, 36}, {12, 24});
    auto r = runFromLayout(c.input, c.layout, PipelineOptions{});
    ASSERT_TRUE(r.isOk()) << r.status().message();
    const RunStatistics& s = r->stats;
    EXPECT_EQ(s.np, 12);
    EXPECT_LT(s.rmsDeviation, 0.01);
    EXPECT_LT(s.maxDeviation, 0.05);
    EXPECT_LT(s.maxKinkDeg, 5.0);
    EXPECT_GT(s.r, 0.3);
    if (ff.name == "saddle") {
      EXPECT_GE(s.r, 0.5);
      EXPECT_LT(s.maxDeviation, 0.01);
    }
    PolygonSoup soup = quadMeshSoup(r->mesh, c.input.transform);
    const double diag = c.diagonal / c.input.transform.scale;
    EXPECT_EQ(testing::expectSeamless(soup, 1e-6 * diag), 1);
    EXPECT_EQ(testing::expectRowsCongruent(soup, "row_", 1e-9), s.kf);
  }
}

// Rows aligned along the profiles (tessellation.row_alignment_rounds, an addition to Section
// 3.5) against the paper's uniform rows on the free-form grid layouts: the mesh kept is never
// worse in r, and on a surface whose seams slide (the wave roof) it is better, with its rows
// still congruent. Measured: roof r 0.650 -> 0.675, dome 0.599 -> 0.625, saddle 0.786 -> 0.797.
TEST(Pipeline, AlignedRowsNeedLessTransitionThanUniformRows) {
  int better = 0;
  for (const auto& ff : freeForms()) {
    SCOPED_TRACE(ff.name);
    auto c = testing::makeGridLayoutCase(ff.f, 48, 36, {16, 32}, {18});
    PipelineOptions uniformRows;
    uniformRows.rowAlignmentRounds = 0;
    auto u = runFromLayout(c.input, c.layout, uniformRows);
    auto a = runFromLayout(c.input, c.layout, PipelineOptions{});
    ASSERT_TRUE(u.isOk() && a.isOk());
    EXPECT_FALSE(u->stats.rowsAligned);
    SCOPED_TRACE(::testing::Message() << "r uniform " << u->stats.r << ", aligned " << a->stats.r);
    EXPECT_GE(a->stats.r, u->stats.r);
    EXPECT_LE(a->stats.foldedEdges, u->stats.foldedEdges);
    if (a->stats.rowsAligned && a->stats.r > u->stats.r + 0.01) ++better;
    if (ff.name == "roof") {
      EXPECT_TRUE(a->stats.rowsAligned);
      EXPECT_GT(a->stats.r, u->stats.r + 0.01);
    }
    PolygonSoup soup = quadMeshSoup(a->mesh, c.input.transform);
    EXPECT_EQ(testing::expectRowsCongruent(soup, "row_", 1e-9), a->stats.kf);
  }
  EXPECT_GE(better, 1);
}

TEST(Pipeline, TJunctionLayoutGivesOneSeamlessMesh) {
  auto c = testing::makeGridLayoutCase(examples::waveRoof(), 48, 32, {24}, {16}, {12, 36});
  ASSERT_EQ(c.layout.patches.size(), 5u);
  auto r = runFromLayout(c.input, c.layout, PipelineOptions{});
  ASSERT_TRUE(r.isOk()) << r.status().message();
  // The long lower sides are the sums of the upper short ones.
  int splitSides = 0;
  for (int p = 0; p < r->assembly.numPatches(); ++p)
    for (int k = 0; k < 4; ++k)
      if (r->counts.count[p][k].size() > 1) {
        ++splitSides;
        int sum = 0;
        for (int n : r->counts.count[p][k]) sum += n;
        EXPECT_EQ(sum, isArcSide(k) ? r->counts.nu[p] : r->counts.nv[p]);
      }
  EXPECT_GE(splitSides, 2);
  PolygonSoup soup = quadMeshSoup(r->mesh, c.input.transform);
  EXPECT_EQ(testing::expectSeamless(soup, 1e-6 * c.diagonal / c.input.transform.scale), 1);
  EXPECT_EQ(testing::expectRowsCongruent(soup, "row_", 1e-9), r->stats.kf);
  EXPECT_LT(r->stats.maxDeviation, 0.05);
}

TEST(Pipeline, PreserveBoundaryKeepsTheBoundary) {
  auto c = testing::makeGridLayoutCase(examples::skewedDome(), 40, 40, {20}, {20});
  auto plain = runFromLayout(c.input, c.layout, PipelineOptions{});
  PipelineOptions o;
  o.preserveBoundary = true;
  auto kept = runFromLayout(c.input, c.layout, o);
  ASSERT_TRUE(plain.isOk() && kept.isOk());
  const double dPlain = boundaryDeviation(plain->mesh, c.input.mesh, c.diagonal);
  const double dKept = boundaryDeviation(kept->mesh, c.input.mesh, c.diagonal);
  // Measured (dome, 2 x 2 patches, boundary weight 10): 0.032 of the diagonal kept against 0.053
  // without (uniform rows: 0.043 without); a boundary weight of 100 reaches 0.008 but moves the
  // interior (largest deviation 0.16 of the diagonal), so the default stays at 10.
  SCOPED_TRACE("boundary deviation kept " + std::to_string(dKept) + ", plain " + std::to_string(dPlain));
  EXPECT_LT(dKept, 0.65 * dPlain);
  // Boundary vertices may join the transition region, pulled to the input's boundary curve, so
  // that no crease is left where a seam meets the boundary (with them fixed: 12 degrees on the
  // wave roof at eps_s 2e-5; 1.5 degrees now).
  EXPECT_LT(kept->stats.maxKinkDeg, 5.0);
  // The boundary loop is kept: a disk.
  PolygonSoup soup = quadMeshSoup(kept->mesh, c.input.transform);
  EXPECT_EQ(testing::expectSeamless(soup, 1e-6 * c.diagonal / c.input.transform.scale), 1);
}

TEST(Pipeline, PlanarOptionGivesPlanarFixedFacesOnAFreeFormSurface) {
  auto c = testing::makeGridLayoutCase(examples::waveRoof(), 36, 24, {12, 24}, {12});
  PipelineOptions o;
  o.optimization.planar = true;
  auto r = runFromLayout(c.input, c.layout, o);
  ASSERT_TRUE(r.isOk()) << r.status().message();
  PolygonSoup soup = quadMeshSoup(r->mesh, c.input.transform);
  EXPECT_GT(r->stats.kf, 0);
  EXPECT_LT(testing::maxRelativeNonPlanarity(soup, "row_"), 1e-9);
  EXPECT_LT(r->stats.rmsDeviation, 0.02);
}

}  // namespace
}  // namespace rotpatch

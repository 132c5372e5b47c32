#include "geometry/pipeline.h"

#include "geometry/closest_point.h"

#include <gtest/gtest.h>

#include "examples/generators/c1_sweep.h"
#include "geometry/run_output.h"
#include "tests/support/c1_case.h"
#include "tests/support/c1_layout_case.h"
#include "tests/support/quad_checks.h"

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
  EXPECT_LT(r->stats.maxDeviation, 1e-3);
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

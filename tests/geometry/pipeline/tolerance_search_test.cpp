// The tolerance search of runPipeline (ToleranceSearchOptions): a ladder of eps_s, keeping the
// result with the most repetition (largest r) among those within the tolerance both ways, on
// the generated saddle.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "examples/generators/sampling.h"
#include "examples/generators/surfaces.h"
#include "geometry/input/input_surface.h"
#include "geometry/pipeline/pipeline.h"

namespace rotpatch::geometry {
namespace {

InputSurface saddleInput() {
  examples::GridOptions g;
  g.nu = g.nv = 36;
  auto in = makeInputSurface(examples::sampleSurface(examples::saddle(), g), "saddle");
  EXPECT_TRUE(in.isOk()) << in.status().message();
  return std::move(in.value());
}

// A small run: about 3,000 remeshed triangles and 1,200 faces.
PipelineOptions smallRun() {
  PipelineOptions o;
  o.remeshing.targetTriangles = 3000;
  o.targetFaces = 1200;
  return o;
}

// The result of a search is the run made directly at its eps_s (no search).
void expectTheDirectRun(const InputSurface& input, PipelineOptions direct,
                        const PipelineResult& searched) {
  direct.toleranceSearch.enabled = false;
  direct.segmentation.epsS = searched.stats.epsS;
  auto same = runPipeline(input, direct);
  ASSERT_TRUE(same.isOk()) << same.status().message();
  EXPECT_TRUE(same->stats.toleranceSearch.empty());
  EXPECT_EQ(same->mesh.vertices, searched.mesh.vertices);
  EXPECT_EQ(same->mesh.faces, searched.mesh.faces);
  EXPECT_EQ(same->mesh.faceFixed, searched.mesh.faceFixed);
  EXPECT_EQ(same->stats.deviation.hausdorff(), searched.stats.deviation.hausdorff());
}

// Asking for 2% steps eps_s down the ladder from startFactor * eps_s; the search stops
// `patience` steps after the first attempt within, and keeps the attempt with the largest r
// among those within, which is the run made directly at its eps_s.
TEST(ToleranceSearch, KeepsTheLargestRWithinTheTolerance) {
  const InputSurface input = saddleInput();
  PipelineOptions o = smallRun();
  o.tolerance = 0.02;
  auto res = runPipeline(input, o);
  ASSERT_TRUE(res.isOk()) << res.status().message();
  const RunStatistics& st = res->stats;
  const auto& a = st.toleranceSearch;
  ASSERT_GE(a.size(), 1u);
  const double first = o.segmentation.epsS * o.toleranceSearch.startFactor;
  int firstWithin = -1;
  double bestR = -1;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a[k].epsS, first * std::pow(o.toleranceSearch.factor, k), 1e-15);
    EXPECT_FALSE(a[k].coarse);
    if (!a[k].failure.empty()) continue;
    if (a[k].hausdorff <= 0.02) {
      if (firstWithin < 0) firstWithin = static_cast<int>(k);
      bestR = std::max(bestR, a[k].r);
    }
  }
  ASSERT_GE(firstWithin, 0) << "no attempt within 2%";
  // Stopped patience steps after the first within (or at the last attempt).
  EXPECT_EQ(a.size(), std::min<size_t>(firstWithin + 1 + o.toleranceSearch.patience,
                                       o.toleranceSearch.maxAttempts));
  EXPECT_TRUE(st.toleranceMet);
  EXPECT_LE(st.deviation.hausdorff(), 0.02);
  EXPECT_EQ(st.r, bestR);
  EXPECT_EQ(st.tolerance, 0.02);
  bool searched = false;
  for (const auto& [name, sec] : st.stages) searched |= name == "tolerance_search" && sec > 0;
  EXPECT_EQ(searched, a.size() > 1);
  expectTheDirectRun(input, o, res.value());
}

// On a finer tessellation than coarseFaces the steps are first taken at the coarse one; only a
// run at the run's own tessellation is kept.
TEST(ToleranceSearch, TakesTheCoarseStepsFirstAndKeepsAFineRun) {
  const InputSurface input = saddleInput();
  PipelineOptions o = smallRun();
  o.tolerance = 0.02;
  o.toleranceSearch.coarseFaces = 400;
  auto res = runPipeline(input, o);
  ASSERT_TRUE(res.isOk()) << res.status().message();
  const RunStatistics& st = res->stats;
  const auto& a = st.toleranceSearch;
  size_t m = 0;
  while (m < a.size() && a[m].coarse) ++m;
  ASSERT_GE(m, 1u);
  ASSERT_LT(m, a.size());
  for (size_t k = m; k < a.size(); ++k) EXPECT_FALSE(a[k].coarse) << k;
  for (size_t k = 0; k < m; ++k) EXPECT_LT(a[k].nf, a[m].nf) << "coarse step " << k;
  // The fine steps start at the first coarse step within the tolerance.
  size_t within = 0;
  while (within < m && !(a[within].failure.empty() && a[within].hausdorff <= 0.02)) ++within;
  if (within < m) {
    EXPECT_EQ(a[m].epsS, a[within].epsS);
  }
  EXPECT_EQ(st.nf, a[m].nf);
  EXPECT_TRUE(st.toleranceMet);
  expectTheDirectRun(input, o, res.value());
}

// A tolerance no attempt reaches: the closest attempt is kept, toleranceMet is false.
TEST(ToleranceSearch, KeepsTheClosestWhenNoneIsWithin) {
  const InputSurface input = saddleInput();
  PipelineOptions o = smallRun();
  o.tolerance = 1e-6;
  o.toleranceSearch.factor = 0.1;
  o.toleranceSearch.maxAttempts = 2;
  o.toleranceSearch.coarseFaces = 0;
  auto res = runPipeline(input, o);
  ASSERT_TRUE(res.isOk()) << res.status().message();
  const RunStatistics& st = res->stats;
  const auto& a = st.toleranceSearch;
  ASSERT_EQ(a.size(), 2u);
  EXPECT_FALSE(st.toleranceMet);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& x : a)
    if (x.failure.empty()) best = std::min(best, x.hausdorff);
  EXPECT_EQ(st.deviation.hausdorff(), best);
  EXPECT_GT(st.deviation.hausdorff(), 1e-6);
}

// Without the search, one run at eps_s, checked against the tolerance.
TEST(ToleranceSearch, DisabledRunsOnceAndChecks) {
  const InputSurface input = saddleInput();
  PipelineOptions o = smallRun();
  o.tolerance = 1e-6;
  o.toleranceSearch.enabled = false;
  auto res = runPipeline(input, o);
  ASSERT_TRUE(res.isOk()) << res.status().message();
  EXPECT_TRUE(res->stats.toleranceSearch.empty());
  EXPECT_EQ(res->stats.epsS, o.segmentation.epsS);
  EXPECT_FALSE(res->stats.toleranceMet);
  o.tolerance = 0.5;
  res = runPipeline(input, o);
  ASSERT_TRUE(res.isOk()) << res.status().message();
  EXPECT_TRUE(res->stats.toleranceMet);
}

TEST(ToleranceSearch, RejectsBadOptions) {
  const InputSurface input = saddleInput();
  for (double t : {-0.01, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
    PipelineOptions o = smallRun();
    o.tolerance = t;
    auto res = runPipeline(input, o);
    ASSERT_FALSE(res.isOk()) << t;
    EXPECT_EQ(res.status().code(), ErrorCode::kInvalidInput);
  }
  for (double f : {0.0, 1.0, -0.5}) {
    PipelineOptions o = smallRun();
    o.tolerance = 0.01;
    o.toleranceSearch.factor = f;
    EXPECT_EQ(runPipeline(input, o).status().code(), ErrorCode::kInvalidInput) << f;
  }
  PipelineOptions o = smallRun();
  o.tolerance = 0.01;
  o.toleranceSearch.maxAttempts = 0;
  EXPECT_EQ(runPipeline(input, o).status().code(), ErrorCode::kInvalidInput);
  o.toleranceSearch.maxAttempts = 3;
  o.toleranceSearch.startFactor = 0;
  EXPECT_EQ(runPipeline(input, o).status().code(), ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace rotpatch::geometry

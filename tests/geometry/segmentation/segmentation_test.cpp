#include "geometry/segmentation/segmentation.h"

#include <gtest/gtest.h>

#include <set>

#include "geometry/input/input_surface.h"
#include "geometry/input/remesh.h"
#include "geometry/model/closest_point.h"
#include "tests/geometry/segmentation/seg_fixtures.h"
#include "tests/support/test_support.h"

namespace rotpatch::geometry {
namespace {

using testing::SegFixture;

// Every face in exactly one patch; each patch a disk of faces with four distinct corners and
// sides that are chains of its boundary edges from corner to corner.
void expectValidLayout(const PatchLayout& layout) {
  const TriMesh& m = layout.mesh;
  ASSERT_EQ(layout.facePatch.size(), m.n_faces());
  size_t total = 0;
  for (size_t i = 0; i < layout.patches.size(); ++i) {
    const LayoutPatch& p = layout.patches[i];
    SCOPED_TRACE("patch " + std::to_string(i));
    EXPECT_EQ(p.id, static_cast<int>(i));
    total += p.faces.size();
    for (int f : p.faces) EXPECT_EQ(layout.facePatch[f], p.id);
    std::set<int> corners(p.corners.begin(), p.corners.end());
    EXPECT_EQ(corners.size(), 4u);
    for (int k = 0; k < 4; ++k) {
      ASSERT_GE(p.sides[k].size(), 2u);
      EXPECT_EQ(p.sides[k].front(), p.corners[k]);
      EXPECT_EQ(p.sides[k].back(), p.corners[(k + 1) % 4]);
      for (size_t s = 0; s + 1 < p.sides[k].size(); ++s) {
        auto h = m.find_halfedge(OpenMesh::VertexHandle(p.sides[k][s]),
                                 OpenMesh::VertexHandle(p.sides[k][s + 1]));
        ASSERT_TRUE(h.is_valid());
        // The patch lies to the left of its sides.
        auto f = m.face_handle(h);
        ASSERT_TRUE(f.is_valid());
        EXPECT_EQ(layout.facePatch[f.idx()], p.id);
        auto g = m.opposite_face_handle(h);
        if (g.is_valid()) {
          EXPECT_NE(layout.facePatch[g.idx()], p.id);
        }
      }
    }
    EXPECT_TRUE(std::isfinite(p.deltaB));
  }
  EXPECT_EQ(total, m.n_faces());
}

double largestDeltaB(const PatchLayout& layout) {
  double d = 0;
  for (const auto& p : layout.patches) d = std::max(d, p.deltaB);
  return d;
}

// Distance of p from the layout boundary (edges between different patches and the border).
struct LayoutBoundary {
  std::vector<std::pair<Vec3, Vec3>> segments;
  explicit LayoutBoundary(const PatchLayout& layout) {
    const TriMesh& m = layout.mesh;
    for (auto e : m.edges()) {
      auto h = m.halfedge_handle(e, 0);
      auto f = m.face_handle(h), g = m.opposite_face_handle(h);
      if (f.is_valid() && g.is_valid() && layout.facePatch[f.idx()] == layout.facePatch[g.idx()])
        continue;
      segments.emplace_back(toEigen(m.point(m.from_vertex_handle(h))),
                            toEigen(m.point(m.to_vertex_handle(h))));
    }
  }
  double distance(const Vec3& p) const {
    double best = 1e300;
    for (const auto& [a, b] : segments) {
      Vec3 d = b - a;
      double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * d - p).norm());
    }
    return best;
  }
};

SegmentOptions testOptions(double epsS = 0.0025) {
  SegmentOptions o;
  o.epsS = epsS;
  o.directions.sampleFaces = 200;
  return o;
}

// An exact rotational patch (4-control-point profile, the delta_b model) is already one patch.
TEST(Segmentation, ExactRotationalPatchGivesOnePatch) {
  for (unsigned seed : {1u, 2u}) {
    SCOPED_TRACE(seed);
    auto m = examples::randomRigidMotion(seed);
    RotationalPatch rp = examples::bsplinePatch(seed == 2, 1.4);
    examples::GridOptions g;
    g.nu = g.nv = 28;
    g.seed = seed;
    SegFixture fx =
        testing::makeFixture([&](double u, double v) { return m.apply(rp.point(u, v)); }, g);
    SegmentStats stats;
    auto layout = segment(fx.mesh, testOptions(), &stats);
    ASSERT_TRUE(layout.isOk()) << layout.status().message();
    expectValidLayout(*layout);
    EXPECT_EQ(layout->patches.size(), 1u) << layout->message;
    EXPECT_TRUE(layout->converged);
    EXPECT_LT(largestDeltaB(*layout), 0.01 * 0.0025);
    EXPECT_EQ(stats.inserted, 0);
  }
}

// Free-form surfaces: pure quad layouts with every patch within eps_s. At the default eps_s
// (an RMS of 5% of the model size) these gentle surfaces are nearly one patch; a tenth of it
// makes the layout work.
TEST(Segmentation, FreeFormSurfacesGiveQuadLayoutsWithinEps) {
  const double eps = 2.5e-4;
  struct Case {
    const char* name;
    examples::SurfaceFn f;
  };
  for (const Case& c :
       {Case{"wave roof", examples::waveRoof()}, Case{"skewed dome", examples::skewedDome()},
        Case{"saddle", examples::saddle()}}) {
    SCOPED_TRACE(c.name);
    examples::GridOptions g;
    g.nu = g.nv = 30;
    g.seed = 3;
    auto m = examples::randomRigidMotion(11);
    SegFixture fx = testing::makeFixture([&](double u, double v) { return m.apply(c.f(u, v)); }, g);
    auto layout = segment(fx.mesh, testOptions(eps));
    ASSERT_TRUE(layout.isOk()) << layout.status().message();
    expectValidLayout(*layout);
    EXPECT_GE(layout->patches.size(), 2u) << layout->message;
    EXPECT_TRUE(layout->converged) << layout->message;
    for (const auto& p : layout->patches) EXPECT_LE(p.deltaB, eps) << "patch " << p.id;
  }
}

// A shell with a hole and a ragged boundary of cusps (../shared, skipped without it), remeshed
// as the pipeline does: the hole's band is cut once, then its pieces (large disks with 12-20
// corners that cannot yet be split into quads) must be left to later paths rather than count as
// too small to cut; it used to end with "3 patch(es) are not disks".
TEST(Segmentation, ShellWithAHoleAndCuspsGivesAQuadLayout) {
  const std::string shared = testing::sharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is absent";
  auto input = loadInputSurface(shared + "/data/meshes/dos__free_negshell_marc_anet.obj");
  ASSERT_TRUE(input.isOk()) << input.status().message();
  TriMesh mesh = input->mesh;
  ASSERT_TRUE(remesh(mesh).isOk());
  const double eps = 0.0025;
  auto layout = segment(mesh, testOptions(eps));
  ASSERT_TRUE(layout.isOk()) << layout.status().message();
  expectValidLayout(*layout);
  EXPECT_TRUE(layout->converged) << layout->message;
  EXPECT_GE(layout->patches.size(), 2u);
  for (const auto& p : layout->patches) EXPECT_LE(p.deltaB, eps) << "patch " << p.id;
}

// A C1 assembly of three rotational patches (paper Section 4.2) at an eps_s small enough that no
// two of its arcs fit one patch (two neighbouring arcs give delta_b ~ 1e-3): at most four patches,
// and every true seam runs along a layout boundary. The seam's distance to the nearest layout
// boundary is within two mean edge lengths on average along the seam and within four at its
// worst point (the smoothed paths wander by about an edge; over eight samplings with rigid
// motions the average stayed below 1.9 edges and the worst point below 3.6).
TEST(Segmentation, C1AssemblyGivesItsArcs) {
  const examples::C1Sweep sweep = examples::c1CanopyStrong();
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    auto m = examples::randomRigidMotion(seed);
    PolygonSoup soup = sweep.sample(1300, seed);
    examples::applyMotion(soup, m);
    auto in = makeInputSurface(std::move(soup), "c1");
    ASSERT_TRUE(in.isOk());
    const double h = testing::meanEdgeLength(in->mesh);
    auto layout = segment(in->mesh, testOptions(1e-5));
    ASSERT_TRUE(layout.isOk()) << layout.status().message();
    expectValidLayout(*layout);
    EXPECT_LE(layout->patches.size(), 4u) << layout->message;
    EXPECT_GE(layout->patches.size(), 3u) << layout->message;
    EXPECT_TRUE(layout->converged) << layout->message;
    LayoutBoundary boundary(*layout);
    int s = 0;
    for (const auto& seam : sweep.seams(32)) {
      SCOPED_TRACE("seam " + std::to_string(s++));
      double worst = 0, mean = 0;
      for (const Vec3& q : seam) {
        const double d = boundary.distance(in->transform.toNormalized(m.apply(q)));
        worst = std::max(worst, d);
        mean += d / seam.size();
      }
      EXPECT_LT(mean, 2 * h);
      EXPECT_LT(worst, 4 * h);
    }
  }
}

// A cylinder-topology tower (cells about square): a valid quad layout, which needs
// border-to-border paths between its two boundary loops (a band cut once is not a disk).
TEST(Segmentation, TowerGivesAQuadLayout) {
  examples::GridOptions g;
  g.nu = 48;
  g.nv = 36;
  g.periodicU = true;
  g.seed = 5;
  SegFixture fx = testing::makeFixture(examples::twistedTower(), g);
  auto layout = segment(fx.mesh, testOptions());
  ASSERT_TRUE(layout.isOk()) << layout.status().message();
  expectValidLayout(*layout);
  EXPECT_GE(layout->patches.size(), 2u);
  EXPECT_TRUE(layout->converged) << layout->message;
}

// A bent tube (cylinder topology): two torus pieces meeting along a meridian circle. The circle is
// found by a loop of the path graph; with two cuts along the tube it gives a quad layout in which
// the crease runs along a layout boundary.
TEST(Segmentation, BentTubeIsCutByALoopAtItsCrease) {
  examples::GridOptions g;
  g.nu = 30;
  g.nv = 40;
  g.periodicU = true;
  g.seed = 2;
  auto m = examples::randomRigidMotion(4);
  const examples::SurfaceFn tube = examples::bentTube();
  SegFixture fx = testing::makeFixture([&](double u, double v) { return m.apply(tube(u, v)); }, g);
  SegmentStats stats;
  auto layout = segment(fx.mesh, testOptions(1e-4), &stats);
  ASSERT_TRUE(layout.isOk()) << layout.status().message();
  expectValidLayout(*layout);
  EXPECT_TRUE(layout->converged) << layout->message;
  EXPECT_GE(stats.loops, 1) << layout->message;
  EXPECT_GE(layout->patches.size(), 4u);
  LayoutBoundary boundary(*layout);
  double mean = 0;
  const int n = 48;
  for (int i = 0; i < n; ++i)
    mean += boundary.distance(fx.transform.toNormalized(m.apply(tube(double(i) / n, 0.5)))) / n;
  EXPECT_LT(mean, 2 * fx.meanEdge);
}

TEST(Segmentation, SameInputAndSeedGiveTheSameLayout) {
  examples::GridOptions g;
  g.nu = g.nv = 24;
  SegFixture fx = testing::makeFixture(examples::saddle(), g);
  SegmentOptions o = testOptions();
  o.threads = 1;
  auto a = segment(fx.mesh, o);
  o.threads = 2;
  auto b = segment(fx.mesh, o);
  ASSERT_TRUE(a.isOk() && b.isOk());
  EXPECT_EQ(a->facePatch, b->facePatch);
  ASSERT_EQ(a->patches.size(), b->patches.size());
  for (size_t i = 0; i < a->patches.size(); ++i) {
    EXPECT_EQ(a->patches[i].corners, b->patches[i].corners);
    EXPECT_EQ(a->patches[i].deltaB, b->patches[i].deltaB);
  }
  EXPECT_EQ(a->mesh.n_vertices(), b->mesh.n_vertices());
}

// An impossible threshold stops (after o.insertion.maxPaths insertions) with a message saying how
// far it got. How long that takes is for bench_segment, not for a test.
TEST(Segmentation, ImpossibleThresholdEndsWithAClearMessage) {
  examples::GridOptions g;
  g.nu = g.nv = 20;
  SegFixture fx = testing::makeFixture(examples::waveRoof(), g);
  SegmentOptions o = testOptions(1e-12);
  o.insertion.maxPaths = 6;
  auto layout = segment(fx.mesh, o);
  if (layout.isOk()) {
    EXPECT_FALSE(layout->converged);
    EXPECT_NE(layout->message.find("stopped after"), std::string::npos) << layout->message;
    expectValidLayout(*layout);
  } else {
    EXPECT_EQ(layout.status().code(), ErrorCode::kInfeasible);
    EXPECT_NE(layout.status().message().find("stopped after"), std::string::npos)
        << layout.status().message();
  }
}

// No dead ends (issue 18): a minimal-surface saddle with a wavy boundary (Enneper's surface) and
// every mesh of ../shared (when present), remeshed as the pipeline does, give a quad layout at
// each eps_s of the tolerance search's ladder around the default; where a patch cannot be split
// into quads the paths around it are removed (SegmentStats::pathsRemovedForQuads) rather than
// the segmentation failing.
TEST(Segmentation, MinimalSurfacesAndSharedMeshesGiveALayoutAtEveryEps) {
  std::vector<std::pair<std::string, TriMesh>> inputs;
  {
    examples::GridOptions g;
    g.nu = g.nv = 50;
    g.seed = 5;
    auto m = examples::randomRigidMotion(3);
    SegFixture fx = testing::makeFixture(
        [&](double u, double v) { return m.apply(examples::enneperSaddle()(u, v)); }, g);
    inputs.emplace_back("enneper", std::move(fx.mesh));
  }
  const std::string shared = testing::sharedDir();
  if (!shared.empty())
    for (const char* name : {"compas__hypar.obj", "dos__M2_eq_quad2.obj", "dos__pillow_1.obj",
                             "dos__quad_dome.obj", "dos__tri_dome.obj"}) {
      auto input = loadInputSurface(shared + "/data/meshes/" + name);
      ASSERT_TRUE(input.isOk()) << input.status().message();
      inputs.emplace_back(name, input->mesh);
    }
  const double defaultEps = SegmentOptions{}.epsS;
  for (auto& [name, mesh] : inputs) {
    ASSERT_TRUE(remesh(mesh).isOk()) << name;
    for (double eps : {2 * defaultEps, defaultEps / 2, defaultEps / 8}) {
      SCOPED_TRACE(name + " at eps_s " + std::to_string(eps));
      SegmentStats stats;
      auto layout = segment(mesh, testOptions(eps), &stats);
      ASSERT_TRUE(layout.isOk()) << layout.status().message();
      expectValidLayout(*layout);
      if (stats.pathsRemovedForQuads > 0) {
        EXPECT_NE(layout->message.find("could not be split"), std::string::npos) << layout->message;
      }
    }
  }
}

TEST(Segmentation, RejectsBadOptions) {
  SegFixture fx = testing::makeRevolutionFixture(examples::cylinderSurface(), 6, 6, 1);
  auto r = segment(fx.mesh, testOptions(0.0));
  ASSERT_FALSE(r.isOk());
  EXPECT_EQ(r.status().code(), ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace rotpatch::geometry

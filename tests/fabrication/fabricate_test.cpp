// fabricate(): parts, rows and classes on exact surfaces of revolution (issue 5, items 1-3, 8).

#include "fabrication/fabricate.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "examples/generators/surfaces.h"
#include "fabrication/verify.h"
#include "tests/fabrication/fabrication_test_util.h"
#include "tests/support/test_support.h"

namespace rotpatch::fabrication {
namespace {

struct Expect {
  int panels, nodes, beams, webs;
};

void checkRowsAndCounts(const FabricationModel& m) {
  // Every row lies in one class; every part in exactly one class; counts add up.
  for (const auto& row : m.rows)
    for (int p : row.parts) ASSERT_EQ(m.parts[p].classIndex, row.classIndex);
  std::map<PartKind, int> sum;
  for (const auto& c : m.classes) sum[c.kind] += c.count();
  for (PartKind k : {PartKind::kPanel, PartKind::kNode, PartKind::kBeam, PartKind::kWeb})
    EXPECT_EQ(sum[k], m.count(k)) << partKindName(k);
  const auto rep = verifyCongruence(m);
  EXPECT_TRUE(rep.ok()) << (rep.violations.empty() ? "" : rep.violations.front().message);
}

/// Distinct rows per kind (rows of one kind that are one class count once).
std::map<PartKind, int> rowClasses(const FabricationModel& m) {
  std::map<PartKind, std::set<int>> s;
  for (const auto& row : m.rows) s[row.kind].insert(row.classIndex);
  std::map<PartKind, int> out;
  for (auto& [k, v] : s) out[k] = static_cast<int>(v.size());
  return out;
}

TEST(Fabricate, ClosedBandOneClassPerRow) {
  for (int nV : {3, 5}) {
    for (FrameType frame : {FrameType::kNone, FrameType::kSquare, FrameType::kDiagonal}) {
      SCOPED_TRACE("nV " + std::to_string(nV) + " frame " + frameTypeName(frame));
      const int nU = 16;
      auto in = testing::closedBand(nU, nV, 7 + nV);
      FabricationOptions o;
      o.units = "m";
      o.frame = frame;
      o.depthMm = 600;
      auto r = fabricate(in, o);
      ASSERT_TRUE(r.isOk()) << r.status().message();
      const FabricationModel& m = *r;
      checkRowsAndCounts(m);
      Expect e{};
      switch (frame) {
        case FrameType::kNone:
          e = {nV, nV + 1, 2 * nV + 1, 0};
          break;
        // Square webs: every vertical is one straight strut of length D (one class); the two
        // diagonals of an arc edge are planar mirror images, so one class per vertex row; the
        // two diagonals of a profile edge differ.
        case FrameType::kSquare:
          e = {nV, 2 * (nV + 1), 2 * (2 * nV + 1), 1 + (nV + 1) + 2 * nV};
          break;
        case FrameType::kDiagonal:
          e = {nV, (nV + 1) + nV, (2 * nV + 1) + (2 * nV - 1), 4 * nV};
          break;
      }
      EXPECT_EQ(m.classCount(PartKind::kPanel), e.panels);
      EXPECT_EQ(m.classCount(PartKind::kNode), e.nodes);
      EXPECT_EQ(m.classCount(PartKind::kBeam), e.beams);
      if (frame == FrameType::kDiagonal) {
        // Four webs per face; the two to the corners of one arc edge are mirror images, which
        // may be congruent within the tolerance where they are nearly planar.
        EXPECT_LE(m.classCount(PartKind::kWeb), 4 * nV);
        EXPECT_GE(m.classCount(PartKind::kWeb), 2 * nV);
      } else {
        EXPECT_EQ(m.classCount(PartKind::kWeb), e.webs);
      }
      // Every part of a closed band is on a row, and the classes are the rows' classes.
      for (const auto& p : m.parts) EXPECT_GE(p.rowIndex, 0) << p.id;
      auto rc = rowClasses(m);
      EXPECT_EQ(rc[PartKind::kPanel], e.panels);
      EXPECT_EQ(rc[PartKind::kNode], e.nodes);
      EXPECT_EQ(rc[PartKind::kBeam], e.beams);
      for (const auto& row : m.rows) {
        EXPECT_EQ(static_cast<int>(row.parts.size()), nU);
        EXPECT_TRUE(row.closed);
        EXPECT_TRUE(row.hasRotation);
        EXPECT_LT(row.rotationResidualMm, 1e-6 * 10000);
      }
    }
  }
}

}  // namespace
}  // namespace rotpatch::fabrication

namespace rotpatch::fabrication {
namespace {

int classesOf(const FabricationModel& m, PartKind k) { return m.classCount(k); }

TEST(Fabricate, OpenPatchRowsAtSeveralResolutionsAndMotions) {
  for (int res : {0, 1}) {
    const int nU = res ? 9 : 5, nV = res ? 6 : 3;
    SCOPED_TRACE("resolution " + std::to_string(res));
    const auto motion = examples::randomRigidMotion(40 + res, 30.0);
    std::vector<RunPatch> patches{testing::revolutionPatch(0, nU, nV, 1.4, motion)};
    auto in = makeFabricationInput(tessellatePatches(patches), patches, "open.obj");
    ASSERT_TRUE(in.isOk()) << in.status().message();
    auto r = fabricate(*in, testing::metres(FrameType::kSquare));
    ASSERT_TRUE(r.isOk()) << r.status().message();
    checkRowsAndCounts(*r);
    // One panel class per row: the rows are not congruent to one another.
    EXPECT_EQ(classesOf(*r, PartKind::kPanel), nV);
    int panelRows = 0;
    for (const auto& row : r->rows)
      if (row.kind == PartKind::kPanel) {
        ++panelRows;
        EXPECT_EQ(static_cast<int>(row.parts.size()), nU);
        ASSERT_TRUE(row.hasRotation);
        EXPECT_NEAR(std::abs(row.stepAngle), 1.4 / nU, 1e-12);
        // The recorded rotation takes element i to element i + k.
        const Placement p = row.rotation(2);
        const auto& a = r->parts[row.parts[0]].points;
        const auto& b = r->parts[row.parts[2]].points;
        double best = 1e300;
        for (int s = 0; s < 4; ++s) {
          double d = 0;
          for (int q = 0; q < 4; ++q) d = std::max(d, (p.apply(a[q]) - b[(q + s) % 4]).norm());
          best = std::min(best, d);
        }
        EXPECT_LT(best, 1e-6);
      }
    EXPECT_EQ(panelRows, nV);
    // Nodes of a row whose members all reach parts of the patch are one class, on both
    // layers: columns 2 .. nU - 2 (the diagonals reach the bottom nodes of the neighbours,
    // whose normals differ at the ends).
    int nodeRows = 0;
    for (const auto& row : r->rows)
      if (row.kind == PartKind::kNode) {
        ++nodeRows;
        EXPECT_EQ(static_cast<int>(row.parts.size()), nU - 3);
      }
    EXPECT_EQ(nodeRows, 2 * (nV + 1));
  }
}

TEST(Fabricate, CongruentRowsOfDifferentPatchesMerge) {
  // The four-centre oval: arcs 0 and 2, 1 and 3 are congruent, so their rows share classes.
  const auto sweep = examples::c1Ring();
  const int nV = 4;
  auto patches = testing::sweepPatches(sweep, nV, 0.8);
  ASSERT_EQ(patches[0].nU, patches[2].nU);
  auto in = makeFabricationInput(tessellatePatches(patches, 1e-9), patches, "ring.obj");
  ASSERT_TRUE(in.isOk()) << in.status().message();
  auto r = fabricate(*in, testing::metres());
  ASSERT_TRUE(r.isOk()) << r.status().message();
  checkRowsAndCounts(*r);
  EXPECT_EQ(classesOf(*r, PartKind::kPanel), 2 * nV);
  std::map<int, std::set<int>> patchesOfClass;
  for (const auto& row : r->rows)
    if (row.kind == PartKind::kPanel) patchesOfClass[row.classIndex].insert(row.patch);
  for (const auto& [c, ps] : patchesOfClass) {
    SCOPED_TRACE(r->classes[c].id);
    EXPECT_EQ(ps.size(), 2u);
    EXPECT_TRUE(ps == std::set<int>({0, 2}) || ps == std::set<int>({1, 3}));
  }
}

TEST(Fabricate, C1CanopySeamsAreSharedAndRowsHold) {
  const auto sweep = examples::c1Canopy();
  auto patches = testing::sweepPatches(sweep, 5, 0.9);
  auto soup = tessellatePatches(patches, 1e-9);
  auto in = makeFabricationInput(soup, patches, "canopy.obj");
  ASSERT_TRUE(in.isOk()) << in.status().message();
  // The patches share their seams: one connected mesh.
  for (FrameType frame : {FrameType::kNone, FrameType::kDiagonal}) {
    auto r = fabricate(*in, testing::metres(frame, 450));
    ASSERT_TRUE(r.isOk()) << r.status().message();
    checkRowsAndCounts(*r);
    EXPECT_EQ(classesOf(*r, PartKind::kPanel), 3 * 5);  // three different arcs
  }
}

/// z = f(x, y) symmetric in x, over [-5, 5] x [0, 6] (metres), 10 x 6 faces.
examples::SurfaceFn mirrorSymmetric() {
  return [](double u, double v) {
    const double x = -5 + 10 * u, y = 6 * v;
    return Vec3(x, y, 0.08 * x * x + 0.1 * y + 0.01 * y * y * y + 0.03 * x * x * y);
  };
}

TEST(Fabricate, MirrorSymmetricSurfaceHalvesPanelClassesOnlyWithAllowMirror) {
  auto in = testing::plainGrid(mirrorSymmetric(), 10, 6, "mirror.obj");
  auto o = testing::metres();
  auto plain = fabricate(in, o);
  ASSERT_TRUE(plain.isOk()) << plain.status().message();
  EXPECT_EQ(classesOf(*plain, PartKind::kPanel), 60);
  o.allowMirror = true;
  auto mirrored = fabricate(in, o);
  ASSERT_TRUE(mirrored.isOk()) << mirrored.status().message();
  EXPECT_EQ(classesOf(*mirrored, PartKind::kPanel), 30);
  checkRowsAndCounts(*mirrored);
  int mirrors = 0;
  for (const auto& c : mirrored->classes)
    for (const auto& m : c.members) mirrors += m.placement.isMirror();
  EXPECT_GT(mirrors, 0);
  for (const auto& c : plain->classes)
    for (const auto& m : c.members) EXPECT_FALSE(m.placement.isMirror()) << c.id;
}

TEST(Fabricate, VertexMovedByTwiceTheToleranceSplitsItsClass) {
  auto base = testing::closedBand(12, 3, 5);
  // Without rows: the moved vertex's panels leave their class.
  FabricationInput plain = base;
  plain.facePatch.clear();
  plain.faceRow.clear();
  auto o = testing::metres();
  auto before = fabricate(plain, o);
  ASSERT_TRUE(before.isOk());
  EXPECT_EQ(classesOf(*before, PartKind::kPanel), 3);
  // Vertex 13 (row 1): move it along the diagonal of face 12 away from the opposite corner.
  const int v = base.mesh.faces[12][2];
  const int opposite = base.mesh.faces[12][0];
  const Vec3 dir = (base.mesh.points[v] - base.mesh.points[opposite]).normalized();
  const double moveM = 2 * o.toleranceMm / 1000.0;
  plain.mesh.points[v] += moveM * dir;
  auto after = fabricate(plain, o);
  ASSERT_TRUE(after.isOk()) << after.status().message();
  EXPECT_GT(classesOf(*after, PartKind::kPanel), 3);
  const int c12 = after->parts[12].classIndex;
  EXPECT_EQ(after->classes[c12].count(), 1) << "the deformed face is a class of its own";
  checkRowsAndCounts(*after);
  // A quarter of the tolerance does not split it.
  FabricationInput slight = base;
  slight.facePatch.clear();
  slight.faceRow.clear();
  slight.mesh.points[v] += 0.25 * o.toleranceMm / 1000.0 * dir;
  auto small = fabricate(slight, o);
  ASSERT_TRUE(small.isOk());
  EXPECT_EQ(classesOf(*small, PartKind::kPanel), 3);
  // With the pipeline's rows, the row is no longer one class: an error naming the row.
  FabricationInput rows = base;
  rows.mesh.points[v] += moveM * dir;
  auto bad = fabricate(rows, o);
  ASSERT_FALSE(bad.isOk());
  EXPECT_EQ(bad.status().code(), ErrorCode::kInvalidInput);
  EXPECT_NE(bad.status().message().find("row_0_"), std::string::npos) << bad.status().message();
}

TEST(Fabricate, LargerToleranceNeverGivesMoreClasses) {
  // A free-form roof with no symmetry, and a noisy surface of revolution.
  std::vector<FabricationInput> inputs;
  inputs.push_back(testing::plainGrid(examples::waveRoof(12, 8, 0.6), 10, 8, "roof.obj"));
  {
    auto band = testing::closedBand(10, 4, 3);
    band.facePatch.clear();
    band.faceRow.clear();
    examples::addNoise(band.mesh, 0.0006, 9);  // 0.6 mm in metres
    inputs.push_back(band);
  }
  for (const auto& in : inputs) {
    SCOPED_TRACE(in.name);
    std::map<PartKind, int> last;
    for (double tol : {0.05, 0.1, 0.2, 0.4, 0.7, 1.0, 1.5, 2.5, 4.0, 8.0}) {
      SCOPED_TRACE("tol " + std::to_string(tol));
      auto o = testing::metres(FrameType::kSquare, 500);
      o.toleranceMm = tol;
      auto r = fabricate(in, o);
      ASSERT_TRUE(r.isOk()) << r.status().message();
      const auto rep = verifyCongruence(*r);
      EXPECT_TRUE(rep.ok());
      for (PartKind k : {PartKind::kPanel, PartKind::kNode, PartKind::kBeam, PartKind::kWeb}) {
        const int n = r->classCount(k);
        if (last.count(k)) {
          EXPECT_LE(n, last[k]) << partKindName(k);
        }
        last[k] = n;
      }
    }
  }
}

TEST(Fabricate, SharedMeshesClassifyWithoutError) {
  const std::string shared = testing::sharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is absent";
  for (const char* name : {"dos__quad_dome.obj", "dos__tri_dome.obj", "dos__M2_eq_quad2.obj",
                           "dos__pillow_1.obj", "compas_cgal__rhinovault_mesh_1.ply",
                           "compas__hypar.obj", "dos__free_negshell_marc_anet.obj"}) {
    SCOPED_TRACE(name);
    auto in = readFabricationInput(shared + "/data/meshes/" + name);
    ASSERT_TRUE(in.isOk()) << in.status().message();
    auto r = fabricate(*in, testing::metres());
    ASSERT_TRUE(r.isOk()) << r.status().message();
    checkRowsAndCounts(*r);
    EXPECT_EQ(r->count(PartKind::kPanel), static_cast<int>(in->mesh.faces.size()));
    EXPECT_EQ(r->count(PartKind::kNode), static_cast<int>(in->mesh.points.size()));
  }
}

TEST(Fabricate, RejectsImpossibleOptions) {
  auto in = testing::closedBand(8, 2, 1);
  auto o = testing::metres();
  o.units = "ft";
  EXPECT_EQ(fabricate(in, o).status().code(), ErrorCode::kInvalidInput);
  o = testing::metres(FrameType::kSquare, 0.0);
  EXPECT_EQ(fabricate(in, o).status().code(), ErrorCode::kInvalidInput);
  o = testing::metres();
  o.toleranceMm = 0.0;
  EXPECT_EQ(fabricate(in, o).status().code(), ErrorCode::kInvalidInput);
  o = testing::metres();
  o.scale = -1;
  auto r = fabricate(in, o);
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.status().message().find("band.obj"), std::string::npos);
}

TEST(Fabricate, UnitsAndScaleGiveMillimetres) {
  auto in = testing::closedBand(8, 2, 2);
  auto mm = fabricate(in, testing::metres());
  auto o = testing::metres();
  o.units = "cm";
  o.scale = 100;  // cm * 100 = m
  auto cm = fabricate(in, o);
  ASSERT_TRUE(mm.isOk() && cm.isOk());
  for (size_t i = 0; i < mm->parts.size(); i += 7)
    for (size_t k = 0; k < mm->parts[i].points.size(); ++k)
      EXPECT_NEAR((mm->parts[i].points[k] - cm->parts[i].points[k]).norm(), 0.0, 1e-6);
  EXPECT_NEAR((mm->parts[0].points[0] - in.mesh.points[in.mesh.faces[0][0]] * 1000).norm(), 0.0,
              1e-6);
}

}  // namespace
}  // namespace rotpatch::fabrication

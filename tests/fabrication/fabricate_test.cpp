// fabricate(): parts, rows and classes on exact surfaces of revolution (issue 5, items 1-3, 8).

#include "fabrication/fabricate.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "fabrication/verify.h"
#include "tests/fabrication/fabrication_test_util.h"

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
        case FrameType::kNone: e = {nV, nV + 1, 2 * nV + 1, 0}; break;
        // Square webs: every vertical is one straight strut of length D (one class); the two
        // diagonals of an arc edge are planar mirror images, so one class per vertex row; the
        // two diagonals of a profile edge differ.
        case FrameType::kSquare:
          e = {nV, 2 * (nV + 1), 2 * (2 * nV + 1), 1 + (nV + 1) + 2 * nV};
          break;
        case FrameType::kDiagonal: e = {nV, (nV + 1) + nV, (2 * nV + 1) + (2 * nV - 1), 4 * nV}; break;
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

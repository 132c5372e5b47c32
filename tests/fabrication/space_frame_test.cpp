// Double-layer space frames (space_frame.h) and the parts of the top layer (parts.h): counts,
// positions along the normals, members in counter-clockwise order.

#include "fabrication/space_frame.h"

#include <gtest/gtest.h>

#include <cmath>

#include "examples/generators/surfaces.h"
#include "fabrication/fabricate.h"
#include "fabrication/quad_topology.h"
#include "tests/fabrication/fabrication_test_util.h"

namespace rotpatch::fabrication {
namespace {

struct Counts {
  int V, E, F, interiorE;
};

Counts countsOf(const FabricationInput& in) {
  const QuadTopology t = buildQuadTopology(in.mesh);
  Counts c{t.numVertices, static_cast<int>(t.edges.size()), static_cast<int>(t.faces.size()), 0};
  for (const auto& ef : t.edgeFaces) c.interiorE += ef[0] >= 0 && ef[1] >= 0;
  return c;
}

TEST(SpaceFrame, CountsAndLayers) {
  for (int res : {3, 6}) {
    SCOPED_TRACE(res);
    auto in = testing::plainGrid(examples::saddle(10, 2), res + 1, res, "saddle.obj");
    const Counts c = countsOf(in);
    const double D = 700;
    {
      auto r = fabricate(in, testing::metres(FrameType::kSquare, D));
      ASSERT_TRUE(r.isOk());
      EXPECT_EQ(r->count(PartKind::kNode), 2 * c.V);
      EXPECT_EQ(r->count(PartKind::kBeam), 2 * c.E);
      EXPECT_EQ(r->count(PartKind::kWeb), c.V + 2 * c.E);
      for (int v = 0; v < c.V; ++v) {
        const Node& top = r->nodes[v];
        const Node& bottom = r->nodes[c.V + v];
        EXPECT_EQ(bottom.layer, Layer::kBottom);
        EXPECT_LT((top.position - D * top.normal - bottom.position).norm(), 1e-9);
        EXPECT_EQ(top.members.size(), bottom.members.size());
      }
      auto o = testing::metres(FrameType::kSquare, D);
      o.diagonals = false;
      auto nd = fabricate(in, o);
      ASSERT_TRUE(nd.isOk());
      EXPECT_EQ(nd->count(PartKind::kWeb), c.V);
    }
    {
      auto r = fabricate(in, testing::metres(FrameType::kDiagonal, D));
      ASSERT_TRUE(r.isOk());
      EXPECT_EQ(r->count(PartKind::kNode), c.V + c.F);
      EXPECT_EQ(r->count(PartKind::kBeam), c.E + c.interiorE);
      EXPECT_EQ(r->count(PartKind::kWeb), 4 * c.F);
      for (int f = 0; f < c.F; ++f) {
        const Node& b = r->nodes[c.V + f];
        const Panel& p = r->panels[f];
        EXPECT_LT((p.centre - D * p.normal - b.position).norm(), 1e-9);
        EXPECT_EQ(b.source, f);
      }
    }
  }
}

TEST(SpaceFrame, MembersAreCounterClockwiseAboutTheNormal) {
  auto in = testing::plainGrid(examples::saddle(10, 1), 4, 4, "saddle.obj");
  for (FrameType frame : {FrameType::kNone, FrameType::kSquare, FrameType::kDiagonal}) {
    SCOPED_TRACE(frameTypeName(frame));
    auto r = fabricate(in, testing::metres(frame, 500));
    ASSERT_TRUE(r.isOk());
    for (size_t n = 0; n < r->nodes.size(); ++n) {
      const Node& node = r->nodes[n];
      // Members in order about the normal: the signed angles of the members' projections, taken
      // in order, turn counter-clockwise (verticals, along the normal, are skipped).
      std::vector<Vec3> dirs;
      for (int m : node.members) {
        const Member& mem = r->members[m];
        ASSERT_TRUE(mem.nodes[0] == static_cast<int>(n) || mem.nodes[1] == static_cast<int>(n));
        const Vec3 other = mem.nodes[0] == static_cast<int>(n) ? mem.ends[1] : mem.ends[0];
        Vec3 d = other - node.position;
        d -= d.dot(node.normal) * node.normal;
        if (d.norm() > 1e-6 * (other - node.position).norm()) dirs.push_back(d.normalized());
      }
      double turn = 0;
      for (size_t k = 0; k + 1 < dirs.size(); ++k) {
        const double a =
            std::atan2(node.normal.dot(dirs[k].cross(dirs[k + 1])), dirs[k].dot(dirs[k + 1]));
        // The chord and the diagonal towards one neighbour project almost onto one direction
        // (listed chord first): a small negative turn between them is allowed.
        EXPECT_GE(a, frame == FrameType::kNone ? -1e-9 : -0.05) << "node " << n;
        turn += a;
      }
      if (!node.boundary && node.layer == Layer::kTop && frame == FrameType::kNone) {
        EXPECT_NEAR(turn + std::atan2(node.normal.dot(dirs.back().cross(dirs.front())),
                                      dirs.back().dot(dirs.front())),
                    2 * M_PI, 1e-6);
      }
    }
  }
}

TEST(SpaceFrame, MemberEndCutsAndSections) {
  auto in = testing::plainGrid(examples::saddle(10, 2), 3, 3, "saddle.obj");
  auto o = testing::metres(FrameType::kSquare, 600);
  o.nodeSetbackMm = 40;
  auto r = fabricate(in, o);
  ASSERT_TRUE(r.isOk());
  for (const auto& m : r->members) {
    const Vec3 x = (m.ends[1] - m.ends[0]).normalized();
    EXPECT_NEAR(m.length, (m.ends[1] - m.ends[0]).norm(), 1e-9);
    EXPECT_NEAR((m.sectionFrame.transpose() * m.sectionFrame - Mat3::Identity()).norm(), 0, 1e-9);
    EXPECT_NEAR(m.sectionFrame.determinant(), 1.0, 1e-9);
    EXPECT_LT((m.sectionFrame.col(0) - x).norm(), 1e-9);
    for (int e = 0; e < 2; ++e) {
      // The cut plane is 40 mm from the node along the member and contains the node normal.
      const Vec3 inward = e == 0 ? x : Vec3(-x);
      EXPECT_LT((m.endCuts[e].point - (m.ends[e] + 40 * inward)).norm(), 1e-9);
      if ((inward - inward.dot(m.endNormals[e]) * m.endNormals[e]).norm() > 1e-6) {
        EXPECT_NEAR(m.endCuts[e].normal.dot(m.endNormals[e]), 0.0, 1e-9);
      } else {  // a vertical: cut normal to the member
        EXPECT_NEAR(std::abs(m.endCuts[e].normal.dot(inward)), 1.0, 1e-9);
      }
      EXPECT_LT(m.endCuts[e].normal.dot(inward), 0.0);
    }
  }
}

}  // namespace
}  // namespace rotpatch::fabrication

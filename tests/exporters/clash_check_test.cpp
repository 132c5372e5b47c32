// The clash check (issue 20, item 3): the penetration depth of convex pieces against exact
// answers, a structure that clashes on purpose (the fabrication stage's parts as they were
// modelled before the connection model: members through the hubs, panels on the node-centre
// surface) and the connection model's assemblies, which must not clash.

#include "exporters/clash_check.h"

#include <gtest/gtest.h>

#include "examples/generators/sampling.h"
#include "geometry/model/rotational_patch.h"
#include "exporters/class_colours.h"
#include "exporters/connection_model.h"
#include "exporters/export_fabrication.h"
#include "exporters/step_parts.h"
#include "tests/exporters/export_fixture.h"

namespace rotpatch::exporters {
namespace {

/// The faces of the box [lo, hi] moved by x -> R x + t.
ConvexPiece box(const Vec3& lo, const Vec3& hi, const Mat3& R, const Vec3& t) {
  auto P = [&](int i, int j, int k) {
    return Vec3(R * Vec3(i ? hi.x() : lo.x(), j ? hi.y() : lo.y(), k ? hi.z() : lo.z()) + t);
  };
  return convexPiece({{P(0, 0, 0), P(0, 1, 0), P(1, 1, 0), P(1, 0, 0)},
                      {P(0, 0, 1), P(1, 0, 1), P(1, 1, 1), P(0, 1, 1)},
                      {P(0, 0, 0), P(1, 0, 0), P(1, 0, 1), P(0, 0, 1)},
                      {P(0, 1, 0), P(0, 1, 1), P(1, 1, 1), P(1, 1, 0)},
                      {P(0, 0, 0), P(0, 0, 1), P(0, 1, 1), P(0, 1, 0)},
                      {P(1, 0, 0), P(1, 1, 0), P(1, 1, 1), P(1, 0, 1)}});
}

TEST(ClashCheck, PenetrationDepthOfBoxesIsTheLeastSeparatingTranslation) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const auto m = examples::randomRigidMotion(seed, 50.0);
    const ConvexPiece a = box({0, 0, 0}, {100, 40, 20}, m.R, m.t);
    // Overlapping by 7 along x (the least of 7, 40 and 20).
    EXPECT_NEAR(penetrationDepth(a, box({93, 10, 5}, {200, 30, 15}, m.R, m.t)), 7.0, 1e-9);
    // Overlapping by 3 along z, 20 along x.
    EXPECT_NEAR(penetrationDepth(a, box({80, -10, 17}, {120, 50, 40}, m.R, m.t)), 3.0, 1e-9);
    // Touching face to face, and apart.
    EXPECT_NEAR(penetrationDepth(a, box({100, 0, 0}, {150, 40, 20}, m.R, m.t)), 0.0, 1e-9);
    EXPECT_EQ(penetrationDepth(a, box({101, 0, 0}, {150, 40, 20}, m.R, m.t)), 0.0);
    // An edge into a face: a 10 mm cube turned 45 degrees about x, its lowest edge 5 mm below
    // a's top face, well inside it: the least translation is 5 mm along z.
    const Mat3 turn = geometry::rotationAbout(Vec3(1, 0, 0), 0.25 * 3.14159265358979323846);
    const double r = 5.0 * std::sqrt(2.0);
    const ConvexPiece e =
        box({-20, -5, -5}, {20, 5, 5}, m.R * turn, m.R * Vec3(40, 20, 15.0 + r) + m.t);
    EXPECT_NEAR(penetrationDepth(a, e), 5.0, 1e-9);
  }
}

struct Structure {
  fabrication::FabricationModel model;
  StepParts parts;
};

Structure structureOf(const fabrication::FabricationModel& model) {
  Structure s;
  s.model = model;
  auto parts = stepParts(s.model, classColours(s.model));
  EXPECT_TRUE(parts) << parts.status().message();
  s.parts = std::move(parts.value());
  return s;
}

const fabrication::Part* partById(const fabrication::FabricationModel& m, const std::string& id) {
  for (const auto& p : m.parts)
    if (p.id == id) return &p;
  return nullptr;
}

/// Whether the member of part `member` runs along an edge of the panel of part `panel`.
bool alongEdge(const fabrication::FabricationModel& m, const fabrication::Part& member,
               const fabrication::Part& panel) {
  const auto& mem = m.members[member.element];
  const auto& v = m.panels[panel.element].vertices;
  for (size_t k = 0; k < v.size(); ++k) {
    const int a = v[k], b = v[(k + 1) % v.size()];
    if ((mem.nodes[0] == a && mem.nodes[1] == b) || (mem.nodes[0] == b && mem.nodes[1] == a))
      return true;
  }
  return false;
}

// The configuration that clashes on purpose: the fabrication stage's parts as they were built
// before the connection model (members through the hubs to the node centres, panels on the
// node-centre surface).
TEST(ClashCheck, MembersThroughHubsAndPanelsOnTheNodeCentresClash) {
  testing::ModelSpec spec;
  spec.panels = fabrication::PanelType::kBilinear;
  const Structure s = structureOf(testing::specModel(spec));
  StepOptions step;
  ExportChecks checks;
  checkClashes(s.model, s.parts, step, {}, {}, checks);
  ASSERT_TRUE(checks.clashesChecked);
  // A panel through a beam's axis: the least translation that separates them is sideways, by
  // half the section's width (the panel is flat there and lies on one side of the edge).
  const double half = 0.5 * step.beamSection.widthMm;
  int panelBeam = 0, hubMember = 0;
  for (const auto& c : checks.clashes) {
    const auto* a = partById(s.model, c.a);
    const auto* b = partById(s.model, c.b);
    ASSERT_TRUE(a && b);
    if (a->kind == fabrication::PartKind::kBeam && b->kind == fabrication::PartKind::kPanel &&
        alongEdge(s.model, *a, *b)) {
      ++panelBeam;
      EXPECT_GT(c.depthMm, 0.8 * half) << c.a << " " << c.b;
      EXPECT_LT(c.depthMm, 1.2 * half) << c.a << " " << c.b;
    }
    if ((a->kind == fabrication::PartKind::kBeam && b->kind == fabrication::PartKind::kNode) ||
        (b->kind == fabrication::PartKind::kBeam && a->kind == fabrication::PartKind::kNode))
      ++hubMember;
  }
  // Every beam under each panel on its edges, every beam through both of its hubs.
  EXPECT_EQ(panelBeam, 4 * s.model.count(fabrication::PartKind::kPanel));
  EXPECT_GE(hubMember, 2 * s.model.count(fabrication::PartKind::kBeam));
}

/// The connection model of `spec` for the default section, or the largest standard section
/// that fits when it does not (as `rotpatch export` does).
Structure connectedStructure(const testing::ModelSpec& spec, StepOptions& step) {
  const auto model = testing::specModel(spec);
  ExportOptions o;
  EXPECT_TRUE(chooseSection(model, o).isOk());
  step = o.stepOptions;
  return structureOf(connectedModel(model, step.beamSection, o.connection));
}

void expectNoClashes(const ExportChecks& checks) {
  EXPECT_EQ(checks.clashes.size(), 0u);
  for (size_t k = 0; k < checks.clashes.size() && k < 5; ++k)
    ADD_FAILURE() << checks.clashes[k].a << " " << checks.clashes[k].b << " "
                  << checks.clashes[k].depthMm << " mm";
}

TEST(ClashCheck, ConnectionModelAssembliesDoNotClash) {
  struct Case {
    fabrication::FrameType frame;
    bool diagonals;
  };
  for (const Case& k : {Case{fabrication::FrameType::kNone, true},
                        Case{fabrication::FrameType::kSquare, true},
                        Case{fabrication::FrameType::kSquare, false},
                        Case{fabrication::FrameType::kDiagonal, true}})
    for (auto panels : {fabrication::PanelType::kBilinear, fabrication::PanelType::kRotational}) {
      SCOPED_TRACE(std::string(fabrication::frameTypeName(k.frame)) + " " +
                   fabrication::panelTypeName(panels) + (k.diagonals ? "" : " no diagonals"));
      testing::ModelSpec spec;
      spec.frame = k.frame;
      spec.diagonals = k.diagonals;
      spec.panels = panels;
      spec.depthMm = 600.0;
      StepOptions step;
      const Structure s = connectedStructure(spec, step);
      ExportChecks checks;
      checkClashes(s.model, s.parts, step, {}, {}, checks);
      EXPECT_GT(checks.clashPairsTested, s.model.count(fabrication::PartKind::kPanel));
      expectNoClashes(checks);
    }
}

// The two diagonals of a side face of a square frame cross at its middle. Left on their axes
// they clash there, by about the section's width (and nothing else clashes); the connection
// model moves them aside, so that they pass each other a bearing apart.
TEST(ClashCheck, SquareFrameDiagonalsPassEachOtherWhereTheyCross) {
  testing::ModelSpec spec;
  spec.frame = fabrication::FrameType::kSquare;
  spec.panels = fabrication::PanelType::kBilinear;
  spec.depthMm = 600.0;
  const auto model = testing::specModel(spec);
  ExportOptions o;
  ASSERT_TRUE(chooseSection(model, o).isOk());
  const BeamSection& sec = o.stepOptions.beamSection;
  ConnectionSummary summary;
  const auto connected = connectedModel(model, sec, o.connection, &summary);
  ASSERT_GT(summary.crossingMembers, 0);
  // The crossings, found on the axes before the model moved them.
  int crossings = 0;
  for (size_t i = 0; i < model.members.size(); ++i)
    for (size_t j = i + 1; j < model.members.size(); ++j) {
      const auto& a = model.members[i];
      const auto& b = model.members[j];
      if (a.kind != fabrication::PartKind::kWeb || b.kind != fabrication::PartKind::kWeb) continue;
      if (a.nodes[0] == b.nodes[0] || a.nodes[0] == b.nodes[1] || a.nodes[1] == b.nodes[0] ||
          a.nodes[1] == b.nodes[1])
        continue;
      const Vec3 u = a.ends[1] - a.ends[0], v = b.ends[1] - b.ends[0], w = a.ends[0] - b.ends[0];
      const double A = u.dot(u), B = u.dot(v), C = v.dot(v), D = u.dot(w), E = v.dot(w);
      const double den = A * C - B * B;
      if (!(den > 1e-9 * A * C)) continue;
      const double sa = (B * E - C * D) / den, sb = (A * E - B * D) / den;
      if (sa <= 0.05 || sa >= 0.95 || sb <= 0.05 || sb >= 0.95) continue;
      if (((a.ends[0] + sa * u) - (b.ends[0] + sb * v)).norm() >= sec.size()) continue;
      ++crossings;
      // Moved apart along the common normal of their axes, by the section's width and the
      // bearing (less a little for sections not quite square to that normal; the side faces are
      // not quite planar, so the axes were up to a few mm apart), to more than the width apart.
      const auto& ca = connected.members[i];
      const auto& cb = connected.members[j];
      const Vec3 nrm = u.cross(v).normalized();
      const double before = (b.ends[0] - a.ends[0]).dot(nrm);
      const double after = (cb.ends[0] - ca.ends[0]).dot(nrm);
      EXPECT_GT(std::abs(after - before), 0.9 * (sec.widthMm + o.connection.bearingMm));
      EXPECT_LT(std::abs(after - before), sec.widthMm + o.connection.bearingMm + 1e-6);
      EXPECT_GT(std::abs(after), sec.widthMm);
      // Still parallel to the line between their nodes.
      EXPECT_LT((ca.ends[1] - ca.ends[0]).normalized().cross(u.normalized()).norm(), 1e-12);
    }
  // One crossing per side face: under every top chord.
  int topChords = 0;
  for (const auto& m : model.members)
    topChords += m.kind == fabrication::PartKind::kBeam && m.layer == fabrication::Layer::kTop;
  EXPECT_EQ(crossings, topChords);
  // Without moving them, the crossings are the clashes, and the only ones.
  auto unmoved = connected;
  for (size_t i = 0; i < unmoved.members.size(); ++i) {
    const Vec3 back = model.members[i].ends[0] - unmoved.members[i].ends[0];
    for (int e = 0; e < 2; ++e) {
      unmoved.members[i].ends[e] += back;
      unmoved.members[i].endCuts[e].point += back;
    }
  }
  StepOptions step = o.stepOptions;
  const Structure s = structureOf(unmoved);
  ExportChecks checks;
  checkClashes(s.model, s.parts, step, {}, {}, checks);
  EXPECT_EQ(static_cast<int>(checks.clashes.size()), crossings);
  for (const auto& c : checks.clashes) {
    EXPECT_EQ(c.a[0], 'W') << c.a << " " << c.b;
    EXPECT_EQ(c.b[0], 'W') << c.a << " " << c.b;
    EXPECT_LE(c.depthMm, sec.size() + 1e-6);
  }
}

TEST(ClashCheck, ABeamMovedIntoThePanelsIsTheOneThatClashes) {
  testing::ModelSpec spec;
  spec.panels = fabrication::PanelType::kBilinear;
  StepOptions step;
  Structure s = connectedStructure(spec, step);
  ConnectionSummary summary;
  connectedModel(testing::specModel(spec), step.beamSection, {}, &summary);
  // The least gap between a beam and the panels over it is the bearing somewhere; this beam's
  // gap, measured: lift it by that plus 20 mm, 20 mm into its two panels.
  int moved = -1;
  for (size_t i = 0; i < s.parts.instances.size() && moved < 0; ++i) {
    const auto& part = s.model.parts[s.parts.instancePart[i]];
    if (part.kind != fabrication::PartKind::kBeam) continue;
    const auto& m = s.model.members[part.element];
    if (s.model.nodes[m.nodes[0]].boundary || s.model.nodes[m.nodes[1]].boundary) continue;
    moved = static_cast<int>(i);
  }
  ASSERT_GE(moved, 0);
  const auto& part = s.model.parts[s.parts.instancePart[moved]];
  const auto& m = s.model.members[part.element];
  const Vec3 z = m.sectionFrame.col(2);
  // The gap over the beam's axis at its middle: the panels' offset at the node normals, less
  // half the section height (the panels there are straight between the offset corners).
  const Vec3 mid = 0.5 * (m.ends[0] + m.ends[1]);
  const Vec3 top = 0.5 * (m.ends[0] + summary.panelOffsetMm * s.model.nodes[m.nodes[0]].normal +
                          m.ends[1] + summary.panelOffsetMm * s.model.nodes[m.nodes[1]].normal);
  const double gap = (top - mid).dot(z) - 0.5 * step.beamSection.heightMm;
  ASSERT_GE(gap, ConnectionOptions{}.bearingMm - 1e-6);
  s.parts.instances[moved].placement.t += (gap + 20.0) * z;
  const std::string id = s.parts.instances[moved].name;
  ExportChecks checks;
  checkClashes(s.model, s.parts, step, {}, {}, checks);
  int withPanels = 0;
  for (const auto& c : checks.clashes) {
    EXPECT_TRUE(c.a == id || c.b == id) << c.a << " " << c.b;
    if (c.b[0] == 'P') {
      ++withPanels;
      // 20 mm at the axis, more at the corner of the top face where the panel folds down
      // (what the offset adds to half the section height and the bearing).
      EXPECT_GT(c.depthMm, 19.0);
      EXPECT_LT(c.depthMm, 21.0 + summary.panelOffsetMm - 0.5 * step.beamSection.heightMm -
                               ConnectionOptions{}.bearingMm);
    }
  }
  EXPECT_EQ(withPanels, 2);
}

}  // namespace
}  // namespace rotpatch::exporters

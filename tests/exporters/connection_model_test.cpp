// The connection model (issue 20, item 1) in the STEP assembly, measured with OpenCASCADE on the
// file read back: members stop at their hubs with end faces on the hub facets, the only volume a
// hub shares with a member is its spigot, panels sit a bearing above their members; and the
// sagitta of curved panel edges against straight members is reported.

#include "exporters/connection_model.h"

#include <gtest/gtest.h>

#include <BRepAlgoAPI_Common.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <algorithm>
#include <map>
#include <sstream>

#include "exporters/export_fabrication.h"
#include "exporters/part_solids.h"
#include "fabrication/fabrication_io.h"
#include "tests/exporters/export_fixture.h"
#include "tests/exporters/step_reader.h"
#include "tests/support/test_support.h"

namespace rotpatch::exporters {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The parts of an exported assembly.step as placed solids, by part id.
std::map<std::string, TopoDS_Shape> placedParts(const std::string& path) {
  const auto f = testing::readStep(path);
  EXPECT_TRUE(f.ok);
  std::map<std::string, TopoDS_Shape> products, out;
  for (const auto& p : f.products) products[p.name] = p.shape;
  for (const auto& leaf : f.leaves) {
    gp_Trsf tr;
    tr.SetValues(leaf.R(0, 0), leaf.R(0, 1), leaf.R(0, 2), leaf.t(0), leaf.R(1, 0), leaf.R(1, 1),
                 leaf.R(1, 2), leaf.t(1), leaf.R(2, 0), leaf.R(2, 1), leaf.R(2, 2), leaf.t(2));
    out[leaf.path.back()] = BRepBuilderAPI_Transform(products[leaf.product], tr, true).Shape();
  }
  return out;
}

double distance(const TopoDS_Shape& a, const TopoDS_Shape& b) {
  BRepExtrema_DistShapeShape d(a, b);
  EXPECT_TRUE(d.IsDone());
  return d.Value();
}

double commonVolume(const TopoDS_Shape& a, const TopoDS_Shape& b) {
  BRepAlgoAPI_Common c(a, b);
  EXPECT_TRUE(c.IsDone());
  GProp_GProps g;
  BRepGProp::VolumeProperties(c.Shape(), g);
  return g.Mass();
}

struct Exported {
  testing::TempDir dir;
  fabrication::FabricationModel model, connected;
  ExportReport report;
  std::map<std::string, TopoDS_Shape> parts;
};

std::unique_ptr<Exported> exportSpec(const testing::ModelSpec& spec) {
  auto e = std::make_unique<Exported>();
  e->model = testing::specModel(spec);
  ExportOptions o;
  o.dxf = false;
  o.view = false;
  o.stepColumns.columns = false;  // every part a leaf named by its id
  auto r = exportFabrication(e->model, e->dir.path().string(), o);
  EXPECT_TRUE(r) << r.status().message();
  if (r) e->report = r.value();
  e->connected = connectedModel(e->model, o.stepOptions.beamSection, o.connection);
  e->parts = placedParts((e->dir.path() / "assembly.step").string());
  return e;
}

TEST(ConnectionModel, MembersStopAtTheHubFacetsAndShareOnlyTheSpigot) {
  testing::ModelSpec spec;
  spec.panels = fabrication::PanelType::kBilinear;
  const auto e = exportSpec(spec);
  const auto& m = e->connected;
  EXPECT_EQ(e->report.checks.clashes.size(), 0u);
  int checked = 0;
  for (const auto& part : m.parts) {
    if (part.kind != fabrication::PartKind::kNode) continue;
    const auto& node = m.nodes[part.element];
    if (node.boundary || checked >= 3) continue;
    ++checked;
    SCOPED_TRACE(part.id);
    ASSERT_TRUE(e->parts.count(part.id));
    const TopoDS_Shape& hub = e->parts.at(part.id);
    const double h = node.hubRadiusMm;
    EXPECT_GE(h, 0.75 * StepOptions{}.beamSection.size() + 10.0);
    const TopoDS_Shape centre =
        BRepBuilderAPI_MakeVertex(gp_Pnt(node.position.x(), node.position.y(), node.position.z()));
    for (int mi : node.members) {
      const auto& mem = m.members[mi];
      std::string memberId;
      for (const auto& q : m.parts)
        if ((q.kind == fabrication::PartKind::kBeam || q.kind == fabrication::PartKind::kWeb) &&
            q.element == mi)
          memberId = q.id;
      SCOPED_TRACE(memberId);
      ASSERT_TRUE(e->parts.count(memberId));
      const TopoDS_Shape& beam = e->parts.at(memberId);
      // The member's nearest point to the node centre is on its end face, at the hub radius.
      EXPECT_NEAR(distance(centre, beam), h, 1e-3 * h);
      // Its end face lies on the hub's facet: each corner of that end touches the hub.
      const Vec3 x = (mem.nodes[0] == part.element ? 1.0 : -1.0) *
                     (mem.ends[1] - mem.ends[0]).normalized();
      TopTools_IndexedMapOfShape vertices;
      TopExp::MapShapes(beam, TopAbs_VERTEX, vertices);
      int onFacet = 0;
      for (int k = 1; k <= vertices.Extent(); ++k) {
        const gp_Pnt p = BRep_Tool::Pnt(TopoDS::Vertex(vertices(k)));
        const Vec3 q(p.X(), p.Y(), p.Z());
        if ((q - node.position).dot(x) > 1.5 * h) continue;
        ++onFacet;
        EXPECT_NEAR((q - node.position).dot(x), h, 1e-6 * h);
        EXPECT_LT(distance(vertices(k), hub), 1e-6 * h);
      }
      EXPECT_EQ(onFacet, 4);
      // The only volume they share is the spigot inside the member.
      StepPrototype p;
      p.kind = StepShapeKind::kNode;
      p.nodePosition = node.position;
      p.nodeNormal = node.normal;
      p.hubRadiusMm = h;
      p.spigotLengthMm = node.spigotLengthMm;
      for (int mj : node.members) {
        const auto& o = m.members[mj];
        p.nodeDirections.push_back(
            ((o.nodes[0] == part.element ? o.ends[1] : o.ends[0]) - node.position).normalized());
      }
      auto nh = nodeHub(p, StepOptions{});
      ASSERT_TRUE(nh) << nh.status().message();
      const double spigot = kPi * nh->spigotRadiusMm * nh->spigotRadiusMm * nh->spigotLengthMm;
      EXPECT_NEAR(commonVolume(hub, beam), spigot, 1e-3 * spigot);
    }
  }
  EXPECT_EQ(checked, 3);
}

TEST(ConnectionModel, PanelsSitABearingAboveTheirMembers) {
  testing::ModelSpec spec;
  spec.panels = fabrication::PanelType::kBilinear;
  const auto e = exportSpec(spec);
  const auto& m = e->connected;
  const double bearing = ConnectionOptions{}.bearingMm;
  int checked = 0;
  double lo = 1e300, hi = 0;
  for (const auto& part : m.parts) {
    if (part.kind != fabrication::PartKind::kPanel) continue;
    const auto& panel = m.panels[part.element];
    ASSERT_TRUE(e->parts.count(part.id));
    for (size_t k = 0; k < panel.vertices.size(); ++k) {
      const int a = panel.vertices[k], b = panel.vertices[(k + 1) % panel.vertices.size()];
      for (const auto& q : m.parts) {
        if (q.kind != fabrication::PartKind::kBeam) continue;
        const auto& mem = m.members[q.element];
        if (!((mem.nodes[0] == a && mem.nodes[1] == b) || (mem.nodes[0] == b && mem.nodes[1] == a)))
          continue;
        const double d = distance(e->parts.at(part.id), e->parts.at(q.id));
        lo = std::min(lo, d);
        hi = std::max(hi, d);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, m.count(fabrication::PartKind::kPanel));
  // One offset for the structure: where a panel folds most against its member's top face, the
  // gap is the bearing; elsewhere it is larger by at most what the offset adds to half the
  // section height and the bearing.
  const double extra =
      e->report.connection.panelOffsetMm - 0.5 * StepOptions{}.beamSection.heightMm - bearing;
  EXPECT_GE(extra, 0.0);
  EXPECT_NEAR(lo, bearing, 0.2) << "panels on their members, not in them";
  EXPECT_LT(hi, bearing + extra + 0.2);
}

// frame.obj is rewritten by the export from the same model: each member a line between its hub
// facets (node to node less both hub radii), each bilinear panel its offset corners.
TEST(ConnectionModel, FrameObjDrawsThePartsAsBuilt) {
  testing::ModelSpec spec;
  spec.panels = fabrication::PanelType::kBilinear;
  const auto e = exportSpec(spec);
  std::istringstream in(testing::readText((e->dir.path() / "frame.obj").string()));
  std::vector<Vec3> v;
  std::vector<double> lines;
  std::vector<std::vector<int>> faces;
  for (std::string line; std::getline(in, line);) {
    std::istringstream l(line);
    std::string tag;
    l >> tag;
    if (tag == "v") {
      Vec3 p;
      l >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (tag == "l") {
      int a = 0, b = 0;
      l >> a >> b;
      lines.push_back((v.at(b - 1) - v.at(a - 1)).norm());
    } else if (tag == "f") {
      faces.emplace_back();
      for (int k; l >> k;) faces.back().push_back(k - 1);
    }
  }
  const double h = e->report.connection.maxHubRadiusMm;
  ASSERT_GT(h, 0.0);
  std::vector<double> expected;
  for (const auto& m : e->model.members) expected.push_back(m.length - 2 * h);
  ASSERT_EQ(lines.size(), expected.size());
  std::sort(lines.begin(), lines.end());
  std::sort(expected.begin(), expected.end());
  for (size_t k = 0; k < lines.size(); ++k) EXPECT_NEAR(lines[k], expected[k], 1e-6);
  // Every panel corner of the file is a node lifted by the panel offset along its normal.
  ASSERT_EQ(faces.size(), static_cast<size_t>(e->model.count(fabrication::PartKind::kPanel)));
  const double t = e->report.connection.panelOffsetMm;
  for (const auto& f : faces)
    for (int k : f) {
      double best = 1e300;
      for (const auto& n : e->model.nodes)
        best = std::min(best, (n.position + t * n.normal - v.at(k)).norm());
      EXPECT_LT(best, 1e-6);
    }
}

TEST(ConnectionModel, CurvedPanelEdgesReportTheirSagittaAgainstStraightMembers) {
  testing::ModelSpec spec;
  spec.panels = fabrication::PanelType::kRotational;
  const auto e = exportSpec(spec);
  const auto& gaps = e->report.checks.edgeGaps;
  ASSERT_EQ(gaps.size(), 4u * e->model.count(fabrication::PartKind::kPanel));
  for (size_t k = 1; k < gaps.size(); ++k) EXPECT_LE(gaps[k].sagittaMm, gaps[k - 1].sagittaMm);
  // The arc edges (circles about the patch's axis): the sagitta r (1 - cos(a / 2)) of the arc of
  // radius r over the angle a between its ends, about 4 mm here (r about 4.5 m, a = 0.7 / 8).
  const auto patch = testing::specPatch(spec).patch;
  const Vec3 c = patch.axisPoint * 1000.0, d = patch.axisDir.normalized();
  static const double st[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  int arcs = 0;
  for (const auto& g : gaps) {
    const fabrication::Part* part = nullptr;
    for (const auto& q : e->connected.parts)
      if (q.id == g.panel) part = &q;
    ASSERT_NE(part, nullptr);
    const auto& s = e->connected.panels[part->element].surface;
    const Vec3 a = s.point(st[g.edge][0], st[g.edge][1]);
    const Vec3 b = s.point(st[(g.edge + 1) % 4][0], st[(g.edge + 1) % 4][1]);
    const Vec3 ra = (a - c) - (a - c).dot(d) * d, rb = (b - c) - (b - c).dot(d) * d;
    if (std::abs((a - b).dot(d)) > 1e-3 || std::abs(ra.norm() - rb.norm()) > 1e-3) continue;
    ++arcs;
    const double r = ra.norm(), angle = std::acos(std::clamp(ra.dot(rb) / (r * r), -1.0, 1.0));
    EXPECT_NEAR(angle, spec.angle / spec.nU, 1e-6);
    EXPECT_NEAR(g.sagittaMm, r * (1 - std::cos(0.5 * angle)), 0.01 * g.sagittaMm) << g.panel;
    EXPECT_FALSE(g.member.empty());
  }
  EXPECT_EQ(arcs, 2 * e->model.count(fabrication::PartKind::kPanel));
}

}  // namespace
}  // namespace rotpatch::exporters

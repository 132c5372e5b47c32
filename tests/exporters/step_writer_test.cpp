// STEP output read back with OpenCASCADE's XCAF reader: valid shapes, the surface types asked
// for on the exact geometry, solids of the right volume, one product per prototype plus the
// assembly, one named component per instance at its placement, colours, mm, same bytes twice.

#include "exporters/step_writer.h"

#include <gtest/gtest.h>

#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_BSplineSurface.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Vertex.hxx>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "examples/generators/sampling.h"
#include "geometry/model/rotational_patch.h"
#include "tests/exporters/step_occurrences.h"
#include "tests/exporters/step_reader.h"
#include "tests/support/test_support.h"

namespace rotpatch::exporters {
namespace {

using testing::TempDir;
constexpr double kPi = 3.14159265358979323846;

geometry::RotationalPatch testPatch() {
  geometry::RotationalPatch p;
  p.axisPoint = Vec3(100, -200, 50);
  p.axisDir = Vec3(0.2, 0.1, 1.0).normalized();
  MatX3 c(8, 3);
  for (int k = 0; k < 8; ++k) c.row(k) << 3000 + 300 * std::sin(0.7 * k), 40.0 * k, 500.0 * k;
  p.profile = geometry::CubicBSpline(c);
  p.angle0 = 0.1;
  p.angle1 = 1.3;
  return p;
}

StepPrototype rotationalPanel(const geometry::RotationalPatch& patch) {
  StepPrototype p;
  p.name = "P-1";
  p.colour = {0.9, 0.3, 0.1};
  p.kind = StepShapeKind::kPanel;
  auto& s = p.panel;
  s.type = fabrication::PanelSurfaceType::kRotational;
  s.axisPoint = patch.axisPoint;
  s.axisDir = patch.axisDir;
  s.profileControlPoints = patch.profile.controlPoints();
  s.angle0 = patch.angle0;
  s.angle1 = patch.angle1;
  s.cornerUV = {{0.2, 0.4}, {0.3, 0.4}, {0.3, 0.5}, {0.2, 0.5}};
  for (const Vec2& uv : s.cornerUV) s.corners.push_back(patch.point(uv.x(), uv.y()));
  p.panelFront = patch.normal(0.25, 0.45);
  return p;
}

StepPrototype bilinearPanel() {
  StepPrototype p;
  p.name = "P-2";
  p.colour = {0.2, 0.6, 0.9};
  p.panel.type = fabrication::PanelSurfaceType::kBilinear;
  p.panel.corners = {{0, 0, 0}, {1200, 0, 30}, {1150, 800, -20}, {-30, 820, 10}};
  p.panelFront = Vec3::UnitZ();
  return p;
}

StepPrototype beam(BeamSection::Shape shape) {
  StepPrototype p;
  p.name = "B-1";
  p.colour = {0.5, 0.5, 0.5};
  p.kind = StepShapeKind::kBeam;
  p.beamEnds = {Vec3(0, 0, 0), Vec3(1000, 200, 100)};
  const Vec3 x = (p.beamEnds[1] - p.beamEnds[0]).normalized();
  Vec3 z = Vec3::UnitZ() - Vec3::UnitZ().dot(x) * x;
  z.normalize();
  p.beamFrame.col(0) = x;
  p.beamFrame.col(1) = z.cross(x);
  p.beamFrame.col(2) = z;
  // End cuts 80 mm in from each node, tilted against the axis.
  p.beamCuts[0].point = p.beamEnds[0] + 80 * x;
  p.beamCuts[0].normal = (-x + 0.3 * p.beamFrame.col(1)).normalized();
  p.beamCuts[1].point = p.beamEnds[1] - 80 * x;
  p.beamCuts[1].normal = (x + 0.2 * z).normalized();
  (void)shape;
  return p;
}

double axialLength(const StepPrototype& b) {
  const Vec3 a = b.beamEnds[0];
  const Vec3 x = (b.beamEnds[1] - a).normalized();
  const auto s = [&](const fabrication::EndCut& c) {
    return (c.point - a).dot(c.normal) / x.dot(c.normal);
  };
  return s(b.beamCuts[1]) - s(b.beamCuts[0]);
}

std::vector<Vec3> vertices(const TopoDS_Shape& s) {
  TopTools_IndexedMapOfShape m;
  TopExp::MapShapes(s, TopAbs_VERTEX, m);
  std::vector<Vec3> out;
  for (int i = 1; i <= m.Extent(); ++i) {
    gp_Pnt p = BRep_Tool::Pnt(TopoDS::Vertex(m(i)));
    out.emplace_back(p.X(), p.Y(), p.Z());
  }
  return out;
}

double nearest(const std::vector<Vec3>& pts, const Vec3& q) {
  double d = std::numeric_limits<double>::infinity();
  for (const Vec3& p : pts) d = std::min(d, (p - q).norm());
  return d;
}

double volume(const TopoDS_Shape& s) {
  GProp_GProps g;
  BRepGProp::VolumeProperties(s, g);
  return g.Mass();
}

testing::StepFile writeAndRead(const TempDir& dir, const std::string& name, const StepPrototype& p,
                               const StepOptions& o = {}) {
  Status st = writePrototypeStep(dir.file(name), p, o);
  EXPECT_TRUE(st) << st.message();
  testing::StepFile f = testing::readStep(dir.file(name));
  EXPECT_TRUE(f.ok) << name;
  return f;
}

TEST(StepWriter, RotationalPanelIsATrimmedSurfaceOfRevolution) {
  TempDir dir;
  const geometry::RotationalPatch patch = testPatch();
  const StepPrototype p = rotationalPanel(patch);
  auto f = writeAndRead(dir, "P-1.step", p);
  ASSERT_EQ(f.products.size(), 1u);
  EXPECT_EQ(f.products[0].name, "P-1");
  EXPECT_TRUE(testing::validShape(f.products[0].shape));
  const auto types = testing::surfaceTypes(f.products[0].shape);
  ASSERT_EQ(types.size(), 1u);
  EXPECT_EQ(types[0], "Geom_SurfaceOfRevolution");
  const double size = (p.panel.corners[2] - p.panel.corners[0]).norm();
  const double tol = 1e-6 * size;
  const auto v = vertices(f.products[0].shape);
  EXPECT_EQ(v.size(), 4u);
  for (const Vec3& c : p.panel.corners) EXPECT_LT(nearest(v, c), tol);
  // Every point of the face is the exact patch point at the same (angle, profile parameter).
  TopExp_Explorer ex(f.products[0].shape, TopAbs_FACE);
  const TopoDS_Face face = TopoDS::Face(ex.Current());
  Handle(Geom_Surface) s = BRep_Tool::Surface(face);
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  EXPECT_NEAR(v0, 0.4, 1e-9);
  EXPECT_NEAR(v1, 0.5, 1e-9);
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j) {
      const double U = u0 + (u1 - u0) * i / 4, V = v0 + (v1 - v0) * j / 4;
      gp_Pnt q = s->Value(U, V);
      const double u = (U - patch.angle0) / (patch.angle1 - patch.angle0);
      EXPECT_LT((Vec3(q.X(), q.Y(), q.Z()) - patch.point(u, V)).norm(), tol) << i << "," << j;
    }
  ASSERT_TRUE(f.products[0].hasColour);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.products[0].colour[k], p.colour[k], 1e-3);
}

TEST(StepWriter, BilinearPanelIsADegreeOneBSpline) {
  TempDir dir;
  const StepPrototype p = bilinearPanel();
  auto f = writeAndRead(dir, "P-2.step", p);
  ASSERT_EQ(f.products.size(), 1u);
  EXPECT_TRUE(testing::validShape(f.products[0].shape));
  TopExp_Explorer ex(f.products[0].shape, TopAbs_FACE);
  ASSERT_TRUE(ex.More());
  Handle(Geom_BSplineSurface) b =
      Handle(Geom_BSplineSurface)::DownCast(BRep_Tool::Surface(TopoDS::Face(ex.Current())));
  ASSERT_FALSE(b.IsNull());
  EXPECT_EQ(b->UDegree(), 1);
  EXPECT_EQ(b->VDegree(), 1);
  const auto v = vertices(f.products[0].shape);
  for (const Vec3& c : p.panel.corners) EXPECT_LT(nearest(v, c), 1e-6 * 1500);
  // The middle of the hyperbolic paraboloid.
  gp_Pnt mid = b->Value(0.5, 0.5);
  Vec3 expected = Vec3::Zero();
  for (const Vec3& c : p.panel.corners) expected += 0.25 * c;
  EXPECT_LT((Vec3(mid.X(), mid.Y(), mid.Z()) - expected).norm(), 1e-6 * 1500);
}

TEST(StepWriter, GridPanelPassesThroughItsGrid) {
  TempDir dir;
  StepPrototype p;
  p.name = "P-3";
  p.panel.type = fabrication::PanelSurfaceType::kGrid;
  p.panel.gridSize = 5;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) {
      const double x = 250.0 * i, y = 200.0 * j;
      p.panel.grid.emplace_back(x, y, 40 * std::sin(x / 500) * std::cos(y / 400));
    }
  p.panel.corners = {p.panel.grid[0], p.panel.grid[4], p.panel.grid[24], p.panel.grid[20]};
  auto f = writeAndRead(dir, "P-3.step", p);
  ASSERT_EQ(f.products.size(), 1u);
  EXPECT_TRUE(testing::validShape(f.products[0].shape));
  EXPECT_EQ(testing::surfaceTypes(f.products[0].shape),
            std::vector<std::string>{"Geom_BSplineSurface"});
  TopExp_Explorer ex(f.products[0].shape, TopAbs_FACE);
  Handle(Geom_Surface) s = BRep_Tool::Surface(TopoDS::Face(ex.Current()));
  for (const Vec3& q : p.panel.grid) {
    GeomAPI_ProjectPointOnSurf proj(gp_Pnt(q.x(), q.y(), q.z()), s);
    ASSERT_GT(proj.NbPoints(), 0);
    EXPECT_LT(proj.LowerDistance(), 1e-6 * 1300);
  }
}

TEST(StepWriter, ThicknessMakesASolid) {
  TempDir dir;
  StepPrototype p = bilinearPanel();
  p.panel.corners = {{0, 0, 0}, {1200, 0, 0}, {1200, 800, 0}, {0, 800, 0}};
  StepOptions o;
  o.panelThicknessMm = 8;
  auto f = writeAndRead(dir, "thick.step", p, o);
  ASSERT_EQ(f.products.size(), 1u);
  EXPECT_TRUE(testing::validShape(f.products[0].shape));
  EXPECT_NEAR(volume(f.products[0].shape), 1200.0 * 800.0 * 8.0, 1e-6 * 1200.0 * 800.0 * 8.0);
  // Thickened toward the back: nothing above the front plane.
  for (const Vec3& v : vertices(f.products[0].shape)) EXPECT_LE(v.z(), 1e-6);
  // A curved rotational panel thickens too.
  StepPrototype r = rotationalPanel(testPatch());
  auto g = writeAndRead(dir, "thick_rot.step", r, o);
  ASSERT_EQ(g.products.size(), 1u);
  EXPECT_TRUE(testing::validShape(g.products[0].shape));
  EXPECT_GT(volume(g.products[0].shape), 0.0);
}

TEST(StepWriter, BeamsAreCutSolidsOfTheirSection) {
  TempDir dir;
  for (auto shape : {BeamSection::Shape::kRectangular, BeamSection::Shape::kCircular}) {
    SCOPED_TRACE(shape == BeamSection::Shape::kCircular ? "circular" : "rectangular");
    StepPrototype b = beam(shape);
    StepOptions o;
    o.beamSection.shape = shape;
    auto f = writeAndRead(dir, "beam.step", b, o);
    ASSERT_EQ(f.products.size(), 1u);
    EXPECT_TRUE(testing::validShape(f.products[0].shape));
    const double area = shape == BeamSection::Shape::kCircular
                            ? kPi * 0.25 * o.beamSection.diameterMm * o.beamSection.diameterMm
                            : o.beamSection.widthMm * o.beamSection.heightMm;
    // A prism cut by two planes has the volume of its section times the axis between them.
    const double expected = area * axialLength(b);
    EXPECT_NEAR(volume(f.products[0].shape), expected, 1e-6 * expected);
  }
}

TEST(StepWriter, NodesAreHubsWithStubs) {
  TempDir dir;
  StepPrototype n;
  n.name = "N-1";
  n.kind = StepShapeKind::kNode;
  n.nodePosition = Vec3(10, 20, 30);
  n.nodeNormal = Vec3(0.1, 0, 1).normalized();
  for (int k = 0; k < 4; ++k)
    n.nodeDirections.push_back(
        Vec3(std::cos(k * kPi / 2), std::sin(k * kPi / 2), -0.1).normalized());
  StepOptions o;
  auto f = writeAndRead(dir, "N-1.step", n, o);
  ASSERT_EQ(f.products.size(), 1u);
  EXPECT_TRUE(testing::validShape(f.products[0].shape));
  const double R = 0.75 * o.beamSection.size() + 10.0;
  // At least the round stubs (diameter half the section's width, R / 2 long) and the hub's
  // inscribed ball.
  const double stubs = 4 * kPi * std::pow(0.25 * o.beamSection.widthMm, 2) * 0.5 * R;
  EXPECT_GT(volume(f.products[0].shape), stubs + 4.0 / 3.0 * kPi * R * R * R);
  // The stubs stand on facets R from the node and reach R / 2 beyond.
  const auto v = vertices(f.products[0].shape);
  std::vector<double> reach;
  for (const Vec3& d : n.nodeDirections) {
    double r = 0;
    for (const Vec3& p : v) r = std::max(r, (p - n.nodePosition).dot(d));
    reach.push_back(r);
  }
  for (double r : reach) EXPECT_NEAR(r, 1.5 * R, 1e-6 * R);
}

TEST(StepWriter, NodesOfManyShapesAreValidSolids) {
  // Random member stars (interior and one-sided, as at a boundary), both sections.
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  TempDir dir;
  int tested = 0;
  for (int trial = 0; trial < 12; ++trial) {
    StepPrototype node;
    node.name = "N-" + std::to_string(trial);
    node.kind = StepShapeKind::kNode;
    node.nodePosition = Vec3(N(rng), N(rng), N(rng)) * 100;
    node.nodeNormal = Vec3(N(rng), N(rng), N(rng)).normalized();
    const int members = 2 + trial % 7;
    while (static_cast<int>(node.nodeDirections.size()) < members) {
      Vec3 d(N(rng), N(rng), N(rng));
      d.normalize();
      if (trial % 3 == 0 && d.dot(node.nodeNormal) > 0) d = -d;  // all on one side
      bool apart = true;
      for (const Vec3& q : node.nodeDirections) apart = apart && q.dot(d) < std::cos(0.45);
      if (apart) node.nodeDirections.push_back(d);
    }
    StepOptions o;
    if (trial % 2) o.beamSection = parseBeamSection("circle:80").value();
    SCOPED_TRACE(node.name + (trial % 2 ? " circular" : " rectangular"));
    auto f = writeAndRead(dir, node.name + ".step", node, o);
    ASSERT_EQ(f.products.size(), 1u);
    EXPECT_TRUE(testing::validShape(f.products[0].shape));
    int solids = 0;
    for (TopExp_Explorer ex(f.products[0].shape, TopAbs_SOLID); ex.More(); ex.Next()) ++solids;
    EXPECT_EQ(solids, 1);
    EXPECT_GT(volume(f.products[0].shape), 0.0);
    ++tested;
  }
  EXPECT_EQ(tested, 12);
}

TEST(StepWriter, AssemblyPlacesOnePrototypePerClass) {
  TempDir dir;
  std::vector<StepPrototype> protos = {rotationalPanel(testPatch()), bilinearPanel(),
                                       beam(BeamSection::Shape::kRectangular)};
  std::vector<StepInstance> instances;
  for (int k = 0; k < 9; ++k) {
    StepInstance in;
    in.prototype = k % 3;
    in.name = protos[k % 3].name + "-" + std::to_string(k / 3 + 1);
    const auto m = examples::randomRigidMotion(100 + k, 20000.0);
    in.placement.R = m.R;
    in.placement.t = m.t;
    instances.push_back(in);
  }
  const std::string path = dir.file("assembly.step");
  Status st = writeAssemblyStep(path, "structure", protos, instances);
  ASSERT_TRUE(st) << st.message();
  auto f = testing::readStep(path);
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.freeShapes, 1);
  ASSERT_EQ(f.products.size(), protos.size() + 1);
  int assemblies = 0;
  for (const auto& p : f.products) {
    SCOPED_TRACE(p.name);
    if (p.isAssembly) {
      ++assemblies;
      EXPECT_EQ(p.name, "structure");
      continue;
    }
    EXPECT_TRUE(testing::validShape(p.shape));
    auto it = std::find_if(protos.begin(), protos.end(),
                           [&](const StepPrototype& q) { return q.name == p.name; });
    ASSERT_NE(it, protos.end());
    ASSERT_TRUE(p.hasColour);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.colour[k], it->colour[k], 1e-3);
  }
  EXPECT_EQ(assemblies, 1);
  ASSERT_EQ(f.components.size(), instances.size());
  for (size_t k = 0; k < instances.size(); ++k) {
    SCOPED_TRACE(instances[k].name);
    EXPECT_EQ(f.components[k].name, instances[k].name);
    EXPECT_EQ(f.components[k].product, protos[instances[k].prototype].name);
    EXPECT_LT((f.components[k].R - instances[k].placement.R).norm(), 1e-9);
    EXPECT_LT((f.components[k].t - instances[k].placement.t).norm(), 1e-9 * 20000.0);
  }
  const std::string text = testing::readText(path);
  EXPECT_NE(text.find("AUTOMOTIVE_DESIGN"), std::string::npos) << "AP214 by default";
  EXPECT_NE(text.find(".MILLI."), std::string::npos) << "millimetres";
  // AP242 reads back the same way.
  StepOptions o242;
  o242.schema = StepSchema::kAP242;
  ASSERT_TRUE(writeAssemblyStep(dir.file("a242.step"), "structure", protos, instances, o242));
  EXPECT_NE(testing::readText(dir.file("a242.step")).find("AP242"), std::string::npos);
  auto g = testing::readStep(dir.file("a242.step"));
  ASSERT_TRUE(g.ok);
  EXPECT_EQ(g.products.size(), protos.size() + 1);
  ASSERT_EQ(g.components.size(), instances.size());
  for (size_t k = 0; k < instances.size(); ++k) {
    EXPECT_EQ(g.components[k].name, instances[k].name);
    EXPECT_LT((g.components[k].t - instances[k].placement.t).norm(), 1e-9 * 20000.0);
  }
}

/// A column of two components instanced three times, and one part directly in the structure.
StepAssemblyTree columnTree(int& parts) {
  StepAssemblyTree tree;
  StepSubAssembly sub;
  sub.name = "patch 0 column";
  for (int c = 0; c < 2; ++c) {
    StepInstance in;
    in.prototype = c == 0 ? 0 : 2;
    in.name = (c == 0 ? "P-1" : "B-1") + std::string(" row ") + std::to_string(c);
    const auto m = examples::randomRigidMotion(200 + c, 5000.0);
    in.placement.R = m.R;
    in.placement.t = m.t;
    sub.components.push_back(in);
  }
  tree.subAssemblies.push_back(sub);
  for (int k = 0; k < 3; ++k) {
    StepSubAssemblyInstance in;
    in.subAssembly = 0;
    in.name = "patch 0 position " + std::to_string(k);
    const auto m = examples::randomRigidMotion(300 + k, 20000.0);
    in.placement.R = m.R;
    in.placement.t = m.t;
    in.partIds = {"P-1-" + std::to_string(k + 1), "B-1-" + std::to_string(k + 1)};
    tree.subAssemblyInstances.push_back(in);
  }
  StepInstance flat;
  flat.prototype = 1;
  flat.name = "P-2-1";
  const auto m = examples::randomRigidMotion(400, 20000.0);
  flat.placement.R = m.R;
  flat.placement.t = m.t;
  tree.instances.push_back(flat);
  parts = 7;
  return tree;
}

TEST(StepWriter, NestedPartsAreNamedBySpecifiedHigherUsageOccurrences) {
  TempDir dir;
  const std::vector<StepPrototype> protos = {rotationalPanel(testPatch()), bilinearPanel(),
                                             beam(BeamSection::Shape::kRectangular)};
  int parts = 0;
  const StepAssemblyTree tree = columnTree(parts);
  ASSERT_EQ(tree.partCount(), static_cast<size_t>(parts));
  // What each part id must be: its prototype and composed placement.
  std::map<std::string, std::pair<std::string, fabrication::Placement>> expected;
  for (const auto& in : tree.subAssemblyInstances)
    for (size_t c = 0; c < in.partIds.size(); ++c) {
      const auto& comp = tree.subAssemblies[0].components[c];
      fabrication::Placement p;
      p.R = in.placement.R * comp.placement.R;
      p.t = in.placement.R * comp.placement.t + in.placement.t;
      expected[in.partIds[c]] = {protos[comp.prototype].name, p};
    }
  expected["P-2-1"] = {protos[1].name, tree.instances[0].placement};
  for (StepSchema schema : {StepSchema::kAP214, StepSchema::kAP242}) {
    SCOPED_TRACE(schema == StepSchema::kAP214 ? "AP214" : "AP242");
    StepOptions o;
    o.schema = schema;
    const std::string path = dir.file("nested.step");
    Status st = writeAssemblyStep(path, "structure", protos, tree, o);
    ASSERT_TRUE(st) << st.message();
    EXPECT_NE(
        testing::readText(path).find(schema == StepSchema::kAP214 ? "AUTOMOTIVE_DESIGN" : "AP242"),
        std::string::npos);
    auto f = testing::readStep(path);
    ASSERT_TRUE(f.ok);
    EXPECT_EQ(f.freeShapes, 1);
    int assemblies = 0;
    for (const auto& p : f.products) {
      assemblies += p.isAssembly;
      if (!p.isAssembly) {
        EXPECT_TRUE(testing::validShape(p.shape)) << p.name;
        EXPECT_TRUE(p.hasColour) << p.name;
      }
    }
    EXPECT_EQ(assemblies, 2) << "the structure and its column";
    EXPECT_EQ(f.products.size(), protos.size() + 2);
    const auto occ = testing::readStepOccurrences(path);
    ASSERT_TRUE(occ.ok);
    EXPECT_EQ(occ.shuo.size(), 6u);
    ASSERT_EQ(f.leaves.size(), static_cast<size_t>(parts));
    std::set<std::string> seen;
    for (const auto& leaf : f.leaves) {
      std::string id = leaf.path[0];
      if (leaf.path.size() == 2) {
        auto it = occ.nestedNames.find({leaf.path[0], leaf.path[1]});
        ASSERT_NE(it, occ.nestedNames.end()) << leaf.path[0] << " / " << leaf.path[1];
        id = it->second;
      }
      SCOPED_TRACE(id);
      ASSERT_TRUE(expected.count(id));
      EXPECT_TRUE(seen.insert(id).second);
      EXPECT_EQ(leaf.product, expected[id].first);
      EXPECT_LT((leaf.R - expected[id].second.R).norm(), 1e-9);
      EXPECT_LT((leaf.t - expected[id].second.t).norm(), 1e-9 * 40000.0);
    }
    EXPECT_EQ(seen.size(), expected.size());
    // OpenCASCADE's SHUO mode reads the file the same way (it takes SHUOs for styles only).
    auto g = testing::readStep(path, true);
    ASSERT_TRUE(g.ok);
    EXPECT_EQ(g.leaves.size(), f.leaves.size());
  }
}

TEST(StepWriter, BadTreesAreRejectedAndLeaveNoFile) {
  TempDir dir;
  const std::vector<StepPrototype> protos = {rotationalPanel(testPatch()), bilinearPanel(),
                                             beam(BeamSection::Shape::kRectangular)};
  int parts = 0;
  StepAssemblyTree tree = columnTree(parts);
  tree.subAssemblyInstances[1].partIds.pop_back();
  Status st = writeAssemblyStep(dir.file("a.step"), "s", protos, tree);
  EXPECT_EQ(st.code(), ErrorCode::kInvalidInput);
  EXPECT_NE(st.message().find("patch 0 position 1"), std::string::npos) << st.message();
  tree = columnTree(parts);
  tree.subAssemblyInstances[2].subAssembly = 1;
  EXPECT_EQ(writeAssemblyStep(dir.file("a.step"), "s", protos, tree).code(),
            ErrorCode::kInvalidInput);
  tree = columnTree(parts);
  tree.subAssemblies[0].components[0].prototype = 5;
  EXPECT_EQ(writeAssemblyStep(dir.file("a.step"), "s", protos, tree).code(),
            ErrorCode::kInvalidInput);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(StepWriter, SameInputSameBytesAndAp242) {
  TempDir dir;
  const StepPrototype p = rotationalPanel(testPatch());
  ASSERT_TRUE(writePrototypeStep(dir.file("a.step"), p));
  ASSERT_TRUE(writePrototypeStep(dir.file("b.step"), p));
  const std::string a = testing::readText(dir.file("a.step"));
  EXPECT_EQ(a, testing::readText(dir.file("b.step")));
  StepOptions o;
  o.schema = StepSchema::kAP242;
  ASSERT_TRUE(writePrototypeStep(dir.file("c.step"), p, o));
  const std::string c = testing::readText(dir.file("c.step"));
  EXPECT_NE(c.find("AP242"), std::string::npos);
  EXPECT_TRUE(testing::readStep(dir.file("c.step")).ok);
  // Back to the default schema on the next call.
  ASSERT_TRUE(writePrototypeStep(dir.file("d.step"), p));
  EXPECT_EQ(testing::readText(dir.file("d.step")), a);
}

TEST(StepWriter, FailuresNameTheShapeAndLeaveNoFile) {
  TempDir dir;
  StepPrototype b = beam(BeamSection::Shape::kRectangular);
  b.beamEnds[1] = b.beamEnds[0];
  Status st = writePrototypeStep(dir.file("bad.step"), b);
  // A member of zero length is a part that cannot be built (part_solids.cpp), not a broken
  // invariant: the exports list it and go on.
  EXPECT_EQ(st.code(), ErrorCode::kInvalidInput);
  EXPECT_NE(st.message().find("B-1"), std::string::npos) << st.message();
  EXPECT_TRUE(dir.entries().empty());
  StepInstance mirror;
  mirror.prototype = 0;
  mirror.name = "P-2-1";
  mirror.placement.R = Vec3(1, 1, -1).asDiagonal();
  st = writeAssemblyStep(dir.file("asm.step"), "s", {bilinearPanel()}, {mirror});
  EXPECT_EQ(st.code(), ErrorCode::kInvalidInput);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(StepWriter, BeamSectionOption) {
  auto r = parseBeamSection("rect:80x160");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->widthMm, 80);
  EXPECT_EQ(r->heightMm, 160);
  auto c = parseBeamSection("circle:114.3");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->shape, BeamSection::Shape::kCircular);
  EXPECT_DOUBLE_EQ(c->diameterMm, 114.3);
  EXPECT_TRUE(parseBeamSection("rect:50"));
  for (const char* bad : {"rect:", "rect:0x10", "circle:-3", "hexagon:4", "rect:10xx"})
    EXPECT_EQ(parseBeamSection(bad).status().code(), ErrorCode::kInvalidInput) << bad;
}

}  // namespace
}  // namespace rotpatch::exporters

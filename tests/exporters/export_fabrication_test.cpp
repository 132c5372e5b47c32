// `rotpatch export` end to end (issue 6, item 6): a fabrication model of an exact rotational
// patch with a transition column and a double-layer frame, written to FABDIR and exported; every
// file read back by an independent reader (ezdxf for DXF, OpenCASCADE for STEP, tinygltf for the
// view, nlohmann::json for the schedules and parts.json).

#include "exporters/export_fabrication.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <filesystem>
#include <map>
#include <set>

#include <Geom_OffsetSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>

#include "fabrication/fabrication_io.h"
#include "tests/exporters/export_fixture.h"
#include "tests/exporters/exporters_test_support.h"
#include "tests/exporters/step_occurrences.h"
#include "tests/exporters/step_reader.h"

namespace rotpatch::exporters {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::TempDir;

json readJson(const std::string& path) {
  std::ifstream in(path);
  json j;
  in >> j;
  return j;
}

std::vector<Vec3> jsonPoints(const json& a) {
  std::vector<Vec3> p;
  for (const auto& q : a)
    p.emplace_back(q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
  return p;
}

/// One exported FABDIR, shared by the tests of a suite (exporting takes a few seconds).
struct Exported {
  std::unique_ptr<TempDir> dir;
  fabrication::FabricationModel model;
  ExportReport report;
  ExportOptions options;
  std::string fab() const { return dir->path().string(); }
  std::string file(const std::string& rel) const { return (dir->path() / rel).string(); }
};

Exported exportSpec(const testing::ModelSpec& spec, const ExportOptions& options = {}) {
  Exported e;
  e.dir = std::make_unique<TempDir>();
  e.model = testing::specModel(spec);
  e.options = options;
  Status st = fabrication::writeFabrication(e.fab(), e.model);
  EXPECT_TRUE(st) << st.message();
  auto r = exportFabricationDirectory(e.fab(), options);
  EXPECT_TRUE(r) << r.status().message();
  if (r) e.report = r.value();
  return e;
}

testing::ModelSpec frameSpec() {
  testing::ModelSpec s;
  s.transitionColumn = true;
  s.frame = fabrication::FrameType::kSquare;
  return s;
}

const Exported& framed() {
  static Exported e = exportSpec(frameSpec());
  return e;
}

TEST(ExportFabrication, WritesEveryOutput) {
  const Exported& e = framed();
  const auto& m = e.model;
  for (const auto& c : m.classes) EXPECT_TRUE(fs::exists(e.file("step/" + c.id + ".step"))) << c.id;
  const int sheets = e.report.totals.sheets;
  ASSERT_GT(sheets, 0);
  for (int i = 1; i <= sheets; ++i)
    EXPECT_TRUE(fs::exists(e.file("sheets/panels_" + std::to_string(i) + ".dxf")));
  EXPECT_FALSE(fs::exists(e.file("sheets/panels_" + std::to_string(sheets + 1) + ".dxf")));
  for (const char* f : {"assembly.step", "sheets/beams.dxf", "sheets/nodes.dxf", "assembly.glb",
                        "schedule.csv", "schedule.json", "schedule.md", "parts.json"})
    EXPECT_TRUE(fs::exists(e.file(f))) << f;
  for (const auto& entry : fs::directory_iterator(e.fab()))
    EXPECT_NE(entry.path().filename().string().rfind(".export", 0), 0u) << "staging left behind";
  EXPECT_EQ(e.report.stepInstances, static_cast<int>(m.parts.size()));
}

TEST(ExportFabrication, PanelSheetsReadCleanlyAndHoldEveryPanelOnce) {
  const Exported& e = framed();
  const json parts = readJson(e.file("parts.json"));
  const json schedule = readJson(e.file("schedule.json"));
  std::map<std::string, int> scheduleCount;
  for (const auto& c : schedule["classes"]) scheduleCount[c["id"]] = c["count"];
  std::set<std::string> panelIds;
  for (const auto& p : parts["parts"])
    if (p["kind"] == "panel") panelIds.insert(p["id"].get<std::string>());
  const auto& nest = e.options.sheets.nesting;
  const double tol = 1e-3;
  std::map<std::string, int> labelled;
  std::set<std::string> engraved;
  const int n = e.report.totals.sheets;
  for (int i = 1; i <= n; ++i) {
    const std::string name = "sheets/panels_" + std::to_string(i) + ".dxf";
    SCOPED_TRACE(name);
    const json j = testing::readDxfWithEzdxf(e.file(name));
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["acadver"], "AC1015");
    EXPECT_EQ(j["insunits"], 4) << "millimetres";
    EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
    EXPECT_TRUE(j["fixes"].empty()) << j["fixes"].dump();
    EXPECT_TRUE(j["warnings"].empty()) << j["warnings"].dump();
    std::vector<std::vector<Vec2>> cuts;
    int sheetOutlines = 0;
    for (const auto& pl : j["polylines"]) {
      auto pts = testing::pointsOf(pl);
      if (pl["layer"] == "SHEET") {
        ++sheetOutlines;
        Eigen::AlignedBox2d b;
        for (const Vec2& q : pts) b.extend(q);
        EXPECT_NEAR(b.sizes().x(), nest.sheetWidth, tol);
        EXPECT_NEAR(b.sizes().y(), nest.sheetHeight, tol);
        continue;
      }
      ASSERT_EQ(pl["layer"], "CUT");
      EXPECT_TRUE(pl["closed"].get<bool>()) << "every CUT polyline is closed";
      for (const Vec2& q : pts) {
        EXPECT_GE(q.x(), -tol);
        EXPECT_GE(q.y(), -tol);
        EXPECT_LE(q.x(), nest.sheetWidth + tol);
        EXPECT_LE(q.y(), nest.sheetHeight + tol);
      }
      cuts.push_back(pts);
    }
    EXPECT_EQ(sheetOutlines, 1);
    EXPECT_EQ(testing::expectSeparated(cuts, nest.spacing - tol, name), 0)
        << "no two parts overlap";
    bool sheetText = false;
    for (const auto& t : j["texts"]) {
      const std::string text = t["text"];
      const Vec2 at(t["position"][0].get<double>(), t["position"][1].get<double>());
      if (t["layer"] == "SHEET") {
        sheetText =
            text == "sheet " + std::to_string(i) + "/" + std::to_string(n) + ", aluminium, 3.0 mm";
        continue;
      }
      int inside = 0;
      for (const auto& c : cuts) inside += testing::pointInPolygon(at, c);
      EXPECT_EQ(inside, 1) << text << " lies inside exactly one part";
      if (t["layer"] == "ENGRAVE") {
        EXPECT_TRUE(panelIds.count(text)) << text << " is a panel of parts.json";
        EXPECT_TRUE(engraved.insert(text).second) << text << " engraved twice";
      } else {
        ASSERT_EQ(t["layer"], "LABEL");
        const size_t x = text.find(" x");
        ASSERT_NE(x, std::string::npos) << text;
        const std::string cls = text.substr(0, x);
        EXPECT_EQ(std::stoi(text.substr(x + 2)), scheduleCount[cls]) << text;
        labelled[cls]++;
      }
    }
    EXPECT_TRUE(sheetText) << "sheet i/n, material, thickness";
  }
  EXPECT_EQ(engraved, panelIds) << "every panel nested once (none larger than the sheet here)";
  for (const auto& c : schedule["classes"]) {
    if (c["kind"] != "panel") continue;
    EXPECT_EQ(labelled[c["id"]], c["count"].get<int>()) << c["id"];
  }
}

TEST(ExportFabrication, BeamAndNodeSheetsListEveryClass) {
  const Exported& e = framed();
  for (const char* file : {"sheets/beams.dxf", "sheets/nodes.dxf"}) {
    SCOPED_TRACE(file);
    const json j = testing::readDxfWithEzdxf(e.file(file));
    ASSERT_FALSE(j.is_null());
    EXPECT_EQ(j["insunits"], 4);
    EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
    EXPECT_TRUE(j["fixes"].empty()) << j["fixes"].dump();
    std::map<std::string, std::vector<std::string>> rows;  // class id -> the texts right of it
    std::map<double, std::vector<std::pair<double, std::string>>> byLine;
    for (const auto& t : j["texts"])
      if (t["layer"] == "LABEL") byLine[t["position"][1]].push_back({t["position"][0], t["text"]});
    for (auto& [y, cells] : byLine) {
      std::sort(cells.begin(), cells.end());
      std::vector<std::string> texts;
      for (const auto& c : cells) texts.push_back(c.second);
      rows[texts[0]] = texts;
    }
    const bool beams = std::string(file).find("beams") != std::string::npos;
    for (const auto& c : e.model.classes) {
      const bool member =
          c.kind == fabrication::PartKind::kBeam || c.kind == fabrication::PartKind::kWeb;
      if (member != beams || (!beams && c.kind != fabrication::PartKind::kNode)) continue;
      ASSERT_TRUE(rows.count(c.id)) << c.id << " missing";
      const auto& row = rows[c.id];
      const std::string count = std::to_string(c.count());
      if (beams) {
        ASSERT_GE(row.size(), 7u);
        EXPECT_EQ(row[2], count);
        EXPECT_NEAR(std::stod(row[3]), c.dimensions.length, 0.05) << c.id << " length";
        // The connection model: members stop at the hub facets, cut square (end angles 0), the
        // cut length node to node less both hub radii (one radius for the structure).
        const double h = e.report.connection.maxHubRadiusMm;
        EXPECT_EQ(e.report.connection.minHubRadiusMm, h);
        EXPECT_GT(h, 0.0);
        EXPECT_NEAR(std::stod(row[4]), c.dimensions.length - 2 * h, 0.05) << c.id << " cut";
        EXPECT_EQ(std::stod(row[5]), 0.0);
        EXPECT_EQ(std::stod(row[6]), 0.0);
      } else {
        ASSERT_GE(row.size(), 4u);
        EXPECT_EQ(row[1], count);
        std::istringstream angles(row[3]);
        for (double a : c.dimensions.memberAngles) {
          double x = 0;
          angles >> x;
          EXPECT_NEAR(x, a * 180 / M_PI, 0.05) << c.id;
        }
      }
    }
  }
}

TEST(ExportFabrication, ClassStepFilesAreExactPrototypes) {
  const Exported& e = framed();
  const auto& m = e.model;
  int revolutions = 0, grids = 0;
  for (const auto& c : m.classes) {
    SCOPED_TRACE(c.id);
    auto f = testing::readStep(e.file("step/" + c.id + ".step"));
    ASSERT_TRUE(f.ok);
    ASSERT_EQ(f.products.size(), 1u);
    EXPECT_EQ(f.products[0].name, c.id);
    EXPECT_TRUE(testing::validShape(f.products[0].shape));
    const auto types = testing::surfaceTypes(f.products[0].shape);
    if (c.kind == fabrication::PartKind::kPanel) {
      const auto& panel = m.panels[m.parts[c.prototypePart].element];
      ASSERT_EQ(types.size(), 1u);
      // Curved panels are the exact offset of their surface by the connection model's panel
      // offset (on their supports, off the node-centre surface).
      TopExp_Explorer face(f.products[0].shape, TopAbs_FACE);
      ASSERT_TRUE(face.More());
      Handle(Geom_Surface) g = BRep_Tool::Surface(TopoDS::Face(face.Current()));
      while (!g.IsNull() && g->IsKind(STANDARD_TYPE(Geom_RectangularTrimmedSurface)))
        g = Handle(Geom_RectangularTrimmedSurface)::DownCast(g)->BasisSurface();
      auto offset = Handle(Geom_OffsetSurface)::DownCast(g);
      ASSERT_FALSE(offset.IsNull()) << types[0];
      EXPECT_NEAR(std::abs(offset->Offset()), e.report.connection.panelOffsetMm, 1e-9);
      const std::string basis = offset->BasisSurface()->DynamicType()->Name();
      if (panel.surface.type == fabrication::PanelSurfaceType::kRotational) {
        EXPECT_EQ(basis, "Geom_SurfaceOfRevolution");
        ++revolutions;
      } else {
        EXPECT_EQ(basis, "Geom_BSplineSurface");
        grids += panel.surface.type == fabrication::PanelSurfaceType::kGrid;
      }
    } else {
      int solids = 0;
      for (TopExp_Explorer ex(f.products[0].shape, TopAbs_SOLID); ex.More(); ex.Next()) ++solids;
      EXPECT_EQ(solids, 1);
    }
  }
  EXPECT_GT(revolutions, 0) << "fixed faces are pieces of the surface of revolution";
  EXPECT_GT(grids, 0) << "transition faces are smoothed grids";
}

/// Checks assembly.step against parts.json: one product per prototype plus the structure and its
/// patch columns; expanded, one leaf per part, identified by its part id (the component's name
/// directly in the structure, the SHUO's name inside a column, read by an independent parse of
/// the file since OpenCASCADE does not expose SHUO names) and placed where the part is.
void checkAssembly(const Exported& e) {
  const json parts = readJson(e.file("parts.json"));
  const double tol = parts["tolerance_mm"].get<double>();
  std::map<std::string, const json*> classById, partById;
  for (const auto& c : parts["classes"]) classById[c["id"]] = &c;
  for (const auto& p : parts["parts"]) partById[p["id"]] = &p;
  auto f = testing::readStep(e.file("assembly.step"));
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.freeShapes, 1);
  const auto occ = testing::readStepOccurrences(e.file("assembly.step"));
  ASSERT_TRUE(occ.ok) << "every SHUO names one occurrence, consistent with its NAUOs";
  int assemblies = 0, columns = 0;
  std::set<std::string> products;
  for (const auto& p : f.products) {
    if (p.isAssembly) {
      ++assemblies;
      columns += p.name.rfind("patch ", 0) == 0;
      continue;
    }
    products.insert(p.name);
    EXPECT_TRUE(p.hasColour) << p.name;
    EXPECT_TRUE(testing::validShape(p.shape)) << p.name;
  }
  EXPECT_EQ(columns, e.report.stepColumns.subAssemblies);
  EXPECT_EQ(assemblies, 1 + columns) << "the structure and its patch columns";
  for (const auto& [id, c] : classById)
    EXPECT_TRUE(products.count(id) || products.count(id + "-mirror")) << id;
  EXPECT_EQ(products.size(), static_cast<size_t>(e.report.stepPrototypes));
  ASSERT_EQ(f.leaves.size(), parts["parts"].size()) << "one leaf per part";
  EXPECT_EQ(occ.shuo.size(), static_cast<size_t>(e.report.stepColumns.nestedParts));
  std::set<std::string> seen;
  const Mat3 M = Vec3(1, 1, -1).asDiagonal();
  int nested = 0;
  for (const auto& leaf : f.leaves) {
    ASSERT_FALSE(leaf.path.empty());
    SCOPED_TRACE(leaf.path.back());
    ASSERT_LE(leaf.path.size(), 2u) << "the structure, its columns, their parts";
    std::string id = leaf.path[0];
    const bool mirror =
        leaf.product.size() > 7 && leaf.product.substr(leaf.product.size() - 7) == "-mirror";
    const std::string cls = mirror ? leaf.product.substr(0, leaf.product.size() - 7) : leaf.product;
    if (leaf.path.size() == 2) {
      ++nested;
      auto it = occ.nestedNames.find({leaf.path[0], leaf.path[1]});
      ASSERT_NE(it, occ.nestedNames.end()) << "a SHUO names the part in " << leaf.path[0];
      id = it->second;
      // The shared inner name says class and row, right for every instance of the column.
      EXPECT_EQ(leaf.path[1].substr(0, leaf.path[1].find(' ')), cls);
      EXPECT_EQ(leaf.path[1].substr(cls.size(), 5), " row ");
    }
    ASSERT_TRUE(partById.count(id)) << id << ": named as in parts.json";
    EXPECT_TRUE(seen.insert(id).second) << id << " appears twice";
    const json& part = *partById[id];
    EXPECT_EQ(part["class"], cls);
    EXPECT_NEAR(leaf.R.determinant(), 1.0, 1e-9) << "a proper rigid motion";
    const json& c = *classById[cls];
    const auto proto = jsonPoints(c["prototype"]["points"]);
    const auto pts = jsonPoints(part["points"]);
    std::vector<int> corr;
    for (const auto& m : c["members"])
      if (m["part"] == id) corr = m["correspondence"].get<std::vector<int>>();
    ASSERT_EQ(corr.size(), proto.size());
    for (size_t k = 0; k < proto.size(); ++k) {
      const Vec3 q = leaf.R * (mirror ? Vec3(M * proto[k]) : proto[k]) + leaf.t;
      EXPECT_LT((q - pts[corr[k]]).norm(), tol) << id << " point " << k;
    }
  }
  EXPECT_EQ(seen.size(), parts["parts"].size()) << "every part id exactly once";
  EXPECT_EQ(nested, e.report.stepColumns.nestedParts);
}

TEST(ExportFabrication, AssemblyPlacesEveryPartWhereItIs) {
  const Exported& e = framed();
  // The rows of the patch go into its columns; the transition column's parts stay flat.
  EXPECT_GT(e.report.stepColumns.subAssemblies, 0);
  EXPECT_GT(e.report.stepColumns.nestedParts, static_cast<int>(e.model.parts.size()) / 3);
  EXPECT_GT(e.report.stepColumns.flatParts, 0);
  EXPECT_EQ(e.report.stepColumns.rejectedRows, 0);
  EXPECT_EQ(e.report.stepInstances, static_cast<int>(e.model.parts.size()));
  checkAssembly(e);
}

TEST(ExportFabrication, FlatAssemblyOnRequest) {
  ExportOptions o;
  o.dxf = false;
  o.view = false;
  o.stepColumns.columns = false;
  Exported e = exportSpec(frameSpec(), o);
  EXPECT_EQ(e.report.stepColumns.subAssemblies, 0);
  EXPECT_EQ(e.report.stepColumns.flatParts, static_cast<int>(e.model.parts.size()));
  checkAssembly(e);
  EXPECT_LT(fs::file_size(framed().file("assembly.step")), fs::file_size(e.file("assembly.step")))
      << "columns make the file smaller";
}

TEST(ExportFabrication, ColumnsOfEveryFrameAndAp242) {
  for (auto frame : {fabrication::FrameType::kNone, fabrication::FrameType::kDiagonal}) {
    SCOPED_TRACE(fabrication::frameTypeName(frame));
    testing::ModelSpec s = frameSpec();
    s.frame = frame;
    ExportOptions o;
    o.dxf = false;
    o.view = false;
    if (frame == fabrication::FrameType::kDiagonal) o.stepOptions.schema = StepSchema::kAP242;
    Exported e = exportSpec(s, o);
    EXPECT_GT(e.report.stepColumns.nestedParts, 0);
    if (o.stepOptions.schema == StepSchema::kAP242) {
      EXPECT_NE(testing::readText(e.file("assembly.step")).find("AP242"), std::string::npos);
    }
    checkAssembly(e);
  }
}

TEST(ExportFabrication, SameInputSameBytes) {
  const Exported& e = framed();
  TempDir again;
  ASSERT_TRUE(fabrication::writeFabrication(again.path().string(), e.model));
  auto r = exportFabricationDirectory(again.path().string());
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->files, e.report.files);
  for (const auto& f : r->files) {
    SCOPED_TRACE(f);
    EXPECT_TRUE(testing::readText(e.file(f)) == testing::readText((again.path() / f).string()));
  }
}

TEST(ExportFabrication, ViewIsColouredByClass) {
  const Exported& e = framed();
  tinygltf::TinyGLTF loader;
  tinygltf::Model g;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&g, &err, &warn, e.file("assembly.glb"))) << err;
  EXPECT_EQ(g.meshes.size(), e.model.classes.size());
  EXPECT_EQ(g.nodes.size(), e.model.parts.size() + 1);
  std::map<std::string, std::array<double, 3>> colour;
  for (const auto& mat : g.materials) {
    const auto& f = mat.pbrMetallicRoughness.baseColorFactor;
    colour[mat.name] = {f[0], f[1], f[2]};
  }
  std::set<std::array<double, 3>> rowColours;
  int white = 0;
  for (const auto& c : e.model.classes) {
    if (c.kind != fabrication::PartKind::kPanel) continue;
    bool transition = true;
    for (const auto& m : c.members)
      transition = transition && e.model.panels[e.model.parts[m.part].element].transition;
    const auto col = colour.at(c.id);
    if (transition) {
      EXPECT_EQ(col, (std::array<double, 3>{1, 1, 1})) << c.id << " transition panels are white";
      ++white;
    } else {
      EXPECT_NE(col, (std::array<double, 3>{1, 1, 1})) << c.id;
      EXPECT_TRUE(rowColours.insert(col).second)
          << c.id << " shares its colour with another row class";
    }
  }
  EXPECT_GT(white, 0);
  // A node's matrix is its part's placement (mm), under the root's mm -> m, z-up -> y-up turn.
  std::map<std::string, const tinygltf::Node*> byName;
  for (const auto& n : g.nodes) byName[n.name] = &n;
  for (const auto& c : e.model.classes)
    for (const auto& m : c.members) {
      const auto* n = byName.at(e.model.parts[m.part].id);
      ASSERT_EQ(n->matrix.size(), 16u);
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(n->matrix[4 * k + r], m.placement.R(r, k), 1e-12);
        EXPECT_NEAR(n->matrix[12 + r], m.placement.t(r), 1e-9 * (1 + m.placement.t.norm()));
      }
    }
}

TEST(ExportFabrication, SchedulesAddUp) {
  const Exported& e = framed();
  const auto& m = e.model;
  const json j = readJson(e.file("schedule.json"));
  const auto& t = j["totals"];
  EXPECT_EQ(t["panels"], m.count(fabrication::PartKind::kPanel));
  EXPECT_EQ(t["nodes"], m.count(fabrication::PartKind::kNode));
  EXPECT_EQ(t["beams"], m.count(fabrication::PartKind::kBeam));
  EXPECT_EQ(t["webs"], m.count(fabrication::PartKind::kWeb));
  EXPECT_EQ(t["panel_classes"], m.classCount(fabrication::PartKind::kPanel));
  double area = 0, length = 0;
  for (const auto& c : m.classes) {
    if (c.kind == fabrication::PartKind::kPanel) area += c.count() * c.dimensions.area * 1e-6;
    if (c.kind == fabrication::PartKind::kBeam) length += c.count() * c.dimensions.length * 1e-3;
  }
  EXPECT_NEAR(t["panel_area_m2"].get<double>(), area, 1e-9 * area);
  EXPECT_NEAR(t["beam_length_m"].get<double>(), length, 1e-9 * length);
  EXPECT_EQ(t["sheets"], e.report.totals.sheets);
  EXPECT_GT(t["sheet_yield"].get<double>(), 0.0);
  EXPECT_LE(t["sheet_yield"].get<double>(), 1.0);
  int sheetParts = 0;
  for (const auto& s : j["sheets"]) sheetParts += s["parts"].get<int>();
  EXPECT_EQ(sheetParts, m.count(fabrication::PartKind::kPanel));
  // schedule.csv: the fabrication stage's columns, then the quantities; a row per class.
  const std::string csv = testing::readText(e.file("schedule.csv"));
  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("kind,class,count,", 0), 0u);
  EXPECT_NE(header.find(",total_area_m2,total_length_m,material,quantity,quantity_unit"),
            std::string::npos);
  EXPECT_EQ(testing::lineCount(csv), static_cast<int>(m.classes.size()) + 1);
  const std::string md = testing::readText(e.file("schedule.md"));
  for (const char* s : {"| panels | ", "| nodes | ", "| beams | ", "total panel area",
                        "total beam length", "sheets used", "sheet yield"})
    EXPECT_NE(md.find(s), std::string::npos) << s;
}

TEST(ExportFabrication, PanelsLargerThanTheSheetAreListed) {
  testing::ModelSpec s;
  s.nU = 6;
  s.nV = 3;
  ExportOptions o;
  o.sheets.nesting.sheetWidth = 1200;
  o.sheets.nesting.sheetHeight = 700;
  Exported e = exportSpec(s, o);
  const json j = readJson(e.file("schedule.json"));
  const auto unplaced = j["unplaced_parts"].get<std::vector<std::string>>();
  ASSERT_FALSE(unplaced.empty()) << "panels of about 2 m do not fit 1200 x 700";
  const std::string md = testing::readText(e.file("schedule.md"));
  for (const auto& id : unplaced) {
    EXPECT_NE(md.find(id), std::string::npos) << id << " listed in schedule.md";
    for (int i = 1; i <= e.report.totals.sheets; ++i)
      EXPECT_EQ(testing::readText(e.file("sheets/panels_" + std::to_string(i) + ".dxf"))
                    .find("\n" + id + "\n"),
                std::string::npos);
  }
}

TEST(ExportFabrication, MirroredMembersGetAMirroredPrototype) {
  testing::ModelSpec s;
  s.symmetric = true;
  s.allowMirror = true;
  s.nU = 5;
  s.nV = 4;
  ExportOptions o;
  o.dxf = false;
  o.view = false;
  Exported e = exportSpec(s, o);
  int mirrored = 0;
  for (const auto& c : e.model.classes)
    for (const auto& m : c.members) mirrored += m.placement.isMirror();
  ASSERT_GT(mirrored, 0) << "the symmetric profile gives mirror images";
  EXPECT_GT(e.report.stepPrototypes, static_cast<int>(e.model.classes.size()));
  checkAssembly(e);
}

TEST(ExportFabrication, FabricateAndExportARunDirectory) {
  // What `rotpatch run MESH --out DIR --fabricate` does after the run: DIR/fab/ from DIR.
  TempDir run;
  testing::ModelSpec spec;
  spec.nU = 5;
  spec.nV = 3;
  std::vector<fabrication::RunPatch> patches{testing::specPatch(spec)};
  ASSERT_TRUE(fabrication::writeRunDirectory(run.path().string(),
                                             fabrication::tessellatePatches(patches), patches));
  const std::string fab = run.file("fab");
  auto r = fabricateAndExport(run.path().string(), fab, testing::specOptions(spec));
  ASSERT_TRUE(r) << r.status().message();
  for (const char* f : {"parts.json", "schedule.csv", "frame.obj", "model.json", "assembly.step",
                        "assembly.glb", "schedule.json", "schedule.md", "sheets/panels_1.dxf"})
    EXPECT_TRUE(fs::exists(fs::path(fab) / f)) << f;
  EXPECT_EQ(r->totals.panels, spec.nU * spec.nV);
  EXPECT_EQ(r->totals.panelClasses, spec.nV) << "one class per row";
  auto bad = fabricateAndExport(run.file("nothing"), run.file("fab2"), testing::specOptions(spec));
  EXPECT_FALSE(bad);
  EXPECT_FALSE(fs::exists(run.file("fab2")));
}

TEST(ExportFabrication, BadOptionsWriteNothing) {
  TempDir dir;
  auto model = testing::specModel(testing::ModelSpec());
  ASSERT_TRUE(fabrication::writeFabrication(dir.path().string(), model));
  const auto before = dir.entries();
  ExportOptions o;
  o.sheets.nesting.spacing = -1;
  auto r = exportFabricationDirectory(dir.path().string(), o);
  EXPECT_EQ(r.status().code(), ErrorCode::kInvalidInput);
  EXPECT_NE(r.status().message().find("--spacing"), std::string::npos);
  EXPECT_EQ(dir.entries(), before);
  auto missing = exportFabricationDirectory(dir.file("nowhere"));
  EXPECT_EQ(missing.status().code(), ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace rotpatch::exporters

namespace rotpatch::exporters {
namespace {

// Issue 20, exports never fail whole: a class whose solid cannot be built is listed with its
// parts and the reason, its file and instances are left out, and everything else is written.
TEST(ExportFabrication, APartThatCannotBeBuiltIsListedAndTheRestWritten) {
  testing::ModelSpec spec;
  spec.panels = fabrication::PanelType::kBilinear;
  auto model = testing::specModel(spec);
  int broken = -1;
  for (size_t ci = 0; ci < model.classes.size() && broken < 0; ++ci)
    if (model.classes[ci].kind == fabrication::PartKind::kPanel) broken = static_cast<int>(ci);
  ASSERT_GE(broken, 0);
  const auto& cls = model.classes[broken];
  auto& surface = model.panels[model.parts[cls.prototypePart].element].surface;
  surface.type = fabrication::PanelSurfaceType::kGrid;  // a grid panel without its grid
  surface.gridSize = 3;
  surface.grid.clear();
  TempDir dir;
  ExportOptions o;
  o.dxf = false;
  auto r = exportFabrication(model, dir.path().string(), o);
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->checks.failures.size(), 1u);
  EXPECT_EQ(r->checks.failures[0].classId, cls.id);
  EXPECT_EQ(r->checks.failedParts(), cls.count());
  EXPECT_NE(r->checks.failures[0].reason.find("grid"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / ("step/" + cls.id + ".step")));
  const auto f = testing::readStep((dir.path() / "assembly.step").string());
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(static_cast<int>(f.leaves.size()), static_cast<int>(model.parts.size()) - cls.count());
  const json checks = readJson((dir.path() / "checks.json").string());
  EXPECT_EQ(checks["failed_parts"], cls.count());
  EXPECT_EQ(checks["failures"][0]["class"], cls.id);
  EXPECT_TRUE(checks.contains("clashes"));
  EXPECT_NE(testing::readText((dir.path() / "schedule.md").string()).find("Parts not built"),
            std::string::npos);
  // No staging directory is left and no message names one.
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".export-"), std::string::npos);
}

// Issue 20: a section whose hubs leave nothing of the shortest member is refused before anything
// is built, with the largest section that fits, which is then accepted.
TEST(ExportFabrication, RefusesASectionLargerThanTheShortestMember) {
  testing::ModelSpec spec;
  spec.panels = fabrication::PanelType::kBilinear;
  const auto model = testing::specModel(spec);
  TempDir dir;
  ExportOptions o;
  o.dxf = false;
  o.fitSection = false;  // as with --beam-section given
  o.stepOptions.beamSection.widthMm = 300;
  o.stepOptions.beamSection.heightMm = 600;
  auto r = exportFabrication(model, dir.path().string(), o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), ErrorCode::kInvalidInput);
  const std::string m = r.status().message();
  EXPECT_NE(m.find("--beam-section: rect:300x600"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir.path())) << "nothing written";
  const size_t at = m.find("at most rect:") + 13;
  ASSERT_NE(at, std::string::npos + 13) << m;
  const double w = std::stod(m.substr(at)), h = std::stod(m.substr(m.find('x', at) + 1));
  EXPECT_LT(w, 300);
  o.stepOptions.beamSection.widthMm = w;
  o.stepOptions.beamSection.heightMm = h;
  auto ok = exportFabrication(model, dir.path().string(), o);
  EXPECT_TRUE(ok) << ok.status().message();
}

}  // namespace
}  // namespace rotpatch::exporters

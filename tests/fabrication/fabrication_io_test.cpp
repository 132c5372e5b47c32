// FABDIR (fabrication_io.h) and verification (verify.h): what is written reads back, and the
// verification catches forged placements and counts.

#include "fabrication/fabrication_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fabrication/verify.h"
#include "tests/fabrication/fabrication_test_util.h"
#include "tests/support/test_support.h"

namespace rotpatch::fabrication {
namespace {

FabricationModel sampleModel(FrameType frame = FrameType::kSquare, bool rotational = true) {
  std::vector<RunPatch> patches{
      testing::revolutionPatch(0, 6, 3, 1.2, examples::randomRigidMotion(4, 10.0))};
  auto in = makeFabricationInput(tessellatePatches(patches), patches, "run.obj");
  EXPECT_TRUE(in.isOk());
  auto o = testing::metres(frame, 500);
  o.panels = rotational ? PanelType::kRotational : PanelType::kBilinear;
  o.jointWidthMm = 12;
  auto r = fabricate(*in, o);
  EXPECT_TRUE(r.isOk()) << r.status().message();
  return std::move(r.value());
}

TEST(FabricationIo, WrittenModelReadsBack) {
  for (FrameType frame : {FrameType::kSquare, FrameType::kDiagonal}) {
    SCOPED_TRACE(frameTypeName(frame));
    const FabricationModel m = sampleModel(frame);
    testing::TempDir dir;
    ASSERT_TRUE(writeFabrication(dir.file("fab"), m).isOk());
    auto back = loadFabrication(dir.file("fab"));
    ASSERT_TRUE(back.isOk()) << back.status().message();
    ASSERT_EQ(back->parts.size(), m.parts.size());
    ASSERT_EQ(back->classes.size(), m.classes.size());
    ASSERT_EQ(back->rows.size(), m.rows.size());
    ASSERT_EQ(back->panels.size(), m.panels.size());
    ASSERT_EQ(back->members.size(), m.members.size());
    EXPECT_EQ(back->frame, m.frame);
    for (size_t i = 0; i < m.parts.size(); ++i) {
      EXPECT_EQ(back->parts[i].id, m.parts[i].id);
      EXPECT_EQ(back->parts[i].classIndex, m.parts[i].classIndex);
      EXPECT_EQ(back->parts[i].row, m.parts[i].row);
      for (size_t k = 0; k < m.parts[i].points.size(); ++k)
        EXPECT_EQ(back->parts[i].points[k], m.parts[i].points[k]);  // 17 digits round-trip
    }
    for (size_t c = 0; c < m.classes.size(); ++c) {
      EXPECT_EQ(back->classes[c].count(), m.classes[c].count());
      EXPECT_EQ(back->classes[c].prototypePart, m.classes[c].prototypePart);
      EXPECT_EQ(back->classes[c].members[0].placement.R, m.classes[c].members[0].placement.R);
    }
    for (size_t f = 0; f < m.panels.size(); ++f) {
      EXPECT_EQ(back->panels[f].surface.type, m.panels[f].surface.type);
      EXPECT_LT(
          (back->panels[f].surface.point(0.3, 0.6) - m.panels[f].surface.point(0.3, 0.6)).norm(),
          1e-9);
      EXPECT_EQ(back->panels[f].jointOutline, m.panels[f].jointOutline);
    }
    EXPECT_EQ(back->members[3].endCuts[1].normal, m.members[3].endCuts[1].normal);
    EXPECT_EQ(back->rows[0].stepAngle, m.rows[0].stepAngle);
    auto rep = verifyFabrication(dir.file("fab"));
    ASSERT_TRUE(rep.isOk());
    EXPECT_TRUE(rep->ok()) << rep->violations.front().message;
    EXPECT_EQ(rep->membersChecked, static_cast<int>(m.parts.size()));
    // The schedule has a header and one line per class.
    EXPECT_EQ(testing::lineCount(testing::readText(dir.file("fab/schedule.csv"))),
              1 + static_cast<int>(m.classes.size()));
  }
}

// Values of the wrong type (a number where a string is read with value(), a list where an
// object is) made nlohmann::json throw out of loadFabrication, and `verify` / `export` end with
// "internal error" (exit 1). Seen with tests/fuzz's fuzz_fabrication; now a one-line bad input
// naming the file.
TEST(FabricationIo, FuzzValuesOfTheWrongTypeAreBadInputNamingTheFile) {
  const FabricationModel m = sampleModel(FrameType::kSquare);
  struct Spoil {
    std::string file;
    std::function<void(nlohmann::json&)> change;
  };
  const std::vector<Spoil> spoils = {
      {"parts.json", [](nlohmann::json& j) { j["parts"][0]["class"] = 5; }},
      {"model.json", [](nlohmann::json& j) { j["panel_list"][0]["surface"] = nlohmann::json::array(); }},
      {"model.json", [](nlohmann::json& j) { j["rows"][0]["class"] = true; }},
      {"model.json", [](nlohmann::json& j) { j = 5; }},
  };
  for (size_t k = 0; k < spoils.size(); ++k) {
    SCOPED_TRACE(spoils[k].file + " #" + std::to_string(k));
    testing::TempDir dir;
    ASSERT_TRUE(writeFabrication(dir.path().string(), m).isOk());
    const std::string path = dir.file(spoils[k].file);
    nlohmann::json j = nlohmann::json::parse(testing::readText(path));
    spoils[k].change(j);
    testing::writeText(path, j.dump());
    Result<FabricationModel> back = Status::internal("not read");
    ASSERT_NO_THROW(back = loadFabrication(dir.path().string()));
    ASSERT_FALSE(back.isOk());
    EXPECT_EQ(back.status().code(), ErrorCode::kInvalidInput);
    EXPECT_EQ(back.status().message().rfind(path + ": ", 0), 0u) << back.status().message();
    EXPECT_EQ(back.status().message().find('\n'), std::string::npos);
  }
}

TEST(FabricationIo, PartsJsonHasTheDocumentedFields) {
  const FabricationModel m = sampleModel(FrameType::kNone, false);
  testing::TempDir dir;
  ASSERT_TRUE(writeFabrication(dir.path().string(), m).isOk());
  std::ifstream in(dir.file("parts.json"));
  nlohmann::json j;
  in >> j;
  EXPECT_EQ(j["units"], "mm");
  EXPECT_EQ(j["tolerance_mm"], 0.5);
  EXPECT_EQ(j["allow_mirror"], false);
  ASSERT_FALSE(j["classes"].empty());
  const auto& c = j["classes"][0];
  for (const char* key : {"id", "kind", "count", "prototype", "members"})
    EXPECT_TRUE(c.contains(key)) << key;
  EXPECT_TRUE(c["prototype"].contains("points"));
  const auto& mem = c["members"][0];
  for (const char* key : {"part", "rotation", "translation", "residual_mm"})
    EXPECT_TRUE(mem.contains(key)) << key;
  EXPECT_EQ(mem["rotation"].size(), 3u);
  EXPECT_EQ(mem["rotation"][0].size(), 3u);
  const auto& p = j["parts"][0];
  for (const char* key : {"id", "kind", "class", "points", "patch", "row"})
    EXPECT_TRUE(p.contains(key)) << key;
  EXPECT_EQ(p["id"].get<std::string>().rfind("P-", 0), 0u);
  EXPECT_EQ(p["points"].size(), 4u);  // bilinear: the corners
  // A node: its position then a point 100 mm along each member.
  for (const auto& q : j["parts"])
    if (q["kind"] == "node") {
      const Vec3 c0(q["points"][0][0], q["points"][0][1], q["points"][0][2]);
      for (size_t k = 1; k < q["points"].size(); ++k) {
        const Vec3 pk(q["points"][k][0], q["points"][k][1], q["points"][k][2]);
        EXPECT_NEAR((pk - c0).norm(), 100.0, 1e-9);
      }
      break;
    }
}

TEST(Verify, CatchesForgedPlacementsAndCounts) {
  const FabricationModel m = sampleModel();
  ASSERT_TRUE(verifyCongruence(m).ok());
  {
    FabricationModel f = m;
    f.classes[0].members.back().placement.t += Vec3(3 * m.toleranceMm, 0, 0);
    const auto rep = verifyCongruence(f);
    ASSERT_FALSE(rep.ok());
    EXPECT_NE(rep.violations[0].message.find(f.parts[f.classes[0].members.back().part].id),
              std::string::npos);
  }
  {
    FabricationModel f = m;
    Mat3 flip = Mat3::Identity();
    flip(0, 0) = -1;
    f.classes[1].members[0].placement.R = f.classes[1].members[0].placement.R * flip;
    const auto rep = verifyCongruence(f);
    ASSERT_FALSE(rep.ok());
    EXPECT_NE(rep.violations[0].message.find("mirror"), std::string::npos)
        << rep.violations[0].message;
  }
  {
    FabricationModel f = m;
    auto& corr = f.classes[0].members[0].correspondence;
    std::swap(corr[0], corr[1]);
    EXPECT_FALSE(verifyCongruence(f).ok());
  }
  {
    FabricationModel f = m;  // a part moved out of its class's shape
    const int part = f.classes[2].members.back().part;
    f.parts[part].points[0] += Vec3(0, 0, 2 * m.toleranceMm);
    EXPECT_FALSE(verifyCongruence(f).ok());
  }
  // In the files: a forged count and a forged translation.
  testing::TempDir dir;
  ASSERT_TRUE(writeFabrication(dir.path().string(), m).isOk());
  nlohmann::json j;
  {
    std::ifstream in(dir.file("parts.json"));
    in >> j;
  }
  j["classes"][0]["count"] = j["classes"][0]["count"].get<int>() + 1;
  j["classes"][1]["members"][0]["translation"][2] =
      j["classes"][1]["members"][0]["translation"][2].get<double>() + 1.0;
  testing::writeText(dir.file("parts.json"), j.dump());
  auto rep = verifyFabrication(dir.path().string());
  ASSERT_TRUE(rep.isOk());
  EXPECT_GE(rep->violations.size(), 3u);  // the count, the totals' sum, the placement
  EXPECT_FALSE(verifyFabrication(dir.file("missing")).isOk());
}

}  // namespace
}  // namespace rotpatch::fabrication

namespace rotpatch::fabrication {
namespace {

/// Regression: node `p` lines were written around their vertex line, shifting every index.
TEST(FabricationIo, FrameObjElementsReferenceValidVertices) {
  const FabricationModel m = sampleModel(FrameType::kDiagonal, false);
  testing::TempDir dir;
  ASSERT_TRUE(writeFabrication(dir.path().string(), m).isOk());
  std::istringstream in(testing::readText(dir.file("frame.obj")));
  std::string line;
  int vertices = 0, faces = 0, lines = 0, points = 0, groups = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      double x, y, z;
      ASSERT_TRUE(static_cast<bool>(ls >> x >> y >> z)) << line;
      std::string rest;
      EXPECT_FALSE(static_cast<bool>(ls >> rest)) << line;
      ++vertices;
    } else if (tag == "f" || tag == "l" || tag == "p") {
      int idx, n = 0;
      while (ls >> idx) {
        EXPECT_GE(idx, 1) << line;
        EXPECT_LE(idx, vertices) << line;  // defined before use
        ++n;
      }
      EXPECT_TRUE(ls.eof()) << line;
      EXPECT_EQ(n, tag == "f" ? 4 : tag == "l" ? 2 : 1) << line;
      (tag == "f" ? faces : tag == "l" ? lines : points)++;
    } else if (tag == "g") {
      ++groups;
    } else {
      EXPECT_TRUE(tag.empty() || tag[0] == '#') << line;
    }
  }
  EXPECT_EQ(faces, m.count(PartKind::kPanel));
  EXPECT_EQ(lines, m.count(PartKind::kBeam) + m.count(PartKind::kWeb));
  EXPECT_EQ(points, m.count(PartKind::kNode));
  EXPECT_EQ(groups, static_cast<int>(m.classes.size()));
}

}  // namespace
}  // namespace rotpatch::fabrication

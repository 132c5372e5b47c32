// `rotpatch fabricate` and `rotpatch verify` (issue 5, item 6): the files they write, exit
// codes, violations printed, nothing written on bad input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "examples/generators/sampling.h"
#include "fabrication/run_input.h"
#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::CommandResult;
using testing::TempDir;

std::string cli() { return "'" + testing::cliPath() + "'"; }

/// A `rotpatch run` directory of one exact patch (metres), its rows at `vRows` (uniform if empty).
void writeRun(const std::string& dir, const std::vector<double>& vRows = {}) {
  fabrication::RunPatch rp;
  rp.vRows = vRows;
  rp.id = 0;
  rp.nU = 6;
  rp.nV = 3;
  MatX3 c(5, 3);
  c << 4.0, 0, 0, 4.5, 0, 1.2, 4.2, 0, 2.6, 3.2, 0, 3.5, 2.0, 0, 4.0;
  rp.patch.profile = geometry::CubicBSpline(c);
  rp.patch.angle0 = 0.2;
  rp.patch.angle1 = 1.5;
  ASSERT_TRUE(
      fabrication::writeRunDirectory(dir, fabrication::tessellatePatches({rp}), {rp}).isOk());
}

TEST(CliFabricate, WritesFabdirAndVerifies) {
  TempDir tmp;
  writeRun(tmp.file("run"));
  CommandResult r = testing::runCommand(cli() +
                                            " fabricate run --out fab --units m --frame square "
                                            "--depth 500 --panels rotational --joint-width 10",
                                        tmp.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* f : {"parts.json", "schedule.csv", "frame.obj", "model.json"})
    EXPECT_TRUE(std::filesystem::exists(tmp.file(std::string("fab/") + f))) << f;
  nlohmann::json j;
  {
    std::ifstream in(tmp.file("fab/parts.json"));
    in >> j;
  }
  EXPECT_EQ(j["units"], "mm");
  // frame.obj: one group per class.
  const std::string obj = testing::readText(tmp.file("fab/frame.obj"));
  int groups = 0;
  for (size_t p = obj.find("\ng "); p != std::string::npos; p = obj.find("\ng ", p + 1)) ++groups;
  EXPECT_EQ(groups, static_cast<int>(j["classes"].size()));
  // Three rows of panels: three panel classes.
  int panelClasses = 0;
  for (const auto& c : j["classes"]) panelClasses += c["kind"] == "panel";
  EXPECT_EQ(panelClasses, 3);

  r = testing::runCommand(cli() + " verify fab", tmp.path().string());
  EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ok:"), std::string::npos) << r.out;

  // A forged placement: verify prints the violation naming the part and exits 1.
  const std::string forged = j["classes"][0]["members"][1]["part"];
  j["classes"][0]["members"][1]["translation"][0] =
      j["classes"][0]["members"][1]["translation"][0].get<double>() + 2.0;
  testing::writeText(tmp.file("fab/parts.json"), j.dump());
  r = testing::runCommand(cli() + " verify fab", tmp.path().string());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.out.find("violation:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(forged), std::string::npos) << r.out;
}

// Rows placed along the profile (patches.json v_rows, as `rotpatch run` aligns them): the
// rotational panels are the pieces between those rows; rows read as uniform instead would put
// the faces off their patch, and v_rows out of order are bad input.
TEST(CliFabricate, RowsAtTheirProfileParameters) {
  TempDir tmp;
  writeRun(tmp.file("run"), {0.0, 0.15, 0.7, 1.0});
  CommandResult r = testing::runCommand(cli() + " fabricate run --out fab --units m --panels rotational",
                                        tmp.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  nlohmann::json j;
  {
    std::ifstream in(tmp.file("fab/parts.json"));
    in >> j;
  }
  int panelClasses = 0;
  for (const auto& c : j["classes"]) panelClasses += c["kind"] == "panel";
  EXPECT_EQ(panelClasses, 3);
  // The same mesh with the v_rows taken away: its faces are not the uniform rows' pieces.
  nlohmann::json pj;
  {
    std::ifstream in(tmp.file("run/patches.json"));
    in >> pj;
  }
  pj["patches"][0].erase("v_rows");
  testing::writeText(tmp.file("run/patches.json"), pj.dump());
  r = testing::runCommand(cli() + " fabricate run --out fab2 --units m --panels rotational",
                          tmp.path().string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("is not on its patch"), std::string::npos) << r.err;
  pj["patches"][0]["v_rows"] = {0.0, 0.7, 0.15, 1.0};
  testing::writeText(tmp.file("run/patches.json"), pj.dump());
  r = testing::runCommand(cli() + " fabricate run --out fab3 --units m", tmp.path().string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("v_rows"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("fab3")));
}

TEST(CliFabricate, BadInputIsExitCode2AndWritesNothing) {
  TempDir tmp;
  writeRun(tmp.file("run"));
  for (const std::string& args :
       {std::string("run --out fab --frame square"),             // no depth
        std::string("run --out fab --units ft"),                 // unknown unit
        std::string("run --out fab --tol 0"),                    // tolerance too small
        std::string("missing_dir --out fab"),                    // no input
        std::string("run --out fab --frame cube --depth 3")}) {  // unknown frame
    SCOPED_TRACE(args);
    CommandResult r = testing::runCommand(cli() + " fabricate " + args, tmp.path().string());
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp.file("fab")));
  }
  CommandResult r =
      testing::runCommand(cli() + " fabricate run --out fab --scale -2", tmp.path().string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("quadmesh.obj"), std::string::npos) << r.err;
  r = testing::runCommand(cli() + " verify nowhere", tmp.path().string());
  EXPECT_EQ(r.exitCode, 2);
}

TEST(CliFabricate, SharedQuadMeshWithMirrors) {
  const std::string shared = testing::sharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is absent";
  TempDir tmp;
  const std::string mesh = shared + "/data/meshes/dos__quad_dome.obj";
  CommandResult plain = testing::runCommand(
      cli() + " -q fabricate '" + mesh + "' --out a --units m", tmp.path().string());
  ASSERT_EQ(plain.exitCode, 0) << plain.err;
  CommandResult mirror = testing::runCommand(
      cli() + " -q fabricate '" + mesh + "' --out b --units m --allow-mirror", tmp.path().string());
  ASSERT_EQ(mirror.exitCode, 0) << mirror.err;
  auto classes = [&](const std::string& dir) {
    std::ifstream in(tmp.file(dir + "/parts.json"));
    nlohmann::json j;
    in >> j;
    EXPECT_EQ(j["allow_mirror"], dir == "b");
    return j["classes"].size();
  };
  EXPECT_LE(classes("b"), classes("a"));
  EXPECT_EQ(testing::runCommand(cli() + " verify b", tmp.path().string()).exitCode, 0);
}

}  // namespace
}  // namespace rotpatch

namespace rotpatch {
namespace {

TEST(CliFabricate, SameInputSameFiles) {
  TempDir tmp;
  writeRun(tmp.file("run"));
  for (const char* out : {"a", "b"}) {
    CommandResult r = testing::runCommand(
        cli() + " -q fabricate run --out " + out + " --units m --frame diagonal --depth 400",
        tmp.path().string());
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  for (const char* f : {"parts.json", "model.json", "schedule.csv", "frame.obj"}) {
    SCOPED_TRACE(f);
    EXPECT_EQ(testing::readText(tmp.file(std::string("a/") + f)),
              testing::readText(tmp.file(std::string("b/") + f)));
  }
}

}  // namespace
}  // namespace rotpatch

namespace rotpatch {
namespace {

// Issue 20: a depth in mm that is a slip of units is refused before any fabrication work, with
// the smallest depth accepted, in one line naming neither a staging path nor a later stage.
TEST(CliFabricate, RefusesADepthBelowATenthOfThePanelSize) {
  testing::TempDir tmp;
  writeRun(tmp.file("run"));
  auto r = testing::runCommand(
      cli() + " fabricate run --out fab --units m --frame square --depth 1.5", tmp.path().string());
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--depth 1.5 mm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("use at least"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(".export-"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("fab")));
  // The smallest depth it names is accepted.
  const size_t at = r.err.find("use at least ") + 13;
  const std::string least = r.err.substr(at, r.err.find(' ', at) - at);
  r = testing::runCommand(cli() + " fabricate run --out fab --units m --frame square --depth " + least,
                          tmp.path().string());
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

}  // namespace
}  // namespace rotpatch

namespace rotpatch {
namespace {

// Issue 20: verify fails on the clashes and the parts not built that the export recorded.
TEST(CliFabricate, VerifyFailsOnRecordedClashes) {
  testing::TempDir tmp;
  writeRun(tmp.file("run"));
  auto r = testing::runCommand(cli() + " fabricate run --out fab --units m", tmp.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = testing::runCommand(cli() + " export fab --step", tmp.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string checks = testing::readText(tmp.file("fab/checks.json"));
  EXPECT_NE(checks.find("\"clashes\": 0"), std::string::npos) << checks.substr(0, 400);
  r = testing::runCommand(cli() + " verify fab", tmp.path().string());
  EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
  {
    std::ofstream out(tmp.file("fab/checks.json"));
    out << R"({"failed_parts": 0, "failures": [], "clashes": 1,
               "pairs": [{"a": "B-1-1", "b": "P-1-1", "depth_mm": 12.5}]})";
  }
  r = testing::runCommand(cli() + " verify fab", tmp.path().string());
  EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("B-1-1 and P-1-1 overlap by 12.5 mm"), std::string::npos)
      << r.out << r.err;
}

}  // namespace
}  // namespace rotpatch

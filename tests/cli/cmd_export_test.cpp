// `rotpatch export FABDIR`: all outputs by default, --step or --dxf alone, and bad options or a
// missing FABDIR answered with exit code 2, one line naming the problem, nothing written.

#include <gtest/gtest.h>

#include <filesystem>

#include "fabrication/fabrication_io.h"
#include "tests/exporters/export_fixture.h"
#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

std::string writeFabDir(const TempDir& dir) {
  testing::ModelSpec spec;
  spec.nU = 5;
  spec.nV = 3;
  auto model = testing::specModel(spec);
  const std::string fab = dir.file("fab");
  EXPECT_TRUE(fabrication::writeFabrication(fab, model));
  return fab;
}

TEST(CmdExport, WritesAllOutputsByDefault) {
  TempDir dir;
  const std::string fab = writeFabDir(dir);
  auto r = testing::runCommand("'" + testing::cliPath() + "' export '" + fab + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("panel classes"), std::string::npos) << r.out;
  for (const char* f :
       {"assembly.step", "assembly.glb", "schedule.csv", "schedule.json", "schedule.md",
        "sheets/panels_1.dxf", "sheets/beams.dxf", "sheets/nodes.dxf", "step/P-1.step"})
    EXPECT_TRUE(fs::exists(fs::path(fab) / f)) << f;
}

TEST(CmdExport, StepOrDxfAlone) {
  TempDir dir;
  const std::string fab = writeFabDir(dir);
  auto r = testing::runCommand("'" + testing::cliPath() + "' export '" + fab + "' --step --ap242");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(fs::exists(fs::path(fab) / "assembly.step"));
  EXPECT_NE(testing::readText((fs::path(fab) / "assembly.step").string()).find("AP242"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(fs::path(fab) / "sheets"));
  EXPECT_FALSE(fs::exists(fs::path(fab) / "assembly.glb"));
  r = testing::runCommand("'" + testing::cliPath() + "' export '" + fab +
                          "' --dxf --sheet 2500x1250 --spacing 6 --material steel --thickness 2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string sheet = testing::readText((fs::path(fab) / "sheets/panels_1.dxf").string());
  EXPECT_NE(sheet.find(", steel, 2.0 mm"), std::string::npos);
  EXPECT_TRUE(fs::exists(fs::path(fab) / "step")) << "the earlier STEP files stay";
}

TEST(CmdExport, BadOptionsExitTwoAndWriteNothing) {
  TempDir dir;
  const std::string fab = writeFabDir(dir);
  std::vector<std::string> before;
  for (const auto& e : fs::recursive_directory_iterator(fab)) before.push_back(e.path().string());
  std::sort(before.begin(), before.end());
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--sheet 3000", "--sheet"},
      {"--sheet 0x1500", "--sheet"},
      {"--spacing -2", "--spacing"},
      {"--beam-section hexagon:40", "--beam-section"},
      {"--panel-thickness -1", "--panel-thickness"},
  };
  for (const auto& [args, name] : bad) {
    SCOPED_TRACE(args);
    auto r = testing::runCommand("'" + testing::cliPath() + "' export '" + fab + "' " + args);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
  }
  auto r = testing::runCommand("'" + testing::cliPath() + "' export '" + dir.file("missing") + "'");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
  std::vector<std::string> after;
  for (const auto& e : fs::recursive_directory_iterator(fab)) after.push_back(e.path().string());
  std::sort(after.begin(), after.end());
  EXPECT_EQ(before, after);
  EXPECT_FALSE(fs::exists(dir.file("missing")));
}

}  // namespace
}  // namespace rotpatch

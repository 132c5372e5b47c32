// Determinism at 1, 2 and the default thread count (issue 22, deliverable 5): `run --fabricate`,
// and `fabricate` and `export` run on their own, write the same bytes whatever --threads is.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::CommandResult;
using testing::TempDir;

std::string cli() { return "'" + testing::cliPath() + "'"; }

/// Every regular file under root, relative to it, sorted.
std::vector<std::string> filesUnder(const std::string& root) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    if (e.is_regular_file()) out.push_back(std::filesystem::relative(e.path(), root).string());
  std::sort(out.begin(), out.end());
  return out;
}

/// A file's bytes, or for the two files that record the run rather than its result, their JSON
/// without the timings (report.json) and the thread count asked for (config.json).
std::string comparable(const std::string& root, const std::string& rel) {
  const std::string text = testing::readText(root + "/" + rel);
  if (rel != "report.json" && rel != "config.json") return text;
  nlohmann::json j = nlohmann::json::parse(text);
  if (rel == "config.json") {
    j["options"].erase("threads");
  } else {
    j.erase("t_seconds");
    j.erase("stages");
    if (j.contains("tolerance_search"))
      for (auto& attempt : j["tolerance_search"]) attempt.erase("t_seconds");
  }
  return j.dump();
}

/// The trees under a and b hold the same files with the same bytes (as comparable() reads them).
void expectSameTree(const std::string& a, const std::string& b) {
  const std::vector<std::string> fa = filesUnder(a), fb = filesUnder(b);
  ASSERT_EQ(fa, fb) << a << " and " << b << " hold different files";
  int differing = 0;
  for (const std::string& f : fa)
    if (comparable(a, f) != comparable(b, f)) {
      ADD_FAILURE() << f << " differs between " << a << " and " << b;
      if (++differing == 5) return;  // the first few name the problem
    }
}

TEST(CliThreads, RunFabricateAndExportWriteTheSameBytesAtOneTwoAndAllThreads) {
  TempDir dir;
  const std::string mesh = dir.file("canopy.obj");
  CommandResult r =
      testing::runCommand(cli() + " example canopy --triangles 1500 --out '" + mesh + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::vector<std::string> threads = {"1", "2", "0"};  // 0: all cores, the default
  for (const std::string& n : threads) {
    SCOPED_TRACE("--threads " + n);
    const std::string run = dir.file("run" + n), fab = dir.file("fab" + n);
    // Panels of 1 m on this small canopy keep it short; no tolerance to meet (--tolerance 0).
    r = testing::runCommand(cli() + " -q run '" + mesh + "' --out '" + run + "' --threads " + n +
                            " --seed 3 --fabricate --units m --edge-length 1.0 --tolerance 0");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = testing::runCommand(cli() + " -q fabricate '" + run + "' --out '" + fab +
                            "' --units m --threads " + n);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    r = testing::runCommand(cli() + " -q export '" + fab + "' --threads " + n);
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  // The files the comparison must cover, so that it cannot pass on an empty tree.
  for (const char* f : {"quadmesh.obj", "patches.json", "report.json", "fab/parts.json",
                        "fab/model.json", "fab/assembly.step", "fab/sheets/panels_1.dxf",
                        "fab/sheets/beams.dxf", "fab/sheets/nodes.dxf", "fab/schedule.csv",
                        "fab/schedule.json", "fab/schedule.md"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir.file(std::string("run1/") + f))) << f;
  for (const char* f : {"parts.json", "assembly.step", "sheets/panels_1.dxf", "schedule.csv"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir.file(std::string("fab1/") + f))) << f;
  for (const std::string n : {"2", "0"}) {
    expectSameTree(dir.file("run1"), dir.file("run" + n));
    expectSameTree(dir.file("fab1"), dir.file("fab" + n));
  }
}

}  // namespace
}  // namespace rotpatch

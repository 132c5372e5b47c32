// Configuration: every option from a TOML or JSON file, flags over it, `rotpatch config --print`
// with the paper sections, and DIR/config.json repeating a run exactly.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::CommandResult;
using testing::TempDir;

std::string cli() { return "'" + testing::cliPath() + "'"; }

TEST(CliConfig, PrintShowsEveryOptionWithItsPaperSectionAndReadsBackAsTheDefaults) {
  TempDir dir;
  CommandResult toml = testing::runCommand(cli() + " config --print");
  ASSERT_EQ(toml.exitCode, 0) << toml.err;
  CommandResult defaults = testing::runCommand(cli() + " config --json");
  ASSERT_EQ(defaults.exitCode, 0) << defaults.err;
  const auto j = nlohmann::json::parse(defaults.out);
  // The paper's defaults (Section 4) with their sections.
  // epsilon_s: the paper's 0.0025 as a bound on the Eq. 7 sum over 36 samples (docs/design.md).
  EXPECT_EQ(j["segmentation"]["eps_s"].get<double>(), 0.0025 / 36);
  EXPECT_EQ(j["options"]["tolerance"], "1%");
  EXPECT_EQ(j["options"]["tolerance_search"], true);
  for (const char* line : {"wc = 10.0", "wg = 1.0", "wn = 0.1", "wt = 0.01",
                           "delta_s = 0.05", "nu = 5", "ns = 5", "profile_control_points = 8",
                           "axis_penalty = 1000.0"}) {
    SCOPED_TRACE(line);
    EXPECT_NE(toml.out.find(line), std::string::npos);
  }
  EXPECT_NE(toml.out.find("# 3.3, 4: epsilon_s"), std::string::npos);
  EXPECT_NE(toml.out.find("# 3.4, 4: w_c"), std::string::npos);
  EXPECT_NE(toml.out.find("# 3.6, 4.1: delta_s"), std::string::npos);
  EXPECT_NE(toml.out.find("[--eps-s]"), std::string::npos);
  // The file's own keys (docs/formats.md, "Versions"), not options: not in the TOML.
  EXPECT_EQ(j["format"], "rotpatch.config");
  EXPECT_EQ(j["format_version"], "1.0");
  EXPECT_EQ(toml.out.find("format_version"), std::string::npos);
  // Every option of the JSON appears in the TOML, and the TOML reads back as the same values.
  int keys = 0;
  for (auto t = j.begin(); t != j.end(); ++t) {
    if (t.key() == "format" || t.key() == "format_version") continue;
    ASSERT_TRUE(t->is_object()) << t.key();
    std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& o,
                                                                                const std::string& table) {
      for (auto it = o.begin(); it != o.end(); ++it) {
        if (it->is_object()) {
          walk(*it, table + "." + it.key());
          continue;
        }
        ++keys;
        EXPECT_NE(toml.out.find("[" + table + "]"), std::string::npos) << table;
        EXPECT_NE(toml.out.find("\n" + it.key() + " = "), std::string::npos) << table << "." << it.key();
      }
    };
    walk(*t, t.key());
  }
  EXPECT_GT(keys, 100);
  testing::writeText(dir.file("defaults.toml"), toml.out);
  CommandResult back = testing::runCommand(cli() + " config --config '" + dir.file("defaults.toml") + "' --json");
  ASSERT_EQ(back.exitCode, 0) << back.err;
  EXPECT_EQ(nlohmann::json::parse(back.out), j);
  testing::writeText(dir.file("defaults.json"), defaults.out);
  CommandResult backJson = testing::runCommand(cli() + " config --config '" + dir.file("defaults.json") + "' --json");
  ASSERT_EQ(backJson.exitCode, 0) << backJson.err;
  EXPECT_EQ(backJson.out, defaults.out);
}

TEST(CliConfig, DocsListEveryOptionAsPrinted) {
  // docs/options.md holds `rotpatch config --print` verbatim in its one toml block.
  CommandResult toml = testing::runCommand(cli() + " config --print");
  ASSERT_EQ(toml.exitCode, 0) << toml.err;
  const std::string doc = testing::readText(std::string(ROTPATCH_SOURCE_DIR) + "/docs/options.md");
  const std::string open = "```toml\n";
  const size_t begin = doc.find(open);
  ASSERT_NE(begin, std::string::npos) << "no toml block in docs/options.md";
  const size_t end = doc.find("```", begin + open.size());
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(doc.substr(begin + open.size(), end - begin - open.size()), toml.out)
      << "docs/options.md is out of date: regenerate its block with rotpatch config --print";
}

TEST(CliConfig, BadConfigurationsAreExitCode2WithOneLineAndNothingWritten) {
  TempDir dir;
  testing::writeText(dir.file("mesh.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  struct Case {
    std::string file, content, expected;
  };
  for (const Case& c : {Case{"unknown.toml", "[segmentation]\nepsilon = 0.1\n", "unknown option 'segmentation.epsilon'"},
                        Case{"type.toml", "[optimization]\nwc = \"ten\"\n", "optimization.wc: expected a number"},
                        Case{"range.json", R"({"segmentation": {"eps_s": -1}})", "segmentation.eps_s: must be above 0 and at most 1, got -1"},
                        Case{"choice.json", R"({"options": {"symmetry": "w"}})", "options.symmetry: expected one of none, auto, x, y, z"},
                        Case{"syntax.toml", "[segmentation\neps_s = 1\n", "not valid TOML"},
                        Case{"syntax.json", "{\"a\": ", "not valid JSON"},
                        Case{"config.yaml", "a: 1\n", "a configuration is a .toml or .json file"}}) {
    SCOPED_TRACE(c.file);
    testing::writeText(dir.file(c.file), c.content);
    CommandResult r = testing::runCommand(cli() + " run mesh.obj --out out --config " + c.file, dir.path().string());
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.file + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
  }
  // A flag's bad value names the flag.
  CommandResult r = testing::runCommand(cli() + " run mesh.obj --out out --wc -3", dir.path().string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--wc: must be zero or positive"), std::string::npos) << r.err;
}

// Text that is not UTF-8 (--material of `run` and `export`) cannot go into
// config.json or schedule.json; nlohmann::json::dump threw ("internal error", exit 1). Seen with
// tests/fuzz's fuzz_cli. Now exit 2 naming the flag or the key, and nothing written.
TEST(CliConfig, FuzzTextThatIsNotUtf8IsExitCode2) {
  TempDir dir;
  testing::writeText(dir.file("mesh.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  for (const std::string& args :
       {std::string("run mesh.obj --out out --material 'st\xff" "eel'"),
        std::string("export fab --material 'st\xff" "eel'")}) {
    SCOPED_TRACE(args);
    CommandResult r = testing::runCommand(cli() + " " + args, dir.path().string());
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--material: expected UTF-8 text"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
  }
}

TEST(CliConfig, FlagsOverrideTheFileAndDirConfigJsonRepeatsTheRunExactly) {
  TempDir dir;
  CommandResult ex = testing::runCommand(cli() + " example canopy --triangles 1500 --out canopy.obj",
                                         dir.path().string());
  ASSERT_EQ(ex.exitCode, 0) << ex.err;
  testing::writeText(dir.file("mine.toml"),
                     "[post_processing]\ndelta_s = 0.08\n[optimization]\nwc = 12\n"
                     "[segmentation]\neps_s = 0.001\n[pictures]\nwidth = 400\nheight = 300\n");
  CommandResult a = testing::runCommand(
      cli() + " run canopy.obj --out a --config mine.toml --eps-s 0.004", dir.path().string());
  // One run at eps_s 0.004 (an RMS of 6% of the size) is not within the default 1%: exit 1,
  // everything written all the same.
  ASSERT_EQ(a.exitCode, 1) << a.err;
  const auto cfg = nlohmann::json::parse(testing::readText(dir.file("a/config.json")));
  EXPECT_EQ(cfg["segmentation"]["eps_s"], 0.004);  // the flag over the file
  EXPECT_EQ(cfg["options"]["tolerance_search"], false);  // an explicit --eps-s: one run
  EXPECT_EQ(cfg["post_processing"]["delta_s"], 0.08);
  EXPECT_EQ(cfg["optimization"]["wc"], 12.0);
  EXPECT_EQ(cfg["optimization"]["wg"], 1.0);  // a default
  for (const char* f : {"input.json", "pictures/layout.png", "pictures/patches.png", "pictures/quadmesh.png",
                        "pictures/deviation.png", "pictures/layout.svg", "pictures/deviation.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("a/") + f))) << f;

  CommandResult b = testing::runCommand(cli() + " run canopy.obj --out b --config a/config.json",
                                        dir.path().string());
  ASSERT_EQ(b.exitCode, 1) << b.err;  // the same run: one at eps_s 0.004 (config.json says so)
  for (const char* f : {"config.json", "quadmesh.obj", "patches.json", "layout.json", "pictures/quadmesh.png",
                        "pictures/quadmesh.svg"}) {
    SCOPED_TRACE(f);
    EXPECT_EQ(testing::readText(dir.file(std::string("a/") + f)), testing::readText(dir.file(std::string("b/") + f)));
  }
  // The staging directories are gone; only a, b and the inputs remain.
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a", "b", "canopy.obj", "mine.toml"}));
}

}  // namespace
}  // namespace rotpatch

// Command-line conventions (issue 21, deliverable 3): --version, global flags anywhere on the
// line, "did you mean" for options, commands and configuration keys, help grouped with
// defaults, one exit-code policy, alike warnings summarised, no staging path anywhere.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "geometry/core/version.h"
#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::CommandResult;
using testing::TempDir;

std::string cli() { return "'" + testing::cliPath() + "'"; }

CommandResult rotpatch(const std::string& args) { return testing::runCommand(cli() + " " + args); }

std::string exampleMesh(const TempDir& dir, const std::string& name, int triangles) {
  const std::string path = dir.file(name + ".obj");
  CommandResult r = rotpatch("example " + name + " --triangles " + std::to_string(triangles) +
                             " --out '" + path + "'");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return path;
}

TEST(CliConventions, VersionIsTheProjectVersion) {
  const std::string expected = std::string("rotpatch ") + kVersion + "\n";
  EXPECT_EQ(std::string(kVersion),
            std::to_string(kVersionMajor) + "." + std::to_string(kVersionMinor) + "." +
                std::to_string(kVersionPatch));
  for (const std::string args : {"--version", "run --version", "fabricate x --version"}) {
    SCOPED_TRACE(args);
    CommandResult r = rotpatch(args);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out, expected);
  }
}

// -q before or after the command, --threads after it: the same result, nothing on stderr.
TEST(CliConventions, GlobalFlagsAreAcceptedAnywhereOnTheLine) {
  TempDir dir;
  const std::string mesh = exampleMesh(dir, "freeform-roof", 1500);
  const std::string seg = "segment '" + mesh + "' --triangles 1500 --out ";
  CommandResult loud = rotpatch(seg + "'" + dir.file("a") + "'");
  ASSERT_EQ(loud.exitCode, 0) << loud.err;
  EXPECT_FALSE(loud.err.empty());
  CommandResult before = rotpatch("-q " + seg + "'" + dir.file("b") + "'");
  CommandResult after = rotpatch(seg + "'" + dir.file("c") + "' -q --threads 1");
  CommandResult between = rotpatch("segment -q --threads=2 '" + mesh + "' --triangles 1500 --out '" +
                                   dir.file("d") + "'");
  for (const CommandResult* r : {&before, &after, &between}) {
    EXPECT_EQ(r->exitCode, 0) << r->err;
    EXPECT_EQ(r->err, "");
  }
  for (const char* d : {"b", "c", "d"})
    EXPECT_EQ(testing::readText(dir.file("a/layout.json")),
              testing::readText(dir.file(std::string(d) + "/layout.json")))
        << d;
  // A bad global value is bad input: exit 2, one line.
  CommandResult bad = rotpatch(seg + "'" + dir.file("e") + "' --threads -2");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_EQ(testing::lineCount(bad.err), 1) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("e")));
}

TEST(CliConventions, UnknownOptionsAndCommandsGetTheClosestName) {
  TempDir dir;
  struct Case {
    std::string args, expected;
  };
  for (const Case& c : {Case{"run m.obj --out o --eps-ss 0.1", "unknown option --eps-ss (did you mean --eps-s?)"},
                        Case{"run m.obj --out o --fabricat", "(did you mean --fabricate?)"},
                        Case{"fabricate r --out o --frme warren", "(did you mean --frame?)"},
                        Case{"segment m.obj --out o --qiet", "(did you mean --quiet?)"},
                        Case{"rn m.obj --out o", "unknown command 'rn' (did you mean run?)"},
                        Case{"exprot fab", "unknown command 'exprot' (did you mean export?)"},
                        Case{"run m.obj --out o --colourful", "unknown option --colourful;"}}) {
    SCOPED_TRACE(c.args);
    CommandResult r = testing::runCommand(cli() + " " + c.args, dir.path());
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("o")));
  }
  // An unknown configuration key.
  testing::writeText(dir.file("c.toml"), "[segmentation]\neps = 0.01\n");
  CommandResult r = rotpatch("config --config '" + dir.file("c.toml") + "'");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("unknown option 'segmentation.eps' (did you mean segmentation.eps_s?)"),
            std::string::npos)
      << r.err;
}

// The groups in order, each option where it belongs and its default beside it.
TEST(CliConventions, RunHelpIsGroupedWithDefaults) {
  CommandResult r = rotpatch("run --help");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string& h = r.out;
  const size_t essential = h.find("\nEssential:\n"), fabrication = h.find("\nFabrication:\n"),
               exporting = h.find("\nExport:\n"), expert = h.find("\nExpert:\n");
  ASSERT_NE(essential, std::string::npos) << h;
  ASSERT_NE(fabrication, std::string::npos) << h;
  ASSERT_NE(exporting, std::string::npos) << h;
  ASSERT_NE(expert, std::string::npos) << h;
  EXPECT_LT(essential, fabrication);
  EXPECT_LT(fabrication, exporting);
  EXPECT_LT(exporting, expert);
  auto lineOf = [&h](const std::string& option) {
    const size_t at = h.find("  " + option + " ");
    if (at == std::string::npos) return std::make_pair(std::string::npos, std::string());
    return std::make_pair(at, h.substr(at, h.find('\n', at) - at));
  };
  auto groupOf = [&](size_t at) {
    return at > expert ? "Expert" : at > exporting ? "Export" : at > fabrication ? "Fabrication" : "Essential";
  };
  struct Case {
    std::string option, group, text;
  };
  for (const Case& c : {Case{"--eps-s", "Essential", "[default: 6.94444"},
                        Case{"--out", "Essential", "REQUIRED"},
                        Case{"--fabricate", "Essential", ""},
                        Case{"--frame", "Fabrication", "[default: none]"},
                        Case{"--sheet", "Export", ""},
                        Case{"--beam-section", "Export", "[default: auto]"},
                        Case{"--wc", "Expert", "[default: 10"},
                        Case{"--delta-s", "Expert", "[default: 0.05]"}}) {
    SCOPED_TRACE(c.option);
    const auto [at, line] = lineOf(c.option);
    ASSERT_NE(at, std::string::npos) << h;
    EXPECT_EQ(groupOf(at), c.group) << line;
    EXPECT_NE(line.find(c.text), std::string::npos) << line;
  }
  // The global flags and the exit codes in the footer.
  EXPECT_NE(h.find("-q,--quiet"), std::string::npos);
  EXPECT_NE(h.find("Exit codes: 0 done"), std::string::npos);
  // Options bound to a value show their default in other commands too.
  CommandResult seg = rotpatch("segment --help");
  EXPECT_NE(seg.out.find("[default: 0.0025]"), std::string::npos) << seg.out;
}

// segment and run agree: done but a patch above eps_s is exit code 1 with the files written.
TEST(CliConventions, SegmentAndRunShortOfEpsSBothExitOne) {
  TempDir dir;
  const std::string mesh = exampleMesh(dir, "freeform-roof", 1500);
  testing::writeText(dir.file("none.toml"),
                     "[segmentation.insertion]\nmax_paths = 0\n[pictures]\nenabled = false\n");
  CommandResult run = rotpatch("-q run '" + mesh + "' --out '" + dir.file("run") +
                               "' --eps-s 1e-7 --config '" + dir.file("none.toml") + "'");
  EXPECT_EQ(run.exitCode, 1) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("run/quadmesh.obj")));
  CommandResult seg = rotpatch("-q segment '" + mesh + "' --out '" + dir.file("seg") +
                               "' --eps-s 1e-7 --triangles 1500");
  EXPECT_EQ(seg.exitCode, 1) << seg.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("seg/layout.json")));
}

// Every panel larger than the sheet: one warning line with the count and the first five ids,
// every one with --verbose.
TEST(CliConventions, AlikeWarningsAreSummarisedInOneLine) {
  TempDir dir;
  const std::string mesh = exampleMesh(dir, "canopy", 1000);
  // Panels of 1 m (the default tolerance would ask for smaller ones): every one larger than the sheet.
  const std::string args = "run '" + mesh + "' --fabricate --units m --edge-length 1.0 --tolerance 0 --dxf --sheet 200x200 --out ";
  CommandResult r = rotpatch(args + "'" + dir.file("a") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::istringstream err(r.err);
  int lines = 0;
  std::string summary;
  for (std::string line; std::getline(err, line);)
    if (line.find("larger than a sheet") != std::string::npos) {
      ++lines;
      summary = line;
    }
  EXPECT_EQ(lines, 1) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(summary, m, std::regex("\\{([^}]*)\\}.*\\(([0-9]+) warnings"))) << summary;
  const int count = std::stoi(m[2]);
  EXPECT_GT(count, 5);
  EXPECT_EQ(std::count(m[1].first, m[1].second, ','), 5) << summary;  // five ids and "..."
  CommandResult v = rotpatch("-v " + args + "'" + dir.file("b") + "'");
  ASSERT_EQ(v.exitCode, 0) << v.err;
  std::istringstream verr(v.err);
  int each = 0;
  for (std::string line; std::getline(verr, line);)
    if (line.find("is larger than a sheet") != std::string::npos) ++each;
  EXPECT_EQ(each, count) << v.err;
}

// Whether `text` holds a staging name: DIR.tmp-PID-N, DIR.old-PID-N, .export-PID, FILE.tmp.PID.N.
bool hasStagingName(const std::string& text) {
  static const std::regex staging("^(\\.(tmp|old)-[0-9]+-[0-9]+|\\.export-[0-9]+|\\.tmp\\.[0-9]+\\.[0-9]+)");
  for (const char* start : {".tmp", ".old", ".export-"})
    for (size_t at = text.find(start); at != std::string::npos; at = text.find(start, at + 1))
      if (std::regex_search(text.substr(at, 40), staging)) return true;
  return false;
}

// Neither the messages nor any file of a run name its staging directories.
TEST(CliConventions, NoStagingPathInMessagesOrFiles) {
  TempDir dir;
  const std::string mesh = exampleMesh(dir, "canopy", 1000);
  CommandResult r = rotpatch("run '" + mesh + "' --out '" + dir.file("out") +
                             "' --fabricate --units m --edge-length 1.0 --tolerance 0");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  CommandResult rep = rotpatch("report '" + dir.file("out") + "'");
  ASSERT_EQ(rep.exitCode, 0) << rep.err;
  EXPECT_FALSE(hasStagingName(r.out + r.err + rep.out + rep.err)) << r.err << rep.err;
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir.file("out"))) {
    if (!e.is_regular_file()) continue;
    ++files;
    SCOPED_TRACE(e.path().string());
    EXPECT_FALSE(hasStagingName(e.path().string()));
    EXPECT_FALSE(hasStagingName(testing::readText(e.path().string())));
  }
  EXPECT_GT(files, 10);
}

}  // namespace
}  // namespace rotpatch

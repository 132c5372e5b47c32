// The CLI's answer to bad input: exit code 2, one line naming the file and the problem, nothing
// written.

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>

#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::CommandResult;
using testing::TempDir;

struct BadFile {
  std::string name;
  std::string content;
  std::string expected;  // part of the message
};

std::vector<BadFile> badFiles() {
  return {
      {"empty.obj", "", "empty"},
      {"blank.obj", "\n  \n", "empty"},
      {"faceless.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n", "non-finite"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n", "out of range"},
      {"surface.xyz", "0 0 0\n", "unknown format"},
      {"fin.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 0 -1\nf 1 2 3\nf 1 2 4\nf 1 2 5\n",
       "non-manifold edge"},
      {"bowtie.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n",
       "non-manifold vertex"},
      {"tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n",
       "closed surface"},
      {"two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\nf 1 2 3\nf 4 5 6\n",
       "2 connected components"},
      {"notoff.off", "HELLO\n", "not an OFF file"},
      {"notply.ply", "plx\n", "not a PLY file"},
      {"junk.step", "ISO-10303-21;\nnot really\n", "not a readable STEP file"},
      {"junk.igs", "not an IGES file\n", "not a readable IGES file"},
      {"empty.stp", "", "empty"},
  };
}

TEST(CliInput, RejectsBadFilesWithExitCode2AndOneLine) {
  for (const auto& bad : badFiles()) {
    SCOPED_TRACE(bad.name);
    TempDir dir;
    testing::writeText(dir.file(bad.name), bad.content);
    auto before = dir.entries();
    CommandResult r = testing::runCommand("'" + testing::cliPath() + "' info " + bad.name, dir.path());
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(bad.name), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(bad.expected), std::string::npos) << r.err;
    EXPECT_EQ(dir.entries(), before) << "a file was written";
  }
}

TEST(CliInput, MissingFileAndDirectory) {
  TempDir dir;
  CommandResult r = testing::runCommand("'" + testing::cliPath() + "' info nothing.obj", dir.path());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("nothing.obj: file does not exist"), std::string::npos) << r.err;
  std::filesystem::create_directory(dir.path() / "d.obj");
  r = testing::runCommand("'" + testing::cliPath() + "' info d.obj", dir.path());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(testing::lineCount(r.err), 1);
}

TEST(CliInput, LargestComponentFlagAcceptsSeveralPieces) {
  TempDir dir;
  testing::writeText(dir.file("two.obj"),
                     "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 9 0 0\nv 5 4 0\nf 1 2 3\nf 4 5 6\n");
  CommandResult r = testing::runCommand(
      "'" + testing::cliPath() + "' info two.obj --largest-component --json", dir.path());
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"faces\": 1"), std::string::npos) << r.out;
}

// 50 MB of random bytes under each mesh extension: refused with exit code 2 and one line naming
// the file, nothing written (the readers stop at the first line or header they cannot use).
TEST(CliInput, FiftyMegabytesOfRandomBytesAreRefusedWithOneLine) {
  TempDir dir;
  {
    std::mt19937_64 rng(22);
    std::string bytes(50u << 20, '\0');
    for (size_t i = 0; i + 8 <= bytes.size(); i += 8) {
      const uint64_t r = rng();
      std::memcpy(&bytes[i], &r, 8);
    }
    testing::writeText(dir.file("random.bin"), bytes);
  }
  for (const char* ext : {"obj", "ply", "off", "stl"}) {
    const std::string name = std::string("random.") + ext;
    SCOPED_TRACE(name);
    std::filesystem::create_hard_link(dir.file("random.bin"), dir.file(name));
    const auto before = dir.entries();
    CommandResult r =
        testing::runCommand("'" + testing::cliPath() + "' info " + name, dir.path());
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(name + ": "), std::string::npos) << r.err;
    r = testing::runCommand("'" + testing::cliPath() + "' --quiet run " + name + " --out out",
                            dir.path());
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
    EXPECT_EQ(dir.entries(), before) << "a file was written";
  }
}

TEST(CliInput, UnknownOptionIsExitCode2) {
  CommandResult r = testing::runCommand("'" + testing::cliPath() + "' info --no-such-flag x.obj");
  EXPECT_EQ(r.exitCode, 2);
}

TEST(CliInput, SharedMeshesLoad) {
  const std::string shared = testing::sharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is absent";
  for (const char* name : {"dos__quad_dome.obj", "dos__tri_dome.obj", "dos__M2_eq_quad2.obj",
                           "dos__pillow_1.obj", "compas_cgal__rhinovault_mesh_1.ply",
                           "compas__hypar.obj"}) {
    SCOPED_TRACE(name);
    CommandResult r = testing::runCommand("'" + testing::cliPath() + "' info '" + shared +
                                          "/data/meshes/" + name + "' --json");
    EXPECT_EQ(r.exitCode, 0) << r.err;
  }
}

}  // namespace
}  // namespace rotpatch

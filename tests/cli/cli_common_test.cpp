// The shared pieces of the CLI (cli/cli_common.h): warnings summarised, staging names removed
// from messages, the closest name for a typo.

#include "cli/cli_common.h"

#include <gtest/gtest.h>

namespace rotpatch::cli {
namespace {

TEST(CliCommon, AlikeWarningsBecomeOneLineWithTheCountAndTheFirstFive) {
  std::vector<std::string> w;
  for (int k = 1; k <= 12; ++k) w.push_back("P" + std::to_string(k) + " is larger than a sheet: not nested");
  w.push_back("roof.obj: no mirror symmetry found (best error 0.25)");
  const auto lines = summariseWarnings(w);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "{P1, P2, P3, P4, P5, ...} is larger than a sheet: not nested (12 warnings, the first 5 "
            "shown; --verbose prints each)");
  EXPECT_EQ(lines[1], w.back());
}

TEST(CliCommon, FewAlikeWarningsStayAsTheyAreAndRepeatsAreCounted) {
  const std::vector<std::string> w = {"face 3: zero area", "face 8: zero area", "face 3: zero area",
                                      "face 3: zero area"};
  const auto lines = summariseWarnings(w);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "face 3: zero area (3 times)");
  EXPECT_EQ(lines[1], "face 8: zero area");
}

TEST(CliCommon, SummariesKeepWholeWords) {
  std::vector<std::string> w;
  for (int k = 10; k < 17; ++k)
    w.push_back("mesh.obj: patch " + std::to_string(k) + " has delta_b 0.00" + std::to_string(k));
  const auto lines = summariseWarnings(w);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("mesh.obj: patch {10 has delta_b 0.0010, 11 has", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("(7 warnings"), std::string::npos) << lines[0];
}

TEST(CliCommon, StagingNamesAreRemoved) {
  EXPECT_EQ(withoutStagingPaths("out/demo.tmp-4711-0/fab/.export-4711/assembly.step: cannot be written"),
            "out/demo/fab/assembly.step: cannot be written");
  EXPECT_EQ(withoutStagingPaths("run/report.json.tmp.99.3: cannot be written"),
            "run/report.json: cannot be written");
  EXPECT_EQ(withoutStagingPaths("/w/.export-12"), "/w");
  // Names that only look alike stay.
  EXPECT_EQ(withoutStagingPaths("plans.tmp/roof.obj, v.export-a/x"), "plans.tmp/roof.obj, v.export-a/x");
}

TEST(CliCommon, EditDistance) {
  EXPECT_EQ(editDistance("", ""), 0);
  EXPECT_EQ(editDistance("run", "rn"), 1);
  EXPECT_EQ(editDistance("kitten", "sitting"), 3);
  EXPECT_EQ(editDistance("--eps-s", "--esp-s"), 2);
}

TEST(CliCommon, ClosestMatchIsATypoOrNothing) {
  const std::vector<std::string> commands = {"config", "example", "fit", "info", "run", "segment",
                                             "report", "sweep", "fabricate", "verify", "export"};
  EXPECT_EQ(closestMatch("rn", commands), "run");
  EXPECT_EQ(closestMatch("fabricat", commands), "fabricate");
  EXPECT_EQ(closestMatch("exprot", commands), "export");
  EXPECT_EQ(closestMatch("triangulate", commands), "");
  const std::vector<std::string> keys = {"segmentation.eps_s", "segmentation.seed",
                                         "post_processing.delta_s"};
  EXPECT_EQ(closestMatch("segmentation.eps", keys), "segmentation.eps_s");
  EXPECT_EQ(closestMatch("eps_s", keys), "segmentation.eps_s");
  EXPECT_EQ(closestMatch("--eps", {"--eps-s", "--edge-length"}), "--eps-s");
  EXPECT_EQ(didYouMean("--thread", {"--threads", "--quiet"}), " (did you mean --threads?)");
  EXPECT_EQ(didYouMean("--colour", {"--threads", "--quiet"}), "");
}

}  // namespace
}  // namespace rotpatch::cli

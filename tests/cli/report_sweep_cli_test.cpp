// rotpatch run --fabricate into a report (rotpatch report, sheet previews) and rotpatch sweep
// (a 2 x 2 grid in parallel, its table, plot, Slurm script and --collect).

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::CommandResult;
using testing::TempDir;

std::string cli() { return "'" + testing::cliPath() + "'"; }

std::string exampleMesh(const TempDir& dir, const std::string& name, int triangles) {
  CommandResult r = testing::runCommand(cli() + " example " + name + " --triangles " +
                                        std::to_string(triangles) + " --out " + name + ".obj",
                                        dir.path().string());
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return name + ".obj";
}

TEST(CliReport, FabricatedRunGetsSheetPreviewsAndAReport) {
  TempDir dir;
  const std::string mesh = exampleMesh(dir, "c1-canopy", 1500);
  // The canopy is about 17 units long: metres, with panels of about 1.5 m (a few dozen parts),
  // too coarse for the default tolerance of 1% (--tolerance 0: none).
  CommandResult r = testing::runCommand(cli() + " run " + mesh + " --out run --fabricate --units m --edge-length 1.5 --tolerance 0",
                                        dir.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // Progress lines on stderr (not a terminal: plain lines), one per stage.
  for (const char* stage : {"load done", "segmentation done", "optimisation done", "pictures done",
                            "fabrication done"})
    EXPECT_NE(r.err.find(std::string("rotpatch: ") + stage), std::string::npos) << stage << "\n" << r.err;
  int dxf = 0, svg = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path() / "run" / "fab" / "sheets")) {
    dxf += e.path().extension() == ".dxf";
    svg += e.path().extension() == ".svg";
  }
  EXPECT_GT(dxf, 0);
  EXPECT_EQ(svg, dxf);
  CommandResult rep = testing::runCommand(cli() + " report run", dir.path().string());
  ASSERT_EQ(rep.exitCode, 0) << rep.err;
  const std::string html = testing::readText(dir.file("run/report.html"));
  EXPECT_NE(html.find("Fabrication schedule"), std::string::npos);
  EXPECT_NE(html.find("data:image/svg+xml;base64,"), std::string::npos);
  EXPECT_NE(html.find("Input <code>" + mesh + "</code>"), std::string::npos);
  // The same canopy read as millimetres: members of about 1.5 mm. Members stop at hubs of at
  // least 10 mm, so no section fits: refused (exit 2) in one line that names the shortest member
  // and points at the units, and nothing of the fabrication is written.
  CommandResult mm = testing::runCommand(cli() + " --quiet run " + mesh +
                                             " --out mm --fabricate --edge-length 1.5 --tolerance 0",
                                         dir.path().string());
  EXPECT_EQ(mm.exitCode, 2) << mm.err;
  EXPECT_EQ(testing::lineCount(mm.err), 1) << mm.err;
  EXPECT_NE(mm.err.find("no standard section fits the shortest member"), std::string::npos)
      << mm.err;
  EXPECT_NE(mm.err.find("check --units"), std::string::npos) << mm.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("mm/fab/checks.json")));
  // Quiet: no progress, no summary.
  CommandResult q = testing::runCommand(cli() + " --quiet run " + mesh + " --out quiet", dir.path().string());
  ASSERT_EQ(q.exitCode, 0) << q.err;
  EXPECT_EQ(q.err, "");
}

TEST(CliSweep, GridRunsInParallelIntoATablePlotAndSlurmScript) {
  TempDir dir;
  const std::string mesh = exampleMesh(dir, "c1-canopy", 1200);
  // A sweep over eps_s measures the trade-off of Section 4.1 itself: no tolerance to meet.
  testing::writeText(dir.file("base.toml"), "[options]\ntolerance = \"0\"\n");
  CommandResult r = testing::runCommand(cli() + " sweep " + mesh +
                                            " --param eps-s=0.002,0.004 --param wc=5,10 --out s --jobs 2 --config base.toml",
                                        dir.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string csv = testing::readText(dir.file("s/sweep.csv"));
  EXPECT_EQ(testing::lineCount(csv), 5) << csv;
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "id,eps-s,wc,status,n_p,n_f,k_f,n_t,r,rms_deviation,max_deviation,max_kink_deg,t_seconds");
  EXPECT_NE(csv.find("p000,0.002,5,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("p003,0.004,10,ok,"), std::string::npos) << csv;
  for (const char* f : {"s/sweep.md", "s/sweep.png", "s/sweep.svg", "s/slurm_array.sh", "s/sweep.json",
                        "s/runs/p002/report.json", "s/points/p002.json"})
    EXPECT_TRUE(std::filesystem::exists(dir.file(f))) << f;
  // Each point's configuration holds its values; its run wrote the same configuration.
  const auto p2 = nlohmann::json::parse(testing::readText(dir.file("s/points/p002.json")));
  EXPECT_EQ(p2["segmentation"]["eps_s"], 0.004);
  EXPECT_EQ(p2["optimization"]["wc"], 5.0);
  EXPECT_EQ(nlohmann::json::parse(testing::readText(dir.file("s/runs/p002/config.json"))), p2);
  // The same numbers as each run's report.json.
  const auto rep = nlohmann::json::parse(testing::readText(dir.file("s/runs/p002/report.json")));
  EXPECT_NE(csv.find("p002,0.004,5,ok," + std::to_string(rep["n_p"].get<int>()) + "," +
                     std::to_string(rep["n_f"].get<int>()) + ","),
            std::string::npos)
      << csv;
  const std::string slurm = testing::readText(dir.file("s/slurm_array.sh"));
  EXPECT_NE(slurm.find("#SBATCH --array=0-3"), std::string::npos) << slurm;
  // --collect rebuilds the same table from the finished runs.
  std::filesystem::remove(dir.file("s/sweep.csv"));
  CommandResult c = testing::runCommand(cli() + " sweep --collect s", dir.path().string());
  ASSERT_EQ(c.exitCode, 0) << c.err;
  EXPECT_EQ(testing::readText(dir.file("s/sweep.csv")), csv);
  // The array task runs the same point again (bash ignores the #SBATCH lines): same files.
  const std::string before = testing::readText(dir.file("s/runs/p003/quadmesh.obj"));
  CommandResult task = testing::runCommand("SLURM_ARRAY_TASK_ID=3 ROTPATCH=" + cli() + " bash s/slurm_array.sh",
                                           dir.path().string());
  ASSERT_EQ(task.exitCode, 0) << task.err << "\n" << slurm;
  EXPECT_EQ(testing::readText(dir.file("s/runs/p003/quadmesh.obj")), before);
  EXPECT_FALSE(std::filesystem::exists(dir.file("s/runs/$id"))) << slurm;
  // A bad parameter is one line, exit 2.
  CommandResult bad = testing::runCommand(cli() + " sweep " + mesh + " --param epsilon=1,2 --out t", dir.path().string());
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_EQ(testing::lineCount(bad.err), 1) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("t")));
}

}  // namespace
}  // namespace rotpatch

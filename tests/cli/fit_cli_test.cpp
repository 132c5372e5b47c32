// rotpatch fit: delta_g, axis, u, and delta_b with the patch, in input units, from the CLI.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "examples/generators/quad_region.h"
#include "examples/generators/surfaces.h"
#include "geometry/input/mesh_io.h"
#include "geometry/model/line3.h"
#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::CommandResult;
using testing::TempDir;

std::string cli() { return "'" + testing::cliPath() + "'"; }

// An exact rotational patch (3D 4-point profile) in millimetres far from the origin, sampled on
// a 40 x 40 jittered grid, with one unused vertex first so that the repair shifts every index.
struct ExactPatchFile {
  geometry::RotationalPatch patch;  // in the file's units
  std::string path;
  int cols = 41;
  double scale = 1000.0;
};

ExactPatchFile writeExactPatch(const TempDir& dir) {
  ExactPatchFile e;
  const auto m = examples::randomRigidMotion(17, 5.0);
  geometry::RotationalPatch p = examples::bsplinePatch(true);
  p.axisPoint = e.scale * m.apply(p.axisPoint);
  p.axisDir = m.applyToVector(p.axisDir);
  MatX3 c = p.profile.controlPoints();
  for (int i = 0; i < c.rows(); ++i)
    c.row(i) = (e.scale * m.apply(c.row(i).transpose())).transpose();
  p.profile = geometry::CubicBSpline(c);
  e.patch = p;
  examples::GridOptions g;
  g.nu = g.nv = e.cols - 1;
  geometry::PolygonSoup soup =
      examples::sampleSurface([&](double u, double v) { return p.point(u, v); }, g);
  soup.points.insert(soup.points.begin(), Vec3(1e4, 1e4, 1e4));  // unused: dropped by repair
  for (auto& f : soup.faces)
    for (int& i : f) ++i;
  e.path = dir.file("patch.obj");
  EXPECT_TRUE(writeObj(e.path, soup).isOk());
  return e;
}

Vec3 vec(const nlohmann::json& j) {
  return Vec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
}

double angle(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b)));
}

TEST(CliFit, ExactPatchInInputUnits) {
  TempDir dir;
  const ExactPatchFile e = writeExactPatch(dir);
  const auto before = dir.entries();
  const CommandResult r = testing::runCommand(cli() + " fit patch.obj --json", dir.path());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(dir.entries(), before);  // fit writes nothing
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["delta_g"].get<double>(), 1e-6);
  EXPECT_LT(j["delta_b"].get<double>(), 1e-7);
  // Which normalisation: the mean over the 36 samples, the Eq. 7 sum beside it.
  EXPECT_EQ(j["delta_b_normalisation"], "mean");
  EXPECT_EQ(j["delta_b_samples"], 36);
  EXPECT_DOUBLE_EQ(j["delta_b_sum"].get<double>(), 36 * j["delta_b"].get<double>());
  EXPECT_GT(j["uniqueness"].get<double>(), 10.0);
  // Axis of delta_g: unit direction along the true axis, point on it (input units).
  const Vec3 dir0 = vec(j["axis"]["direction"]);
  EXPECT_NEAR(dir0.norm(), 1.0, 1e-12);
  EXPECT_LT(angle(dir0, e.patch.axisDir), 5e-3);
  const geometry::Line3 truth{e.patch.axisPoint, e.patch.axisDir};
  // The box diagonal is about 3 m: 2e-3 of the longest edge is a few millimetres.
  EXPECT_LT(truth.distance(vec(j["axis"]["point"])), 2e-3 * 3 * e.scale);
  // Corners: the grid's corners, as indices of the file (shifted by the unused vertex).
  const int n = e.cols;
  EXPECT_EQ(j["corners"], nlohmann::json({1, n, n * n, n * (n - 1) + 1}));
  // The patch, rebuilt from the JSON, is the exact patch point for point.
  geometry::RotationalPatch fit;
  fit.axisPoint = vec(j["patch"]["axis_point"]);
  fit.axisDir = vec(j["patch"]["axis_direction"]);
  fit.angle0 = j["patch"]["angle0"].get<double>();
  fit.angle1 = j["patch"]["angle1"].get<double>();
  MatX3 ctrl(4, 3);
  for (int i = 0; i < 4; ++i)
    ctrl.row(i) = vec(j["patch"]["profile_control_points"][i]).transpose();
  fit.profile = geometry::CubicBSpline(ctrl);
  EXPECT_EQ(j["patch"]["orientation"].get<int>(), 0);
  const double edge = 3.0 * e.scale / e.cols;
  for (double u : {0.0, 0.5, 1.0})
    for (double v : {0.0, 0.5, 1.0})
      EXPECT_LT((fit.point(u, v) - e.patch.point(u, v)).norm(), 0.05 * edge);
}

TEST(CliFit, GivenCornersAreInputIndices) {
  TempDir dir;
  const ExactPatchFile e = writeExactPatch(dir);
  const int n = e.cols;
  const std::string corners = std::to_string(1) + "," + std::to_string(n) + "," +
                              std::to_string(n * n) + "," + std::to_string(n * (n - 1) + 1);
  const CommandResult a = testing::runCommand(cli() + " fit patch.obj --json", dir.path());
  const CommandResult b =
      testing::runCommand(cli() + " fit patch.obj --json --corners " + corners, dir.path());
  ASSERT_EQ(b.exitCode, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["corners"], ja["corners"]);
  EXPECT_DOUBLE_EQ(jb["delta_b"].get<double>(), ja["delta_b"].get<double>());
  // Clockwise: the same patch.
  const std::string cw = std::to_string(1) + "," + std::to_string(n * (n - 1) + 1) + "," +
                         std::to_string(n * n) + "," + std::to_string(n);
  const CommandResult c =
      testing::runCommand(cli() + " fit patch.obj --json --corners " + cw, dir.path());
  ASSERT_EQ(c.exitCode, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["corners"], ja["corners"]);
  // Text output names the metrics.
  const CommandResult t = testing::runCommand(cli() + " fit patch.obj", dir.path());
  EXPECT_EQ(t.exitCode, 0);
  EXPECT_NE(t.out.find("delta_g = "), std::string::npos);
  EXPECT_NE(t.out.find("delta_b = "), std::string::npos);
  EXPECT_NE(t.out.find("mean squared distance over the 36 samples"), std::string::npos) << t.out;
}

TEST(CliFit, BadCornersAreExitCode2WithOneLine) {
  TempDir dir;
  const ExactPatchFile e = writeExactPatch(dir);
  const int n = e.cols;
  const std::string c1 = std::to_string(n), c2 = std::to_string(n * n),
                    c3 = std::to_string(n * (n - 1) + 1);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"1,2,3", "four comma-separated"},
      {"1,a,3,4", "four comma-separated"},
      {"0," + c1 + "," + c2 + "," + c3, "removed by the repair"},
      {"99999," + c1 + "," + c2 + "," + c3, "not a vertex index"},
      {std::to_string(n + 3) + "," + c1 + "," + c2 + "," + c3, "not on the boundary"},
      {"1," + c2 + "," + c1 + "," + c3, "not in order"},
  };
  for (const auto& [corners, expected] : bad) {
    SCOPED_TRACE(corners);
    const auto before = dir.entries();
    const CommandResult r =
        testing::runCommand(cli() + " fit patch.obj --json --corners " + corners, dir.path());
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("patch.obj"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_EQ(dir.entries(), before);
  }
}

// Not a disk (a band with two boundary loops): delta_g only, and why.
TEST(CliFit, BandGivesDeltaGOnly) {
  TempDir dir;
  examples::GridOptions g;
  g.nu = 40;
  g.nv = 10;
  g.periodicU = true;
  geometry::PolygonSoup soup =
      examples::sampleSurface(examples::cylinderSurface(2.0, 3.0, 2 * M_PI).fn(), g);
  ASSERT_TRUE(writeObj(dir.file("band.obj"), soup).isOk());
  const CommandResult r = testing::runCommand(cli() + " fit band.obj --json", dir.path());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["delta_g"].get<double>(), 1e-5);
  EXPECT_FALSE(j.contains("delta_b"));
  EXPECT_NE(j["patch_note"].get<std::string>().find("not a disk"), std::string::npos);
  EXPECT_LT(angle(vec(j["axis"]["direction"]), Vec3::UnitZ()), 5e-3);
  const CommandResult c =
      testing::runCommand(cli() + " fit band.obj --corners 0,1,2,3", dir.path());
  EXPECT_EQ(c.exitCode, 2);
  EXPECT_EQ(testing::lineCount(c.err), 1) << c.err;
}

// Item 3's rejections hold for fit too: exit code 2, one line naming the file, nothing written.
TEST(CliFit, RejectsBadInput) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"empty.obj", ""},
      {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"},
      {"two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\nf 1 2 3\nf 4 5 6\n"},
      {"missing.obj", "-"},
  };
  for (const auto& [name, content] : bad) {
    SCOPED_TRACE(name);
    TempDir dir;
    if (content != "-") testing::writeText(dir.file(name), content);
    const auto before = dir.entries();
    const CommandResult r = testing::runCommand(cli() + " fit " + name + " --json", dir.path());
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_EQ(testing::lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_EQ(dir.entries(), before);
  }
}

TEST(CliFit, HelpExplainsEveryOption) {
  const CommandResult top = testing::runCommand(cli() + " --help");
  EXPECT_EQ(top.exitCode, 0);
  EXPECT_NE(top.out.find("fit"), std::string::npos);
  const CommandResult h = testing::runCommand(cli() + " fit --help");
  EXPECT_EQ(h.exitCode, 0);
  for (const char* opt :
       {"--corners", "--json", "--largest-component", "delta_g", "delta_b", "normalised"})
    EXPECT_NE(h.out.find(opt), std::string::npos) << opt;
}

}  // namespace
}  // namespace rotpatch

// rotpatch run MESH --out DIR: the whole method, from a surface to the seamless quad mesh
// (paper Sections 3-4), with the paper's Table 1 in DIR/report.json.

#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "geometry/atomic_file.h"
#include "geometry/input_surface.h"
#include "geometry/layout_io.h"
#include "geometry/pipeline.h"
#include "geometry/run_output.h"

namespace rotpatch::cli {

namespace {

struct RunOpts {
  std::string mesh;
  std::string out;
  double epsS = 0.0025;
  double deltaS = 0.05;
  double edgeLength = 0.0;  // input units; 0: about 3,500 faces
  double wc = 10.0, wg = 1.0, wn = 0.1, wt = 0.01;
  bool planar = false;
  bool preserveBoundary = false;
  std::string symmetry = "none";
  int iterate = 0;
  int threads = 0;
  unsigned seed = 1;
  bool largestComponent = false;
};

// Writes every output file into a fresh directory beside DIR, then moves them into DIR, so that
// a failure leaves nothing half-written in DIR.
Status writeOutputs(const RunOpts& o, const InputSurface& in, const PipelineResult& res,
                    RunStatistics stats, double& seconds) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir(o.out);
  ROTPATCH_RETURN_IF_ERROR(makeDirectories(o.out));
  std::random_device rd;
  const fs::path tmp = dir / (".rotpatch_run_" + std::to_string(rd()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  auto fail = [&](const Status& st) {
    fs::remove_all(tmp, ec);
    return st;
  };
  Status st = writeLayoutFiles(tmp.string(), res.layout, in.transform);
  if (!st) return fail(st);
  st = writeQuadMesh((tmp / "quadmesh.obj").string(), res.mesh, in.transform);
  if (!st) return fail(st);
  st = writePatchesJson((tmp / "patches.json").string(), res.assembly, res.counts, in.transform);
  if (!st) return fail(st);
  st = writeTessellations((tmp / "patches_tessellated.obj").string(), res.grids, in.transform);
  if (!st) return fail(st);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats.stages.emplace_back("output", seconds);
  stats.tSeconds += seconds;
  st = writeReportJson((tmp / "report.json").string(), stats);
  if (!st) return fail(st);
  for (const auto& e : fs::directory_iterator(tmp)) {
    fs::rename(e.path(), dir / e.path().filename(), ec);
    if (ec) return fail(Status::io(o.out + ": cannot move " + e.path().filename().string() + " into place"));
  }
  fs::remove_all(tmp, ec);
  return Status::ok();
}

int runCommand(const RunOpts& o) {
  const auto t0 = std::chrono::steady_clock::now();
  SurfaceCheckOptions check;
  check.largestComponent = o.largestComponent;
  auto in = loadInputSurface(o.mesh, check);
  if (!in) return reportFailure(in.status());
  for (const auto& w : in->report.warnings) warn(w);
  const double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  PipelineOptions po;
  po.segmentation.epsS = o.epsS;
  po.segmentation.seed = o.seed;
  po.post.deltaS = o.deltaS;
  po.edgeLength = o.edgeLength > 0 ? in->transform.lengthToNormalized(o.edgeLength) : 0.0;
  po.optimization.wc = o.wc;
  po.optimization.wg = o.wg;
  po.optimization.wn = o.wn;
  po.optimization.wt = o.wt;
  po.optimization.planar = o.planar;
  po.preserveBoundary = o.preserveBoundary;
  po.symmetry = o.symmetry == "auto" ? SymmetryMode::kAuto
                : o.symmetry == "x"  ? SymmetryMode::kX
                : o.symmetry == "y"  ? SymmetryMode::kY
                : o.symmetry == "z"  ? SymmetryMode::kZ
                                     : SymmetryMode::kNone;
  po.iterate = o.iterate;
  po.threads = o.threads;
  auto res = runPipeline(in.value(), po);
  if (!res) return reportFailure(res.status());
  const SymmetryDetection& sym = res->symmetry;
  if (po.symmetry == SymmetryMode::kAuto && !sym.found)
    warn(o.mesh + ": no mirror symmetry found (best error " + std::to_string(sym.error) + ")");
  if (po.symmetry != SymmetryMode::kNone && po.symmetry != SymmetryMode::kAuto &&
      sym.error > po.symmetryTolerance)
    warn(o.mesh + ": the surface is not symmetric about the " + std::string(1, sym.axis) +
         " plane (error " + std::to_string(sym.error) + " of the diagonal); the result is made symmetric");
  RunStatistics stats = res->stats;
  stats.stages.insert(stats.stages.begin(), {"load", loadSeconds});
  stats.tSeconds += loadSeconds;
  double outSeconds = 0.0;
  Status st = writeOutputs(o, in.value(), res.value(), stats, outSeconds);
  if (!st) return reportFailure(st);
  if (!res->layout.converged) warn(o.mesh + ": " + res->layout.message);
  if (!globalOptions().quiet) {
    std::ostringstream s;
    s.precision(4);
    s << "rotpatch: " << o.mesh << ": n_p " << stats.np << ", n_f " << stats.nf << ", k_f " << stats.kf
      << ", n_t " << stats.nt << ", r " << stats.r << "; deviation rms " << stats.rmsDeviation
      << ", max " << stats.maxDeviation << " of the diagonal; largest kink " << stats.maxKinkDeg
      << " deg; " << stats.tSeconds + outSeconds << " s";
    if (sym.found) s << "; mirror symmetric about the " << sym.axis << " plane";
    s << "\nrotpatch: wrote " << o.out << "/{quadmesh.obj, patches.json, patches_tessellated.obj, "
      << "layout.json, layout.obj, field.obj, report.json}";
    std::cerr << s.str() << std::endl;
  }
  return kExitOk;
}

}  // namespace

void registerRun(CLI::App& app) {
  auto o = std::make_shared<RunOpts>();
  auto* cmd = app.add_subcommand(
      "run",
      "Approximate a surface by rotational patches and write the seamless quad mesh whose faces "
      "repeat row by row (paper Sections 3-4): DIR/quadmesh.obj, patches.json, "
      "patches_tessellated.obj, layout.json and report.json (Table 1), in the input's units.");
  cmd->add_option("mesh", o->mesh, "Input surface (OBJ, PLY, OFF, STL)")->required();
  cmd->add_option("--out", o->out, "Output directory (created if missing)")->required();
  cmd->add_option("--eps-s", o->epsS,
                  "epsilon_s: delta_b threshold of the segmentation (Section 3.3), normalised "
                  "units (longest bounding-box edge 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--delta-s", o->deltaS,
                  "delta_s: smoothness threshold of the post-processing (Section 3.6), relative "
                  "to the local edge length")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--edge-length", o->edgeLength,
                  "l*: target edge length of the tessellation (Section 3.5), input units "
                  "(default: about 3,500 faces)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--wc", o->wc, "Weight of closeness E_c (Eq. 7, 11)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--wg", o->wg, "Weight of gap closure E_g (Eq. 8)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--wn", o->wn, "Weight of surface smoothness E_n (Eq. 9)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--wt", o->wt, "Weight of edge smoothness E_t (Eq. 10)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--planar", o->planar,
                "Profiles coplanar with their axes (Eq. 12): planar faces, a conical and circular mesh");
  cmd->add_flag("--preserve-boundary", o->preserveBoundary,
                "Keep the surface's boundary: larger closeness weights on it, boundary vertices fixed");
  cmd->add_option("--symmetry", o->symmetry,
                  "Global mirror symmetry: none, auto (detected), or about the plane through the "
                  "bounding-box centre orthogonal to x, y or z")
      ->check(CLI::IsMember({"none", "auto", "x", "y", "z"}));
  cmd->add_option("--iterate", o->iterate,
                  "Further rounds of the iterative strategy (Section 4.1): the smoothed mesh becomes "
                  "the target and is optimised again")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--threads", o->threads, "Threads (0: all); the result does not depend on it")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--seed", o->seed, "Seed of the segmentation's sampling");
  cmd->add_flag("--largest-component", o->largestComponent,
                "Keep the largest connected component instead of rejecting several");
  cmd->callback([o] { exitCode() = runCommand(*o); });
}

}  // namespace rotpatch::cli

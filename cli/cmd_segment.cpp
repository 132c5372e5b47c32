// rotpatch segment MESH --out DIR [--eps-s E] [--seed N]: the quad patch layout of paper
// Sections 3.2-3.3 (the rotation-aligned cross-field and the traced paths), written as
// DIR/layout.json, DIR/layout.obj and DIR/field.obj (docs/formats.md).

#include <chrono>
#include <algorithm>
#include <cmath>
#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/progress_reporter.h"
#include "geometry/input/cad/load_surface.h"
#include "geometry/input/remesh.h"
#include "geometry/pipeline/layout_io.h"
#include "geometry/segmentation/segmentation.h"

namespace rotpatch::cli {

void registerSegment(CLI::App& app) {
  struct Opts {
    std::string mesh;
    std::string out;
    double epsS = 0.0025;
    unsigned seed = 1;
    int triangles = geometry::RemeshOptions().targetTriangles;
    bool largest = false;
  };
  auto opts = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "segment",
      "Segment a surface into a quad layout of patches that each resemble an untrimmed "
      "rotational patch within eps-s (paper Sections 3.2-3.3): a cross-field aligned with the "
      "local rotational directions, paths traced along it and inserted until every patch's "
      "delta_b is at most eps-s, then simplified. Writes DIR/layout.json, DIR/layout.obj (the "
      "remeshed surface split along the paths, faces grouped by patch) and DIR/field.obj, in the "
      "input's units. Exit code 1 (files written) if some patch stays above eps-s.");
  cmd->add_option("mesh", opts->mesh,
                  "Input surface: a mesh (OBJ, PLY, OFF, STL) or a CAD surface (STEP, IGES)")
      ->required();
  cmd->add_option("--out", opts->out, "Output directory (created)")->required();
  cmd->add_option(
         "--eps-s", opts->epsS,
         "epsilon_s: the largest delta_b of a patch, a mean squared distance in normalised "
         "units (longest bounding-box edge 1); 0.0025 is an RMS distance of 5% of the "
         "model size")
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the face sample and the path sources")
      ->capture_default_str();
  cmd->add_option("--triangles", opts->triangles,
                  "About how many triangles the surface is remeshed to")
      ->capture_default_str();
  cmd->add_flag("--largest-component", opts->largest,
                "Keep the largest connected component instead of rejecting several");
  cmd->callback([opts] {
    installInterruptHandler();
    const auto t0 = std::chrono::steady_clock::now();
    const std::string& file = opts->mesh;
    if (!(opts->epsS > 0) || !std::isfinite(opts->epsS)) {
      exitCode() = reportFailure(Status::invalidInput(file + ": --eps-s must be positive"));
      return;
    }
    if (opts->triangles < 100) {
      exitCode() = reportFailure(Status::invalidInput(file + ": --triangles must be at least 100"));
      return;
    }
    geometry::SurfaceCheckOptions check;
    check.largestComponent = opts->largest;
    auto in = loadSurface(file, check);
    if (!in) {
      exitCode() = reportFailure(in.status());
      return;
    }
    for (const auto& w : in->report.warnings) warn(w);
    TriMesh mesh = in->mesh;
    geometry::RemeshOptions ro;
    ro.targetTriangles = opts->triangles;
    ro.measureHausdorff = false;
    Status st = remesh(mesh, ro);
    if (!st) {
      exitCode() = reportFailure(Status(st.code(), file + ": " + st.message()));
      return;
    }
    geometry::SegmentOptions so;
    so.epsS = opts->epsS;
    so.seed = opts->seed;
    so.threads = std::max(0, globalOptions().threads);
    geometry::SegmentStats stats;
    auto layout = segment(mesh, so, &stats);
    if (!layout) {
      exitCode() =
          reportFailure(Status(layout.status().code(), file + ": " + layout.status().message()));
      return;
    }
    if (interruptRequested()) {  // SIGINT or SIGTERM: nothing written
      exitCode() = reportFailure(Status::interrupted("segment: interrupted"));
      return;
    }
    st = writeLayoutFiles(opts->out, *layout, in->transform);
    if (!st) {
      exitCode() = reportFailure(st);
      return;
    }
    double largest = 0;
    for (const auto& p : layout->patches) largest = std::max(largest, p.deltaB);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "n_p " << layout->patches.size() << ", largest delta_b " << largest << " (eps_s "
              << opts->epsS << "), " << mesh.n_faces() << " triangles, " << seconds << " s"
              << std::endl;
    if (!globalOptions().quiet) std::cerr << "rotpatch: " << layout->message << std::endl;
    exitCode() = layout->converged ? kExitOk : kExitFailure;
  });
}

}  // namespace rotpatch::cli

// rotpatch remesh MESH --out OUT.obj [--edge-length L | --triangles N] [--json]: the isotropic
// remeshing of the input (boundary kept) that the pipeline runs before the field stage, on its
// own, with the Hausdorff distance to the input.

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/progress_reporter.h"
#include "geometry/input/cad/load_surface.h"
#include "geometry/input/mesh_io.h"
#include "geometry/input/remesh.h"

namespace rotpatch::cli {

void registerRemesh(CLI::App& app) {
  struct Opts {
    std::string mesh;
    std::string out;
    double edgeLength = 0.0;
    int triangles = geometry::RemeshOptions{}.targetTriangles;
    bool largest = false;
    bool json = false;
  };
  auto opts = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "remesh",
      "Remesh the surface isotropically (CGAL), keeping its boundary, as the pipeline does before "
      "the field stage, and report the Hausdorff distance to the input. The output is in the "
      "input's units.");
  cmd->add_option("mesh", opts->mesh,
                  "Input surface: a mesh (OBJ, PLY, OFF, STL) or a CAD surface (STEP, IGES)")
      ->required();
  cmd->add_option("--out", opts->out, "Output OBJ file")->required();
  cmd->add_option("--edge-length", opts->edgeLength,
                  "Target edge length in the input's units (default: from --triangles)");
  cmd->add_option("--triangles", opts->triangles,
                  "About this many triangles when no edge length is given (CGAL ends 1.2 to 1.35 "
                  "times denser)");
  cmd->add_flag("--largest-component", opts->largest,
                "Keep the largest connected component instead of rejecting several");
  cmd->add_flag("--json", opts->json, "Print one JSON object on stdout instead of text");
  cmd->callback([opts] {
    installInterruptHandler();
    const std::string& file = opts->mesh;
    if (!std::isfinite(opts->edgeLength) || opts->edgeLength < 0) {
      exitCode() = reportFailure(
          Status::invalidInput(file + ": --edge-length must be a positive finite length"));
      return;
    }
    if (opts->edgeLength == 0 && opts->triangles < 10) {
      exitCode() = reportFailure(Status::invalidInput(file + ": --triangles must be at least 10"));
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
    const geometry::Normalization& tf = in->transform;
    geometry::RemeshOptions ro;
    ro.targetEdgeLength = tf.lengthToNormalized(opts->edgeLength);
    ro.targetTriangles = opts->triangles;
    TriMesh mesh = in->mesh;
    geometry::RemeshReport rep;
    if (Status s = remesh(mesh, ro, &rep); !s.isOk()) {
      exitCode() = reportFailure(Status(s.code(), file + ": " + s.message()));
      return;
    }
    tf.denormalize(mesh);
    if (interruptRequested()) {  // SIGINT or SIGTERM: nothing written
      exitCode() = reportFailure(Status::interrupted("remesh: interrupted"));
      return;
    }
    if (Status s =
            geometry::writeObj(opts->out, geometry::toSoup(mesh), "rotpatch remesh of " + file);
        !s.isOk()) {
      exitCode() = reportFailure(s);
      return;
    }
    const double h = tf.lengthToInput(rep.hausdorff());
    if (opts->json) {
      nlohmann::json j = {{"input_triangles", rep.inputTriangles},
                          {"output_triangles", rep.outputTriangles},
                          {"output_vertices", rep.outputVertices},
                          {"edge_length", tf.lengthToInput(rep.targetEdgeLength)},
                          {"boundary_vertices_kept", rep.boundaryVerticesKept},
                          {"hausdorff", h},
                          {"hausdorff_normalized", rep.hausdorff()}};
      std::cout << j.dump() << std::endl;
    } else {
      std::cout << file << ": " << rep.inputTriangles << " -> " << rep.outputTriangles
                << " triangles (edge length " << tf.lengthToInput(rep.targetEdgeLength)
                << "), Hausdorff distance " << h << " (" << rep.hausdorff()
                << " normalised), written to " << opts->out << std::endl;
    }
  });
}

}  // namespace rotpatch::cli

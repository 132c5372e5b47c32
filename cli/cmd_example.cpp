// rotpatch example NAME --out FILE: writes a built-in example surface.

#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/progress_reporter.h"
#include "examples/generators/showcase.h"
#include "examples/generators/surfaces.h"
#include "geometry/input/mesh_io.h"

namespace rotpatch::cli {

void registerExample(CLI::App& app) {
  struct Opts {
    std::string name;
    std::string out;
    int triangles = 8000;
    unsigned seed = 1;
  };
  auto opts = std::make_shared<Opts>();
  std::vector<std::string> all = examples::exampleNames();
  std::string showcase;
  for (const auto& e : examples::showcaseExamples()) {
    all.push_back(e.name);
    showcase += "\n  " + e.name + ": " + e.description;
  }
  std::string names;
  for (const auto& n : examples::exampleNames()) names += (names.empty() ? "" : ", ") + n;
  auto* cmd = app.add_subcommand(
      "example", "Write a built-in example surface as OBJ (input units: metres). The showcase "
                 "forms of the user guide:" + showcase + "\nTest surfaces: " + names);
  cmd->add_option("name", opts->name, "Which example")->required()->check(CLI::IsMember(all));
  cmd->add_option("--out", opts->out, "Output OBJ file")->required();
  cmd->add_option("--triangles", opts->triangles, "About this many triangles")
      ->check(CLI::Range(8, 5000000));
  cmd->add_option("--seed", opts->seed, "Seed of the irregular triangulation");
  cmd->callback([opts] {
    installInterruptHandler();
    geometry::PolygonSoup soup;
    if (!examples::makeShowcase(opts->name, opts->triangles, opts->seed, soup))
      examples::makeExample(opts->name, opts->triangles, opts->seed, soup);
    if (interruptRequested()) {  // SIGINT or SIGTERM: nothing written
      exitCode() = reportFailure(Status::interrupted("example: interrupted"));
      return;
    }
    Status st = writeObj(opts->out, soup, "rotpatch example " + opts->name);
    if (!st) {
      exitCode() = reportFailure(st);
      return;
    }
    if (!globalOptions().quiet)
      std::cerr << "rotpatch: wrote " << opts->out << " (" << soup.points.size() << " vertices, "
                << soup.faces.size() << " faces)" << std::endl;
  });
}

}  // namespace rotpatch::cli

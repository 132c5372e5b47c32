// rotpatch report DIR: DIR/report.html, one self-contained page of a run (statistics, stage
// times, pictures, schedule, sheets, configuration and an interactive 3D view).

#include <iostream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/progress_reporter.h"
#include "exporters/html_report.h"

namespace rotpatch::cli {

void registerReport(CLI::App& app) {
  struct Opts {
    std::string dir;
    int width = 960;
    int height = 600;
  };
  auto opts = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "report",
      "Write DIR/report.html for a run directory (rotpatch run ... --out DIR): one self-contained "
      "page with the Table 1 statistics, stage times, pictures, fabrication schedule and sheets, "
      "the configuration and an interactive 3D view coloured by class (three.js)");
  cmd->add_option("dir", opts->dir, "Run directory (with report.json and quadmesh.obj)")->required();
  cmd->add_option("--view-width", opts->width, "Width of the 3D view, pixels")->check(CLI::Range(200, 4000));
  cmd->add_option("--view-height", opts->height, "Height of the 3D view, pixels")->check(CLI::Range(200, 4000));
  cmd->callback([opts] {
    StderrProgress silent(true);  // the cancel flag only
    installInterruptHandler();
    exporters::HtmlReportOptions o;
    o.progress = &silent;
    o.viewWidth = opts->width;
    o.viewHeight = opts->height;
    Status st = exporters::writeHtmlReport(opts->dir, o);
    if (!st) {
      exitCode() = reportFailure(st);
      return;
    }
    if (!globalOptions().quiet)
      std::cerr << "rotpatch: wrote " << opts->dir << "/report.html" << std::endl;
  });
}

}  // namespace rotpatch::cli

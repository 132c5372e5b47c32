// rotpatch export FABDIR: STEP parts per congruence class and the instanced assembly, DXF cutting
// and labelling sheets with nesting, the coloured view and the schedules (issue 6).

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/export_options.h"
#include "cli/progress_reporter.h"

namespace rotpatch::cli {

void registerExport(CLI::App& app) {
  struct Opts {
    std::string dir;
    ExportFlags flags;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "export",
      "Write what leaves the office from a FABDIR of `rotpatch fabricate` (mm): "
      "step/<class>.step and assembly.step (one instanced prototype per class), "
      "sheets/panels_<i>.dxf (nested flat patterns), sheets/beams.dxf, sheets/nodes.dxf, "
      "assembly.glb and schedule.csv/json/md. All outputs unless --step or --dxf is given.");
  cmd->add_option("fabdir", o->dir, "FABDIR written by `rotpatch fabricate`")->required();
  addExportFlags(cmd, o->flags);
  cmd->callback([o] {
    StderrProgress silent(true);  // the cancel flag only: export prints its summary alone
    installInterruptHandler();
    auto options = exportOptionsFromFlags(o->flags);
    if (!options) {
      exitCode() = reportFailure(options.status());
      return;
    }
    // Interrupted (SIGINT, SIGTERM): the export stops between its stages and FABDIR stays as it
    // was (the staging directory FABDIR/.export-<pid> is removed).
    options.value().progress = &silent;
    auto report = exporters::exportFabricationDirectory(o->dir, options.value());
    if (!report) {
      exitCode() = reportFailure(report.status());
      return;
    }
    warnUnplaced(report.value());
    printExportReport(o->dir, report.value());
    exitCode() = warnChecks(report.value());
  });
}

}  // namespace rotpatch::cli

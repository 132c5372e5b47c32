#pragma once
// `rotpatch export FABDIR` (issue 6, item 5): everything that leaves the office, from a
// fabrication model. Writes FABDIR/step/<class>.step, FABDIR/assembly.step,
// FABDIR/sheets/panels_<i>.dxf, FABDIR/sheets/beams.dxf, FABDIR/sheets/nodes.dxf,
// FABDIR/assembly.glb, FABDIR/schedule.{csv,json,md} and FABDIR/checks.json. Outputs are written
// into a staging directory and moved into place only when every one of them succeeded; a part
// whose solid cannot be built does not stop the export: it is listed in checks.json and the
// schedules (ExportReport::checks) and the rest is written.

#include <string>
#include <vector>

#include "exporters/clash_check.h"
#include "exporters/connection_model.h"
#include "exporters/cutting_sheets.h"
#include "exporters/export_checks.h"
#include "exporters/gltf_view.h"
#include "exporters/schedule.h"
#include "exporters/step_columns.h"
#include "exporters/step_writer.h"
#include "fabrication/fabricate.h"
#include "fabrication/structure.h"

namespace rotpatch::exporters {

/// Which outputs and how. With neither `step` nor `dxf` asked for, everything is written.
struct ExportOptions {
  bool step = true;               ///< step/<class>.step and assembly.step (--step)
  bool dxf = true;                ///< sheets/*.dxf (--dxf)
  bool view = true;               ///< assembly.glb
  bool schedules = true;          ///< schedule.csv, schedule.json, schedule.md
  CuttingSheetOptions sheets;     ///< --sheet, --spacing, --material, --thickness
  StepOptions stepOptions;        ///< --ap242, --beam-section, --panel-thickness
  StepColumnOptions stepColumns;  ///< assembly.step: parts nested in patch columns
  ConnectionOptions connection;   ///< hubs, member setbacks, panel bearing
  /// When stepOptions.beamSection does not fit (checkSectionFits), export with the largest
  /// standard section no larger that does (connection_model.h) instead of refusing it; the CLI
  /// sets this unless --beam-section is given.
  bool fitSection = true;
  bool clashes = true;            ///< the clash check (checks.json)
  ClashOptions clash;
  /// Asked between the stages (STEP per class, clashes, each DXF sheet, the view, the
  /// schedules) and before the outputs are moved into place: when cancelled the export returns
  /// Status::interrupted and leaves fabDir as it was. Null: never cancelled.
  const Progress* progress = nullptr;
};

/// What was written and the figures of the run.
struct ExportReport {
  std::vector<std::string> files;  ///< relative to FABDIR, in the order written
  ScheduleTotals totals;
  int stepPrototypes = 0;
  int stepInstances = 0;  ///< parts in assembly.step (leaves of its expanded tree)
  StepColumnReport stepColumns;
  long long assemblyStepBytes = 0;
  double stepSeconds = 0.0;
  double dxfSeconds = 0.0;  ///< flat patterns, nesting and sheets
  double viewSeconds = 0.0;
  double scheduleSeconds = 0.0;
  /// Parts that could not be built (left out, the rest written), clashes, edge gaps; also in
  /// FABDIR/checks.json.
  ExportChecks checks;
  ConnectionSummary connection;  ///< the connection model's figures
};

/// Checks the options (one line naming the option on failure, kInvalidInput).
Status validateExportOptions(const ExportOptions& options);

/// Checks the section against the model before anything is built: a section whose hubs
/// (connection_model.h) leave less than 1 mm of some member between its end cuts is refused
/// (kInvalidInput, one line naming --beam-section, the member and the largest section of the same
/// proportions that fits; or --node-setback when no section fits).
Status checkSectionFits(const fabrication::FabricationModel& model, const ExportOptions& options);

/// checkSectionFits, and with options.fitSection a section that does not fit replaced by the
/// largest standard section no larger that fits (options.stepOptions.beamSection updated; the
/// refusal of checkSectionFits when none fits). Sets options.connection.hubRadiusMm from
/// options.stepOptions.hubRadiusMm when it is 0.
Status chooseSection(const fabrication::FabricationModel& model, ExportOptions& options);

/// Writes the outputs of `model` into fabDir (which must exist). On failure nothing of this
/// export is left in fabDir.
Result<ExportReport> exportFabrication(const fabrication::FabricationModel& model,
                                       const std::string& fabDir,
                                       const ExportOptions& options = {});

/// `rotpatch export FABDIR`: loadFabrication(fabDir), then exportFabrication.
Result<ExportReport> exportFabricationDirectory(const std::string& fabDir,
                                                const ExportOptions& options = {});

/// Fabricate and export in one go (fabricationOptions.progress and exportOptions.progress are
/// asked between the stages of both) (`rotpatch run MESH --out DIR --fabricate`): reads `input`
/// (a run directory with quadmesh.obj and patches.json, or a quad mesh file), fabricates it,
/// writes the fabrication files (parts.json, schedule.csv, frame.obj, model.json) into outDir
/// and exports into the same directory.
Result<ExportReport> fabricateAndExport(const std::string& input, const std::string& outDir,
                                        const fabrication::FabricationOptions& fabricationOptions,
                                        const ExportOptions& exportOptions = {});

}  // namespace rotpatch::exporters

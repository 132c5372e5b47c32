#pragma once
// The fabrication schedules (issue 6, item 3): FABDIR/schedule.csv (the fabrication stage's
// columns with material quantities added), schedule.json (everything, for programs) and
// schedule.md (the totals a person reads).

#include <string>
#include <vector>

#include "exporters/cutting_sheets.h"
#include "exporters/export_checks.h"
#include "exporters/step_writer.h"
#include "fabrication/structure.h"

namespace rotpatch::exporters {

/// Totals of a structure (mm, mm^2 unless the name says otherwise).
struct ScheduleTotals {
  int panelClasses = 0, panels = 0;
  int nodeClasses = 0, nodes = 0;
  int beamClasses = 0, beams = 0;
  int webClasses = 0, webs = 0;
  double panelAreaM2 = 0.0;  ///< sum of the panels' surface areas, m^2
  double flatAreaM2 = 0.0;   ///< sum of the flat patterns' areas, m^2
  double beamLengthM = 0.0;  ///< node-to-node length of all beams (chords), m
  double webLengthM = 0.0;   ///< node-to-node length of all webs, m
  double cutLengthM = 0.0;   ///< cut length of all beams and webs, m
  int sheets = 0;
  double sheetYield = 0.0;  ///< placed flat area over the sheets' area
  std::vector<std::string> unplacedParts;
  double maxDevelopmentErrorMm = 0.0;
};

/// What the schedules describe: the model, the cutting plan (null without DXF sheets) and the
/// materials.
struct ScheduleInput {
  const fabrication::FabricationModel* model = nullptr;
  const CuttingPlan* plan = nullptr;
  CuttingSheetOptions sheets;
  BeamSection section;
  std::vector<std::string> files;  ///< outputs, relative to FABDIR
  const ExportChecks* checks = nullptr;  ///< failed parts, clashes, edge gaps (null: none run)
};

ScheduleTotals scheduleTotals(const ScheduleInput& in);

/// schedule.csv: `baseCsv` (the fabrication stage's schedule, one row per class after a header)
/// with the columns flat_area_mm2, development_error_mm, cut_length_mm, total_area_m2,
/// total_length_m, material, quantity, quantity_unit appended. Error (kInternal) when the rows
/// do not match the classes.
Result<std::string> scheduleCsvWithQuantities(const ScheduleInput& in, const std::string& baseCsv);

/// schedule.json.
std::string scheduleJson(const ScheduleInput& in);

/// schedule.md.
std::string scheduleMarkdown(const ScheduleInput& in);

}  // namespace rotpatch::exporters

#pragma once
// `rotpatch run MESH --out DIR --fabricate [fabricate and export options]`: the flags and the
// call that fabricate DIR (quadmesh.obj, patches.json) and export everything into DIR/fab/.
// Wiring into `run`: addFabricateExportFlags(cmd, flags) where the options are declared, and
// after the run's outputs are written:
//   if (flags.fabricate) exitCode() = runFabricateExport(o.out, flags);

#include <CLI/CLI.hpp>
#include <string>

#include "cli/export_options.h"
#include "fabrication/fabricate.h"

namespace rotpatch::cli {

/// The flags of `rotpatch fabricate` and `rotpatch export`, and --fabricate itself.
struct FabricateExportFlags {
  bool fabricate = false;
  std::string units = "mm";
  double scale = 1.0;
  double tol = 0.5;
  std::string frame = "none";
  double depth = 0.0;
  bool noDiagonals = false;
  std::string panels = "bilinear";
  double jointWidth = 0.0;
  double nodeSetback = 0.0;
  bool allowMirror = false;
  ExportFlags exportFlags;
};

/// Adds --fabricate, the fabrication flags (--units, --scale, --tol, --frame, --depth,
/// --no-diagonals, --panels, --joint-width, --node-setback, --allow-mirror) and the export
/// flags (addExportFlags) to `cmd`.
void addFabricateExportFlags(CLI::App* cmd, FabricateExportFlags& flags);

/// The fabrication options of the flags.
fabrication::FabricationOptions fabricationOptionsFromFlags(const FabricateExportFlags& flags);

/// Fabricates runDir (quadmesh.obj and patches.json of `rotpatch run`) and exports into
/// runDir/fab/, printing the summary; returns the exit code (failures reported on stderr).
int runFabricateExport(const std::string& runDir, const FabricateExportFlags& flags);

}  // namespace rotpatch::cli

#pragma once
// `rotpatch report DIR` (issue 7, item 5): DIR/report.html, one self-contained page to show a
// client: the paper's Table 1 statistics (report.json), the stage times, the pictures of the run
// (inlined as data URIs), the fabrication schedule and the cutting-sheet previews (fab/), the
// configuration (config.json) and an interactive 3D view of the final mesh coloured by class
// (three.js, inlined at build time; see cmake/RotpatchThreeJs.cmake).

#include <string>

#include "geometry/core/progress.h"
#include "geometry/core/status.h"

namespace rotpatch::exporters {

/// Size of the 3D view.
struct HtmlReportOptions {
  int viewWidth = 960;   ///< CSS pixels
  int viewHeight = 600;
  /// Asked after the mesh is read and before report.html is written: when cancelled,
  /// writeHtmlReport returns Status::interrupted and writes nothing. Null: never cancelled.
  const Progress* progress = nullptr;
};

/// The page for the run directory `runDir` (the output of `rotpatch run`). Needs report.json
/// and quadmesh.obj; everything else (config.json, input.json, pictures/, fab/) is shown when
/// present. Errors (kInvalidInput): not a run directory, unreadable files.
Result<std::string> buildHtmlReport(const std::string& runDir, const HtmlReportOptions& options = {});

/// Writes buildHtmlReport to runDir/report.html atomically.
Status writeHtmlReport(const std::string& runDir, const HtmlReportOptions& options = {});

/// The three.js version and licence text compiled into the report.
const char* threeJsVersion();

/// Base64 of bytes (RFC 4648, with padding), for data URIs.
std::string base64(const std::string& bytes);

}  // namespace rotpatch::exporters

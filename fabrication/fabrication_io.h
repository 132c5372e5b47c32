#pragma once
// Writing and reading FABDIR: parts.json, schedule.csv, frame.obj (issue 5, item 6) and
// model.json (everything else of the FabricationModel, for the exporters).

#include <string>

#include "fabrication/structure.h"
#include "geometry/core/status.h"

namespace rotpatch::fabrication {

/// Writes FABDIR/parts.json, FABDIR/schedule.csv, FABDIR/frame.obj and FABDIR/model.json
/// (creating the directory), each atomically. On failure nothing half-written remains.
Status writeFabrication(const std::string& dir, const FabricationModel& model);

/// Reads back what writeFabrication wrote (parts.json and model.json) into a model equal to the
/// one written (up to the 17 significant digits of the files). Errors name the file; a file of
/// a newer major format_version or another format is refused (checkFormat, json_format.h).
Result<FabricationModel> loadFabrication(const std::string& dir);

/// FABDIR/frame.obj: per class a group; panels as faces (curved ones as 4 x 4 quads), nodes as
/// points, members as lines along their axes between their end cuts (node to node when the cuts
/// are at the nodes); mm.
std::string frameObj(const FabricationModel& model);

/// The schedule (one CSV row per class: kind, class, count, key dimensions in mm).
std::string scheduleCsv(const FabricationModel& model);

}  // namespace rotpatch::fabrication

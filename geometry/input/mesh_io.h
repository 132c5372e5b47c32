#pragma once
// Reading and writing meshes in double precision: OBJ, PLY (ASCII and binary), OFF, STL.

#include <cstdint>
#include <string>

#include "geometry/core/status.h"
#include "geometry/input/polygon_soup.h"

namespace rotpatch::geometry {

/// The largest mesh file read, in bytes (1 GiB, about 20 million binary STL triangles, or
/// 30 million ASCII vertices). Larger files are refused before anything is read; reading holds
/// the file's text and the soup, up to about four times the file's size at the peak.
constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t{1} << 30;

/// Reads OBJ, PLY, OFF or STL (by extension, case-insensitive) into a soup, coordinates parsed
/// as double. OBJ groups (`g`) are kept per face; `mtllib`, `usemtl`, texture coordinates and
/// normals are ignored (a missing .mtl file does not matter). STL's repeated corners are merged
/// exactly. Errors (kInvalidInput or kIo) name the file and the problem: missing, unreadable,
/// empty, larger than kMaxMeshFileBytes, unknown format, malformed line, index out of range,
/// non-finite coordinate, a count (OFF, PLY) that the file's size cannot hold. Counts are checked
/// against the file's size before anything is allocated for them.
Result<PolygonSoup> readPolygonSoup(const std::string& path);

/// Writes the soup as OBJ (17 significant digits; `g` lines where groups are present),
/// atomically. `header` lines are written as comments first.
Status writeObj(const std::string& path, const PolygonSoup& soup, const std::string& header = "");

/// The lower-case extension of a path without the dot ("obj"), or "" if none.
std::string fileExtension(const std::string& path);

}  // namespace rotpatch::geometry

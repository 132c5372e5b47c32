#pragma once
// Writing a patch layout (docs/formats.md, `rotpatch segment`): DIR/layout.json, DIR/layout.obj
// and DIR/field.obj, in the input's units.

#include <string>

#include "geometry/core/status.h"
#include "geometry/model/normalization.h"
#include "geometry/segmentation/patch_layout.h"

namespace rotpatch::geometry {

/// The layout as the JSON text of layout.json: format, format_version, eps_s, n_p, converged,
/// message, singularities (face, index, position), patches (id, faces as 0-based indices of the
/// faces of layout.obj, corners in input units, delta_b, orientation). Faces of layout.obj are
/// written patch by patch, so patch k's faces are consecutive.
std::string layoutJson(const PatchLayout& layout, const Normalization& transform);

/// Writes DIR/layout.json, DIR/layout.obj (the layout mesh in input units, `g patch_<id>`
/// before each patch's faces) and DIR/field.obj (the field's segments as `l` elements), each
/// atomically; creates DIR. Errors (kIo) name the file.
Status writeLayoutFiles(const std::string& dir, const PatchLayout& layout,
                        const Normalization& transform);

}  // namespace rotpatch::geometry

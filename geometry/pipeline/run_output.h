#pragma once
// The files of `rotpatch run` (docs/formats.md), in the input's units, each written atomically:
// quadmesh.obj, patches.json, patches_tessellated.obj and report.json.
// patches.json and report.json begin with "format" and "format_version" (core/json_format.h).

#include <string>

#include "geometry/core/status.h"
#include "geometry/input/polygon_soup.h"
#include "geometry/model/normalization.h"
#include "geometry/pipeline/pipeline.h"

namespace rotpatch::geometry {

/// The final mesh as a soup in input units: for each patch and row its fixed faces after
/// `g row_<patch>_<row>`, then every transition face after `g transition`.
PolygonSoup quadMeshSoup(const QuadMesh& mesh, const Normalization& transform);

/// The patch tessellations before merging, one `g patch_<id>` group each, in input units.
PolygonSoup tessellationSoup(const std::vector<PatchGrid>& grids, const Normalization& transform);

/// DIR/quadmesh.obj.
Status writeQuadMesh(const std::string& path, const QuadMesh& mesh, const Normalization& transform);
/// DIR/patches_tessellated.obj.
Status writeTessellations(const std::string& path, const std::vector<PatchGrid>& grids,
                          const Normalization& transform);
/// DIR/patches.json: per patch its axis (point and unit direction), angle range (radians),
/// profile control points (input units), n_u, n_v and the rows' profile parameters v_rows.
Status writePatchesJson(const std::string& path, const PatchAssembly& assembly,
                        const std::vector<PatchGrid>& grids, const Normalization& transform);

/// DIR/report.json: the keys n_p, n_f, k_f, n_t, r, E_c, E_g, E_n, t_seconds, rms_deviation,
/// max_deviation, max_kink_deg, largest_gap, fold_term_used, rows_aligned, folded_patches,
/// folded_edges, transition_rounds, transition_converged, transition_test, eps_s, max_dihedral_deg, deviation
/// (both ways, of the diagonal and in input units: `inputDiagonal` is the bounding-box diagonal
/// in input units), tolerance_search (its attempts, if any) and stages (seconds per stage), as
/// docs/formats.md describes.
Status writeReportJson(const std::string& path, const RunStatistics& stats, double inputDiagonal);

}  // namespace rotpatch::geometry

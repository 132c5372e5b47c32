#pragma once
// The input of the fabrication stage: a quad mesh, with the pipeline's rows and patches where
// present (the output of `rotpatch run`, docs/formats.md), or any polygon mesh.

#include <string>
#include <vector>

#include "geometry/core/status.h"
#include "geometry/input/polygon_soup.h"
#include "geometry/model/rotational_patch.h"

namespace rotpatch::fabrication {

/// One patch of `patches.json` (input units): the rotational patch and its tessellation.
struct RunPatch {
  int id = 0;
  geometry::RotationalPatch patch;  ///< P(u, v), u along the arc, v along the profile
  int nU = 0;             ///< columns (faces along the arc)
  int nV = 0;             ///< rows
  /// The rows' profile parameters v_0 = 0 < ... < v_nV = 1 (`v_rows`; uniform j / nV if absent).
  std::vector<double> vRows;
  /// v of row line j (0..nV).
  double rowV(int j) const {
    return vRows.empty() ? static_cast<double>(j) / nV : vRows[static_cast<size_t>(j)];
  }
};

/// A quad mesh with its rows: faceRow / facePatch from the `g row_<patch>_<row>` groups (-1 for
/// `g transition` faces and for meshes without such groups).
struct FabricationInput {
  std::string name;                  ///< the file or directory named in messages
  geometry::PolygonSoup mesh;        ///< repaired and validated, input units
  std::vector<int> facePatch;        ///< per face: patch id or -1
  std::vector<int> faceRow;          ///< per face: row (profile index) or -1
  std::vector<bool> faceTransition;  ///< per face: in a `g transition` group
  std::vector<RunPatch> patches;     ///< from patches.json (empty if absent)
  /// The patch with this id, or nullptr.
  const RunPatch* findPatch(int id) const;
};

/// Reads `RUNDIR/quadmesh.obj` and `RUNDIR/patches.json` when `path` is a directory, or any
/// polygon mesh file (OBJ, PLY, OFF, STL; groups `row_<p>_<r>` are honoured in OBJ files).
/// The mesh is repaired and validated (closed meshes are allowed). Errors are kInvalidInput or
/// kIo with one line "file: problem" (also a patches.json of a newer major format_version or
/// another format, geometry/core/json_format.h).
Result<FabricationInput> readFabricationInput(const std::string& path);

/// Builds the input from a soup whose groups are named `row_<patch>_<row>` / `transition`
/// (after repair and validation; `name` is used in messages).
Result<FabricationInput> makeFabricationInput(geometry::PolygonSoup soup,
                                              std::vector<RunPatch> patches,
                                              const std::string& name);

/// Tessellates exact patches as `rotpatch run` does (docs/formats.md): patch p's face (i, j)
/// covers u in [i/n_u, (i+1)/n_u], v in [j/n_v, (j+1)/n_v], counter-clockwise in (u, v), group
/// `row_<id>_<j>`. Vertices of different patches closer than `mergeTolerance` (input units) are
/// merged (patches that share seams exactly, as C1 sweeps do). `periodicU`: the u = 1 column is
/// the u = 0 column (a closed band; the patch must sweep a full turn).
geometry::PolygonSoup tessellatePatches(const std::vector<RunPatch>& patches,
                                        double mergeTolerance = 1e-9, bool periodicU = false);

/// Writes `dir/quadmesh.obj` and `dir/patches.json` in the format of docs/formats.md.
Status writeRunDirectory(const std::string& dir, const geometry::PolygonSoup& quadMesh,
                         const std::vector<RunPatch>& patches);

}  // namespace rotpatch::fabrication

#pragma once
// The statistics of a run, as the paper's Table 1 (n_p, n_f, k_f, n_t, r, E_c, E_g, E_n, t),
// with the distance of the result from the input, the largest kink across former seams and the
// time of each stage.

#include <algorithm>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/meshing/post_process.h"
#include "geometry/optimisation/global_optimization.h"

namespace rotpatch::geometry {

/// One run of the tolerance search (ToleranceSearchOptions).
struct ToleranceAttempt {
  double epsS = 0.0;  ///< normalised units
  int np = 0;
  int nf = 0;  ///< faces: the coarse steps of the search have fewer
  double r = 0.0;
  double hausdorff = 0.0;  ///< of the bounding-box diagonal (TwoSidedDeviation::hausdorff)
  bool coarse = false;     ///< a coarse step (only chooses where the fine steps start)
  double seconds = 0.0;    ///< segmentation to statistics
  std::string failure;     ///< why the attempt gave no mesh (empty: it did)
};

/// RMS and largest of a set of distances, as fractions of the bounding-box diagonal.
struct DistanceSummary {
  double rms = 0.0;
  double max = 0.0;
};

/// The distance between the final mesh and the input, both ways. mesh_to_input: from the mesh's
/// vertices and nine interior points of every face (bilinear) to the input surface;
/// input_to_mesh: from every vertex of the input to the mesh (each quad as two triangles).
struct TwoSidedDeviation {
  DistanceSummary meshToInput;
  DistanceSummary inputToMesh;
  /// The (sampled) Hausdorff distance: the larger of the two largest distances.
  double hausdorff() const { return std::max(meshToInput.max, inputToMesh.max); }
};

/// Table 1 and the deviations of one run.
struct RunStatistics {
  int np = 0;       ///< n_p, patches
  int nf = 0;       ///< n_f, faces of the final mesh
  int kf = 0;       ///< k_f, rows (patch, row) of congruent fixed faces
  int nt = 0;       ///< n_t, transition faces
  double r = 0.0;   ///< 1 - (k_f + n_t) / n_f, the reduction of distinct shapes
  double Ec = 0.0;  ///< E_c, E_g, E_n of the optimised assembly (unweighted, normalised)
  double Eg = 0.0;
  double En = 0.0;
  double tSeconds = 0.0;      ///< total time
  /// Mesh to input and input to mesh, relative to the bbox diagonal; the old one-way keys:
  /// rmsDeviation and maxDeviation are deviation.meshToInput.
  TwoSidedDeviation deviation;
  double rmsDeviation = 0.0;  ///< result to input, RMS, relative to the bbox diagonal
  double maxDeviation = 0.0;  ///< result to input, largest, relative to the bbox diagonal
  double diagonal = 0.0;      ///< the bounding-box diagonal of the input (normalised units)
  /// The tolerance of the run (of the diagonal; 0: none) and whether the Hausdorff distance is
  /// within it.
  double tolerance = 0.0;
  bool toleranceMet = true;
  /// The largest angle (degrees) between the normals of two faces sharing an edge, anywhere in
  /// the final mesh: a crease or fold shows here (maxDihedralDegrees).
  double maxDihedralDeg = 0.0;
  double maxKinkDeg = 0.0;    ///< largest kink across a former seam (see maxKinkDegrees)
  double largestGap = 0.0;    ///< of the optimised patches before snapping, relative to diag
  /// The optimisation was repeated with the fold term because a profile folded over, and that
  /// result was kept (fewer folded edges); the patches whose tessellation folds in the result.
  bool foldTermUsed = false;
  int foldedPatches = 0;
  int foldedEdges = 0;  ///< edges of the final mesh between faces of opposite normals
  /// The mesh kept has rows moved along the profiles (alignRows), not uniform in v.
  bool rowsAligned = false;
  int transitionRounds = 0;          ///< growth rounds of the post-processing (Section 3.6, Step 4)
  bool transitionConverged = false;  ///< Step 4 ended because every vertex passed delta_s
  /// The growth test of the mesh kept (PostProcessOptions::growthTest): "normal" or "umbrella".
  std::string transitionTest = "umbrella";
  std::vector<std::pair<std::string, double>> stages;  ///< seconds per stage, in order
  double epsS = 0.0;  ///< eps_s of the segmentation kept (normalised units)
  /// The tolerance search's attempts in order (empty without it).
  std::vector<ToleranceAttempt> toleranceSearch;
};

/// The closest point of the input surface to a point (normalised units).
using ClosestPointFn = std::function<Vec3(const Vec3&)>;

/// Fills n_f, k_f, n_t, r from the mesh.
void countShapes(const QuadMesh& mesh, RunStatistics& stats);

/// Both distances of TwoSidedDeviation between `mesh` and the input (`closest` answers for the
/// input surface, `inputVertices` are its vertices), divided by `diagonal`.
TwoSidedDeviation twoSidedDeviation(const QuadMesh& mesh, const ClosestPointFn& closest,
                                    const MatX3& inputVertices, double diagonal);

/// The mesh's quads as triangles (each split along its shorter diagonal), for distance queries.
IndexedTriangles quadMeshTriangles(const QuadMesh& mesh);

/// The largest angle (degrees) between the normals of neighbouring faces (sharing an edge).
double maxDihedralDegrees(const QuadMesh& mesh);

/// The largest kink (degrees) across a former seam: at an edge between faces of two patches,
/// the angle between the two faces' normals less the mean of the same angles at the next edges
/// of the row on either side, so that the surface's own curvature does not count (0 for a
/// smooth seam at any resolution, the kink angle for a crease).
double maxKinkDegrees(const QuadMesh& mesh);

}  // namespace rotpatch::geometry

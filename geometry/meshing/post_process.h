#pragma once
// Post-processing (paper Section 3.6): the discrete patch tessellations merged into one seamless
// quad mesh, smoothed by third-order Laplacian smoothing in a transition region that grows until
// the mesh is smooth, so that every face either keeps its patch row shape (fixed) or is a
// transition face.

#include <array>
#include <functional>
#include <vector>

#include "geometry/core/progress.h"
#include "geometry/core/status.h"
#include "geometry/meshing/tessellation.h"
#include "geometry/optimisation/patch_assembly.h"

namespace rotpatch::geometry {

/// What Step 3 measures at a fixed vertex next to the transition region (PostProcessOptions).
enum class GrowthTest {
  /// The change of the whole distance vector to the neighbours' average (the paper's measure):
  /// a bump or crease, and also a change of spacing along the surface.
  kUmbrella,
  /// Its part along the vertex normal (a bump or crease) against delta_s, and its part along
  /// the surface (a change of face size or shape) against PostProcessOptions::tangentialFactor
  /// times delta_s. A change of spacing is not a loss of smoothness, and holding it to delta_s
  /// makes the region grow until the smoothing's spacing matches each patch's (an addition to
  /// the paper; see docs/design.md, meshing). Boundary vertices keep kUmbrella.
  kNormal,
};

/// Options of the post-processing; the defaults are the paper's (Section 4).
struct PostProcessOptions {
  /// delta_s (Step 3). The paper tests the distance of a vertex from the average of its
  /// neighbours (paper Fig. 15 shows delta_s = 0.2, 0.05, 0.01). Here that distance vector is
  /// divided by the mean length of the vertex's edges, so that delta_s is dimensionless, and it
  /// is compared with what the vertex has in its own patch tessellation: a fixed vertex (whose
  /// neighbours all lie in its patch) fails when its distance vector moved by more than delta_s
  /// (growthTest kUmbrella; kNormal measures the move's part along the normal against delta_s
  /// and its part along the surface against tangentialFactor delta_s)
  /// (a step, a kink or a stretch next to the transition region; curvature that the patch has
  /// by itself does not count, so a strongly curved patch at a coarse resolution is not eaten
  /// by the growth). A merged seam vertex that the merge did not move fails when the part of its
  /// distance vector along the vertex normal (across the boundary curve on the boundary)
  /// exceeds the most its unmerged neighbours have by delta_s: a crease (about 11 degrees at
  /// 0.05), not the change of face size across a seam that patches of different radii give.
  double deltaS = 0.05;
  /// What the delta_s test of an unmerged fixed vertex measures (GrowthTest).
  GrowthTest growthTest = GrowthTest::kUmbrella;
  /// With GrowthTest::kNormal: the tangential part of the umbrella change may reach this many
  /// times delta_s (>= 1), so that faces next to the region keep a shape close to their
  /// patch's (the nodes' angles decide the size of the fabricated hubs).
  double tangentialFactor = 4.0;
  /// Step 4: the largest number of growth rounds (each followed by one smoothing solve); 0:
  /// automatic (growthRounds), 30 at 3,500 faces or fewer and 30 sqrt(faces / 3500) above,
  /// because a round grows the region by about one ring and a region of a given width has more
  /// rings on a finer tessellation (see docs/design.md, meshing). At the cap postProcess
  /// returns the mesh as it is, with QuadMesh::converged false.
  int maxIterations = 0;
  /// Boundary preservation (Section 4.1): vertices on the surface's boundary are freed only
  /// with `closestOnBoundary`, and then pulled to the design's boundary curve with weight
  /// `boundaryCloseness` (SmoothingCloseness); without it they are never freed. With it, the
  /// surface's corners are also moved onto their targets (the design's corners), their
  /// neighbours freed.
  bool preserveBoundary = false;
  /// The closest point of the design's boundary curve, normalised units.
  std::function<Vec3(const Vec3&)> closestOnBoundary;
  /// lambda of the boundary pull (SmoothingCloseness::boundaryLambda, >= 0): freed boundary
  /// vertices smooth the seams where they meet the boundary and stay on the design's boundary
  /// curve (see docs/design.md, meshing). Used only with preserveBoundary and
  /// closestOnBoundary.
  double boundaryCloseness = 1e-3;
  /// A merged vertex whose counterparts coincide to within this (relative to the bounding-box
  /// diagonal) is a closed seam: it stays fixed unless it fails the delta_s test, so that
  /// exactly fitting patches (the C1 family, Section 4.2) need no transition region.
  double mergeTolerance = 1e-11;
  /// Closeness of the transition region to the design (an addition to the paper): lambda of
  /// SmoothingCloseness (geometry/meshing/laplacian_smoothing.h); the smoothing keeps the
  /// transition smooth over about k_c = pi lambda^(-1/12) rings (about 12 at the default) and
  /// follows the design beyond. >= 0; 0 is the paper's plain smoothing, whose fill of a wide
  /// region ignores the design (see docs/design.md, meshing). Used only with `closest`.
  double closeness = 1e-7;
  /// The design's closest point, normalised units (the pipeline sets the input surface).
  std::function<Vec3(const Vec3&)> closest;
  /// Closest-point updates per smoothing solve.
  int closenessRounds = 3;
  /// Rings of the local solves of the growth rounds (an addition to the paper, for speed): a
  /// round after the first solves only the free vertices within this many rings (through the
  /// free region) of those it freed, the others kept, and tests only the vertices next to those
  /// it moved; when no vertex fails, the whole free region is solved and every vertex tested,
  /// and the growth goes on if one fails. The smoothing's response to a newly freed vertex
  /// decays over about k_c (12 rings at the default closeness, SmoothingCloseness), so the local
  /// solve changes the test of a vertex only at the margin (see docs/design.md, meshing); the
  /// mesh returned is the full solve of its final region. 0: the whole region every round (the
  /// paper's procedure), whose cost grows with the region times the rounds.
  int solveWindow = 24;
  /// Reports the growth rounds; once cancelled, postProcess returns Status::interrupted after
  /// the current smoothing solve.
  ProgressRange progress;
};

/// The seamless quad mesh, in normalised units.
struct QuadMesh {
  MatX3 vertices;                         ///< #V x 3
  std::vector<std::array<int, 4>> faces;  ///< counter-clockwise seen from the front
  std::vector<int> facePatch;             ///< per face: the patch it was tessellated from
  std::vector<int> faceRow;               ///< per face: j (its v interval) in that patch
  std::vector<int> faceColumn;            ///< per face: i (its u interval) in that patch
  std::vector<char> faceFixed;            ///< 1: the face keeps its row's shape exactly
  std::vector<char> vertexFree;           ///< smoothed (in the transition region)
  std::vector<char> vertexMerged;         ///< on a former seam (shared by several patches)
  std::vector<char> vertexMoved;          ///< moved by the merge by more than the tolerance
  std::vector<char> vertexBoundary;       ///< on the surface's boundary
  /// Per patch, per grid index (PatchGrid::index): the mesh vertex.
  std::vector<std::vector<int>> gridVertex;
  GrowthTest growthTest = GrowthTest::kUmbrella;  ///< the Step 3 test that grew the region
  int iterations = 0;      ///< growth rounds made
  bool converged = false;  ///< Step 4 ended because every vertex passed

  int numFaces() const { return static_cast<int>(faces.size()); }
  int numTransitionFaces() const;
  /// k_f of Table 1: the number of rows (patch, row) that keep at least one fixed face.
  int numFixedRows() const;
};

/// Steps 1-4 of Section 3.6: boundary vertices of the tessellations identified through the
/// contacts and moved to their average (Step 1), the merged vertices that moved (or fail delta_s)
/// freed, then smoothing (Step 2) and growth (Step 3) until every fixed vertex next to a free
/// one passes delta_s or maxIterations is reached (Step 4). With mirror symmetry the free set is
/// kept mirror-symmetric. Fails (kInternal) if the merged mesh is not manifold.
Result<QuadMesh> postProcess(const PatchAssembly& assembly, const SideCounts& counts,
                             const std::vector<PatchGrid>& grids,
                             const PostProcessOptions& options = {});

/// The growth rounds allowed on a mesh of numFaces faces (PostProcessOptions::maxIterations;
/// 0 is automatic).
int growthRounds(int maxIterations, int numFaces);

/// Interior edges of the quad mesh whose two faces have opposite normals (a fold).
int foldedEdges(const QuadMesh& mesh);

/// Edges of the quad mesh that lie on former seams (both ends merged and the edge on a patch
/// side), as vertex pairs.
std::vector<std::array<int, 2>> seamEdges(const QuadMesh& mesh);

}  // namespace rotpatch::geometry

#pragma once
// Segmentation of a surface into a quad layout of patches that resemble untrimmed rotational
// patches (paper Sections 3.2 and 3.3, Fig. 8): per-face rotational directions and weights, the
// cross-field smoothed from them, candidate paths traced along it, greedy path insertion until
// every patch is within epsilon_s (delta_b), removal of redundant paths, quad subdivision of the
// non-quad patches, removal of patch sides, and the paths smoothed and embedded in the mesh.
// Symbols: epsS = epsilon_s, deltaB = delta_b, deltaG = delta_g (paper notation).

#include <string>

#include "geometry/core/progress.h"
#include "geometry/segmentation/candidate_paths.h"
#include "geometry/segmentation/cross_field.h"
#include "geometry/segmentation/face_directions.h"
#include "geometry/segmentation/layout_construction.h"
#include "geometry/segmentation/patch_assessment.h"
#include "geometry/segmentation/patch_layout.h"
#include "geometry/segmentation/path_embedding.h"
#include "geometry/segmentation/path_tracer.h"
#include "geometry/segmentation/quad_subdivision.h"

namespace rotpatch::geometry {

/// The paper's default epsilon_s (Section 4), as a bound on the Eq. 7 sum of delta_b.
inline constexpr double kPaperEpsS = 0.0025;

/// Options of segment(); one struct per stage. epsS, seed and threads are copied into the
/// stages that use them.
struct SegmentOptions {
  /// epsilon_s, a bound on delta_b (the mean squared distance over the samples): the paper's
  /// default 0.0025 read as a bound on the Eq. 7 sum over its (n_u + 1)(n_v + 1) = 36 samples,
  /// that is 0.0025 / 36 on the mean; at ~3,500 faces this gives Table 1's patch counts and
  /// sizes (see docs/design.md, segmentation).
  double epsS = kPaperEpsS / 36.0;
  unsigned seed = 1;     ///< face sample and interior path sources
  int threads = 0;       ///< TBB threads (0: TBB's default); the result does not depend on it
  FaceDirectionOptions directions;     ///< Section 3.2 (direction vector, weight)
  CrossFieldOptions field;             ///< Section 3.2 (cross-field smoothing)
  PathTracerOptions tracing;           ///< Section 3.3 (single path tracing)
  CandidateOptions candidates;         ///< Section 3.3 (candidate pool)
  InsertionOptions insertion;          ///< Section 3.3 (path insertion)
  AssessmentOptions assessment;        ///< Section 3.3 (delta_b, virtual quad subdivision)
  QuadSubdivisionOptions subdivision;  ///< Section 3.3 (quad subdivision)
  EmbeddingOptions embedding;          ///< Section 3.3 (smoothing, re-projection, embedding)
  LayoutTopologyOptions topology;      ///< corners of the surface and of the patches
  /// Progress of the stage "segmentation" and cancellation (checked between the steps and
  /// after each path insertion; segment then returns Status::interrupted). Null: none.
  Progress* progress = nullptr;
};

/// What segment() did and how long each stage took (seconds).
struct SegmentStats {
  double timeDirections = 0, timeField = 0, timeCandidates = 0, timeInsertion = 0,
         timeSimplification = 0, timeSubdivision = 0, timeSideRemoval = 0, timeEmbedding = 0,
         timeFinalFit = 0, timeTotal = 0;
  int sampledFaces = 0;       ///< faces with a direction and weight
  int candidates = 0;         ///< paths in the candidate pool
  int inserted = 0;           ///< paths inserted
  int pathsRemoved = 0;       ///< redundant paths removed
  int pathsExchanged = 0;     ///< pairs of paths replaced by one (exchangeBracketingPaths)
  int loops = 0;              ///< loops among the paths kept after the simplification
  int patchesSubdivided = 0;  ///< non-quad patches split into quads
  /// Paths removed because a patch next to them could not be split into quads (subdivideToQuads)
  int pathsRemovedForQuads = 0;
  int sidesRemoved = 0;       ///< patch sides removed
  int sidesSmoothed = 0, sidesKept = 0;  ///< embedding
  int fits = 0;                          ///< delta_b evaluations
  std::string insertionMessage;
};

/// Segments `normalisedMesh` (a triangle mesh with a boundary, normalised units: longest
/// bounding-box edge 1) into a quad patch layout. The result's mesh is the input split along
/// the smoothed paths. `converged` tells whether every patch is within epsS; `message` says how
/// the construction ended (and how far it got). Fails with kInvalidInput for an empty mesh or a
/// non-positive epsS, and with kInfeasible when no quad layout is found (a patch around a hole
/// that no field-aligned path reaches, or a patch that cannot be split into quads even after the
/// paths around it were removed one by one): the message names the problem.
Result<PatchLayout> segment(const TriMesh& normalisedMesh, const SegmentOptions& options = {},
                            SegmentStats* stats = nullptr);

}  // namespace rotpatch::geometry

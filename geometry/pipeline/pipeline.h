#pragma once
// The whole method from an assembly (or a segmentation) to the seamless quad mesh: patch
// replacement and global optimisation (paper Section 3.4), tessellation (3.5), post-processing
// (3.6), the options of Section 4.1 and the statistics of Table 1. The options of every stage
// live here once, with the paper's defaults.

#include <string>
#include <vector>

#include "geometry/core/progress.h"
#include "geometry/core/status.h"
#include "geometry/input/input_surface.h"
#include "geometry/input/remesh.h"
#include "geometry/meshing/post_process.h"
#include "geometry/meshing/tessellation.h"
#include "geometry/optimisation/global_optimization.h"
#include "geometry/optimisation/patch_assembly.h"
#include "geometry/optimisation/seam_snapping.h"
#include "geometry/optimisation/symmetry.h"
#include "geometry/pipeline/run_statistics.h"
#include "geometry/segmentation/segmentation.h"

namespace rotpatch::geometry {

/// The tolerance search (an addition to the paper): eps_s bounds the mean squared distance of
/// each segmentation patch (Section 3.3), and the final mesh's distance from the input follows
/// it only loosely (see docs/design.md, pipeline). So with a tolerance set, runPipeline runs
/// the method on a ladder of eps_s, from segmentation.epsS times `startFactor` down by `factor`
/// per step, and keeps, among the results whose Hausdorff distance (both ways, RunStatistics::
/// deviation) is within the tolerance, the one with the largest r (Table 1: the most
/// repetition); the ladder stops `patience` steps after the first result within it, when
/// `patience` + 1 steps in a row came no closer than the closest so far, or after `maxAttempts`
/// steps. If none is within it, the closest result is kept and
/// RunStatistics::toleranceMet is false. A step whose segmentation finds no layout is recorded
/// and skipped. Bad values fail with kInvalidInput.
///
/// When the run's tessellation is finer than about `coarseFaces` faces, the steps are first
/// taken at that coarser one (the distance depends on the patches much more than on the
/// faces), and the run's own tessellation starts from the first coarse step within the
/// tolerance (or the closest coarse one). Only runs at the run's own tessellation are kept, so
/// the tolerance is always checked on the result.
struct ToleranceSearchOptions {
  bool enabled = true;       ///< false: one run at segmentation.epsS, checked against the tolerance
  double startFactor = 4.0;  ///< the first eps_s is segmentation.epsS times this, > 0
  double factor = 0.5;       ///< eps_s is multiplied by this between attempts, in (0, 1)
  int maxAttempts = 7;       ///< steps of eps_s at most, at each tessellation
  int patience = 1;          ///< further steps after the first within the tolerance
  int coarseFaces = 3500;    ///< faces of the coarse steps; 0: every step at the run's own
};

/// Options of the run (`rotpatch run`).
struct PipelineOptions {
  /// The input remeshed before the segmentation (remesh.h; the default density is discussed in
  /// docs/design.md, input).
  RemeshOptions remeshing;
  /// The segmentation (Sections 3.2-3.3): epsilon_s = 0.0025 (normalised units, a mean squared
  /// distance), seed, threads.
  SegmentOptions segmentation;
  /// l*, the target edge length (Section 3.5), normalised units; 0 chooses it so that the mesh
  /// has about `targetFaces` faces (sqrt(area / targetFaces)).
  double edgeLength = 0.0;
  int targetFaces = 3500;
  /// Patch replacement (Section 3.4): each patch refitted by the delta_b fit (fitPatch) with
  /// these options before the optimisation; the default keeps the paper's constant smoothness
  /// weight w_s = 0.01 (smoothnessDecay 1), which keeps profiles from folding over (see
  /// docs/design.md, pipeline). `refit` false takes the segmentation's fits as they are.
  PatchFitOptions replacement = [] {
    PatchFitOptions o;
    o.smoothnessDecay = 1.0;
    return o;
  }();
  bool refit = true;
  GlobalOptimizationOptions optimization;  ///< weights {10, 1, 0.1, 0.01}, n_u = n_v = n_s = 5
  /// optimization.normalGapScale (l_v, the gap weighting of Eq. 9's normal terms) in units of
  /// l*: when > 0 it replaces what is set there, 0 leaves that as it is; negative or non-finite
  /// fails (kInvalidInput). The default 0.1 is a trade-off between the free-form inputs, which
  /// gain from the weighting, and exact C1 input, which loses a little (see docs/design.md,
  /// pipeline).
  double normalGapEdges = 0.1;
  /// When a profile folds over after the optimisation (foldedPatches) and optimization.wf is 0,
  /// the optimisation is repeated with wf = foldWeight and the result with fewer folded edges in
  /// the final mesh is kept (see docs/design.md, pipeline); 0 never repeats it.
  double foldWeight = 0.1;
  /// delta_s = 0.05; the growth test measures the normal part of the umbrella change
  /// (GrowthTest::kNormal), with the paper's whole umbrella as the fallback (dihedralLimitDeg).
  PostProcessOptions post = [] {
    PostProcessOptions p;
    p.growthTest = GrowthTest::kNormal;
    return p;
  }();
  /// With post.growthTest kNormal: when the final mesh has a dihedral angle above this (degrees)
  /// between neighbouring faces, or a fold, the post-processing is repeated with the paper's
  /// umbrella test (GrowthTest::kUmbrella), whose wider region follows the patches' spacing, and
  /// the better mesh is kept: fewer folded edges, then the smaller dihedral above this limit,
  /// then the rest of betterMesh (see docs/design.md, pipeline). Must be > 0.
  double dihedralLimitDeg = 15.0;
  /// Boundary preservation (Section 4.1): boundaryWeight is the closeness weight factor on
  /// boundary samples (GlobalOptimizationOptions::boundaryWeight); the post-processing keeps the
  /// boundary on the input's boundary curve and the surface's corners on the input's corners
  /// (PostProcessOptions::preserveBoundary).
  bool preserveBoundary = false;
  double boundaryWeight = 10.0;
  SymmetryMode symmetry = SymmetryMode::kNone;
  /// With kAuto, a plane is taken if the RMS distance of the reflected input from the input is
  /// below this fraction of the bounding-box diagonal.
  double symmetryTolerance = 1e-3;
  /// The iterative strategy (Section 4.1): this many further rounds, each taking the smoothed
  /// mesh as the new target and optimising again.
  int iterate = 0;
  /// Seam snapping (seam_snapping.h): profile seams with a gap below this fraction of l* are
  /// closed exactly; 0 disables it.
  double snapTolerance = 0.05;
  /// Rounds of alignRows (geometry/meshing/tessellation.h) after the uniform tessellation: the rows
  /// of each patch slide along its profile to meet their counterparts across the seams (an addition
  /// to Section 3.5; u stays uniform, so rows stay congruent), which narrows the transition
  /// region. The uniform rows are post-processed as well and the better mesh kept: fewer folded
  /// edges, then the smaller dihedral angle above dihedralLimitDeg, then a smaller seam kink
  /// above 5 degrees, then the larger r (see docs/design.md, pipeline). 0 gives the paper's
  /// uniform v.
  int rowAlignmentRounds = 20;
  /// The design tolerance: the largest distance wanted between the final mesh and the input,
  /// both ways (the Hausdorff distance), as a fraction of the input's bounding-box diagonal.
  /// 0: none (one run at segmentation.epsS, nothing checked); `rotpatch run` defaults to 0.01.
  double tolerance = 0.0;
  ToleranceSearchOptions toleranceSearch;  ///< used when tolerance > 0
  /// TBB threads (0: TBB's default). The result does not depend on it.
  int threads = 0;
  /// Progress of each stage (named as in RunStatistics::stages) and cancellation: a cancelled
  /// run returns Status::interrupted at the next check. Null: none. Not part of the result.
  Progress* progress = nullptr;
};

/// Everything a run produces (normalised units).
struct PipelineResult {
  PatchAssembly assembly;  ///< the optimised patches
  SideCounts counts;
  std::vector<PatchGrid> grids;           ///< the patch tessellations before merging
  QuadMesh mesh;                          ///< the final seamless mesh
  GlobalOptimizationReport optimization;  ///< of the last round
  SeamSnapReport snap;                    ///< of the last round
  double edgeLength = 0.0;                ///< l* used (normalised)
  int rounds = 1;                         ///< optimisation rounds made
  bool foldTermUsed = false;              ///< the result of the repeat with the fold term was kept
  int foldedPatches = 0;                  ///< patches whose tessellation folds (in the result kept)
  RunStatistics stats;
  PatchLayout layout;          ///< the segmentation (whole surface), when run from one
  SymmetryDetection symmetry;  ///< the plane used, if any
};

/// The default l* for an input (normalised units): sqrt(area / targetFaces).
double defaultEdgeLength(const TriMesh& mesh, int targetFaces);

/// Runs optimisation, tessellation, post-processing and statistics on an assembly built for
/// `input` (its target must be in input.mesh's normalised frame). `stages` already done (for
/// example loading and segmentation) are kept at the front of the statistics. Errors: bad
/// options (kInvalidInput), solver or invariant failures.
Result<PipelineResult> runFromAssembly(const InputSurface& input, PatchAssembly assembly,
                                       const PipelineOptions& options,
                                       std::vector<std::pair<std::string, double>> stages = {});

/// The same from a segmentation: patch replacement (the patches refitted with
/// options.replacement unless options.refit is false or `symmetry` is enabled, then the
/// assembly of the layout's best-fit patches, assemblyFromLayout), then runFromAssembly.
/// `symmetry`, if enabled, says which patches are mirror images (see symmetry.h); the layout's
/// fits must then already be final (mirrorLayout mirrors them).
Result<PipelineResult> runFromLayout(const InputSurface& input, const PatchLayout& layout,
                                     const PipelineOptions& options,
                                     std::vector<std::pair<std::string, double>> stages = {},
                                     const AssemblySymmetry& symmetry = {});

/// Refits every patch of a layout by the delta_b fit (Section 3.4, patch replacement), in
/// parallel; the first failure is returned.
Status refitLayout(PatchLayout& layout, const PatchFitOptions& options);

/// The whole method from a loaded surface (`rotpatch run`): remeshing, segmentation (with
/// symmetry: of the half on one side of the plane, then mirrored), then runFromLayout; with a
/// tolerance and its search enabled, the ladder of ToleranceSearchOptions (stats.toleranceSearch
/// lists the attempts). The deviations are measured from the loaded input.mesh.
Result<PipelineResult> runPipeline(const InputSurface& input, const PipelineOptions& options);

/// Makes the smoothed mesh the target of the next round (Section 4.1, iterative strategy): the
/// triangulated mesh, each patch's faces, corners and side polylines taken from it.
void retargetToMesh(PatchAssembly& assembly, const QuadMesh& mesh,
                    const std::vector<PatchGrid>& grids);

}  // namespace rotpatch::geometry

#include "geometry/segmentation/segmentation.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <sstream>

#include "geometry/segmentation/layout_simplification.h"
#include "geometry/segmentation/layout_state.h"

namespace rotpatch::geometry {

namespace {

// Progress of the stage after each step: the share of each step is about its time on the
// generated surfaces (docs/design.md, segmentation).
constexpr double kProgressDirections = 0.15;
constexpr double kProgressField = 0.2;
constexpr double kProgressCandidates = 0.3;
constexpr double kProgressInsertion = 0.8;
constexpr double kProgressSimplification = 0.85;
constexpr double kProgressSubdivision = 0.9;
constexpr double kProgressSideRemoval = 0.93;
constexpr double kProgressEmbedding = 0.96;
// Half-length of each cross of PatchLayout::fieldLines, in mean edge lengths: the crosses of
// neighbouring faces do not touch.
constexpr double kFieldCrossHalfLength = 0.3;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string describeNonQuads(const LayoutTopology& topo, const std::vector<std::string>& failures) {
  int nonDisk = 0, other = 0;
  for (const auto& p : topo.patches) {
    if (p.isQuad) continue;
    if (!p.properDisk)
      ++nonDisk;
    else
      ++other;
  }
  std::ostringstream s;
  s << "no quad layout: ";
  if (nonDisk)
    s << nonDisk << " patch(es) are not disks (a hole or a band that no field-aligned path cuts)";
  if (nonDisk && other) s << ", ";
  if (other) s << other << " patch(es) could not be split into quads";
  if (!failures.empty()) s << " (" << failures.front() << ")";
  return s.str();
}

// The options with epsS, seed and threads copied into the stages that use them.
SegmentOptions withSharedOptions(const SegmentOptions& optionsIn) {
  SegmentOptions o = optionsIn;
  o.directions.epsS = o.epsS;
  o.directions.seed = o.seed;
  o.directions.threads = o.threads;
  o.assessment.epsS = o.epsS;
  o.assessment.threads = o.threads;
  return o;
}

// Removal of redundant paths (Fig. 8(d)), the exchange of bracketing paths and another removal
// after an exchange; counts them and the loops kept into stats.
void simplifyLayout(const std::vector<LayoutPath>& pool, PatchAssessor& assessor,
                    LayoutState& state, SegmentStats& stats) {
  stats.pathsRemoved = removeRedundantPaths(assessor, state);
  stats.pathsExchanged = exchangeBracketingPaths(pool, assessor, state);
  if (stats.pathsExchanged > 0) stats.pathsRemoved += removeRedundantPaths(assessor, state);
  for (int id : state.activePaths())
    stats.loops += state.paths()[id].kind == LayoutPath::Kind::kLoop;
}

// Smoothing and embedding of the paths (Section 3.3) and, in topo, the patches of the embedded
// layout; if smoothing changed a corner's classification, the paths on their original edges.
EmbeddedLayout embedLayout(const TriMesh& mesh, const LayoutState& state,
                           const std::vector<char>& corners, const SegmentOptions& o,
                           LayoutTopology& topo) {
  EmbeddedLayout embedded = embedPaths(state, o.embedding);
  topo = extractPatches(embedded.mesh, embedded.edgeCut, embedded.surfaceCorners, o.topology,
                        embedded.lineOf);
  bool allQuads = topo.patches.size() == state.topology().patches.size();
  for (const auto& p : topo.patches) allQuads = allQuads && p.isQuad;
  if (!allQuads) {
    // Smoothing changed a corner's classification: keep the paths on their original edges.
    embedded.mesh = mesh;
    embedded.edgeCut = state.edgeCut();
    embedded.surfaceCorners = corners;
    embedded.sidesKept += embedded.sidesSmoothed;
    embedded.sidesSmoothed = 0;
    topo = state.topology();
  }
  return embedded;
}

// The final patches of `topo` on layout.mesh, each with its best-fit rotational patch and
// delta_b (Section 3.1.2), fitted in parallel.
void fitFinalPatches(const LayoutTopology& topo, const SegmentOptions& o, PatchLayout& layout) {
  layout.patches.resize(topo.patches.size());
  auto fitOne = [&](size_t i) {
    const PatchTopology& p = topo.patches[i];
    LayoutPatch& lp = layout.patches[i];
    lp.id = static_cast<int>(i);
    lp.faces = p.faces;
    for (int k = 0; k < 4; ++k) lp.corners[k] = p.nodes[p.corners[k]].vertex;
    auto sides = p.sides();
    for (int k = 0; k < 4; ++k) lp.sides[k] = sides[k];
    lp.deltaB = quadDeltaB(toQuadRegion(layout.mesh, p), o.assessment.fit, &lp.fit);
  };
  auto runFits = [&] { tbb::parallel_for(size_t(0), topo.patches.size(), fitOne); };
  if (o.threads > 0) {
    tbb::task_arena arena(o.threads);
    arena.execute(runFits);
  } else {
    runFits();
  }
}

// Whether every patch is within epsilon_s, the singularities on the layout's mesh, and the
// message of how the construction ended.
void summariseLayout(const CrossField& field, const InsertionReport& report,
                     const SegmentStats& stats, const SegmentOptions& o, PatchLayout& layout) {
  double largest = 0;
  int over = 0;
  for (const auto& p : layout.patches) {
    largest = std::max(largest, p.deltaB);
    over += !(p.deltaB <= o.epsS);
  }
  layout.converged = over == 0;
  for (Singularity s : field.singularities) {
    s.face = layout.mesh.face_handle(layout.mesh.halfedge_handle(OpenMesh::VertexHandle(s.vertex)))
                 .idx();
    layout.singularities.push_back(s);
  }
  std::ostringstream m;
  m << layout.patches.size() << " quad patches, largest delta_b " << largest;
  if (layout.converged)
    m << " <= eps_s " << o.epsS;
  else
    m << ", " << over << " above eps_s " << o.epsS;
  m << " (" << report.message << "; " << stats.pathsRemoved << " paths removed, "
    << stats.pathsExchanged << " exchanged, " << stats.patchesSubdivided
    << " patches split into quads, " << stats.sidesRemoved << " sides removed";
  if (stats.pathsRemovedForQuads > 0)
    m << ", " << stats.pathsRemovedForQuads << " paths removed where a patch could not be split";
  m << ")";
  layout.message = m.str();
}

// Removals of paths at most when patches cannot be split into quads (subdivideToQuads).
constexpr int kMaxDeadEndRemovals = 32;

// Quad subdivision (Section 3.3) that does not dead-end (an addition to the paper): while a patch
// cannot be split into quads, the most recently inserted field-traced path bordering such a
// patch is removed with every spoke, so that the patch merges with its neighbour, and all
// non-quad patches are planned again.
SubdivisionReport subdivideToQuads(LayoutState& state, const std::vector<char>& singular,
                                   const QuadSubdivisionOptions& options, SegmentStats& stats) {
  SubdivisionReport report = subdivideNonQuadPatches(state, singular, options);
  for (int round = 0; round < kMaxDeadEndRemovals; ++round) {
    const LayoutTopology& topo = state.topology();
    std::vector<char> nonQuad(topo.patches.size(), 0);
    bool any = false;
    for (size_t p = 0; p < topo.patches.size(); ++p) any |= (nonQuad[p] = !topo.patches[p].isQuad);
    if (!any) break;
    int victim = -1;
    for (int id : state.activePaths()) {
      if (state.paths()[id].kind == LayoutPath::Kind::kSpoke || id <= victim) continue;
      for (int p : state.patchesAlong(state.pathEdges(id)))
        if (nonQuad[p]) {
          victim = id;
          break;
        }
    }
    if (victim < 0) break;
    for (int id : state.activePaths())
      if (state.paths()[id].kind == LayoutPath::Kind::kSpoke) state.removePath(id);
    state.removePath(victim);
    ++stats.pathsRemovedForQuads;
    report = subdivideNonQuadPatches(state, singular, options);
  }
  return report;
}

}  // namespace

Result<PatchLayout> segment(const TriMesh& mesh, const SegmentOptions& optionsIn,
                            SegmentStats* statsOut) {
  const auto t0 = Clock::now();
  SegmentStats stats;
  if (mesh.n_faces() == 0) return Status::invalidInput("segmentation: the mesh has no faces");
  if (!(optionsIn.epsS > 0) || !std::isfinite(optionsIn.epsS))
    return Status::invalidInput("segmentation: eps_s must be positive");
  SegmentOptions o = withSharedOptions(optionsIn);

  const std::string kStage = "segmentation";
  auto step = [&](double fraction) {
    reportProgress(o.progress, kStage, fraction);
    return checkCancelled(o.progress, kStage);
  };
  ROTPATCH_RETURN_IF_ERROR(step(0.0));

  // Section 3.2: directions, weights, field.
  auto t = Clock::now();
  auto directions = computeFaceDirections(mesh, o.directions);
  if (!directions) return directions.status();
  stats.sampledFaces = static_cast<int>(directions->size());
  stats.timeDirections = since(t);
  ROTPATCH_RETURN_IF_ERROR(step(kProgressDirections));
  t = Clock::now();
  auto field = computeCrossField(mesh, toFieldConstraints(*directions), o.field);
  if (!field) return field.status();
  stats.timeField = since(t);
  ROTPATCH_RETURN_IF_ERROR(step(kProgressField));

  // Section 3.3: candidates.
  t = Clock::now();
  PathTracer tracer(mesh, *field, o.tracing);
  const std::vector<LayoutPath> pool = candidatePool(mesh, tracer, o.candidates, o.seed);
  stats.candidates = static_cast<int>(pool.size());
  stats.timeCandidates = since(t);
  ROTPATCH_RETURN_IF_ERROR(step(kProgressCandidates));

  // Insertion and removal of redundant paths.
  t = Clock::now();
  std::vector<char> corners = boundaryCorners(mesh, o.topology.boundaryCornerAngle);
  std::vector<char> singular(mesh.n_vertices(), 0);
  for (const auto& s : field->singularities) singular[s.vertex] = 1;
  LayoutState state(mesh, corners, o.topology);
  PatchAssessor assessor(mesh, corners, singular, o.assessment);
  o.insertion.progress = ProgressRange(o.progress, kStage, kProgressCandidates, kProgressInsertion);
  InsertionReport report = insertPaths(tracer, pool, assessor, state, o.insertion);
  ROTPATCH_RETURN_IF_ERROR(step(kProgressInsertion));
  stats.inserted = report.inserted;
  stats.insertionMessage = report.message;
  stats.timeInsertion = since(t);
  t = Clock::now();
  simplifyLayout(pool, assessor, state, stats);
  stats.timeSimplification = since(t);
  ROTPATCH_RETURN_IF_ERROR(step(kProgressSimplification));

  // Quad subdivision, then removal of patch sides.
  t = Clock::now();
  SubdivisionReport sub = subdivideToQuads(state, singular, o.subdivision, stats);
  stats.patchesSubdivided = sub.split;
  stats.timeSubdivision = since(t);
  ROTPATCH_RETURN_IF_ERROR(step(kProgressSubdivision));
  for (const auto& p : state.topology().patches)
    if (!p.isQuad) {
      stats.fits = assessor.fitsComputed();
      if (statsOut) *statsOut = stats;
      return Status::infeasible(
          "segmentation: " + describeNonQuads(state.topology(), sub.failures) + "; " +
          report.message);
    }
  t = Clock::now();
  stats.sidesRemoved = removePatchSides(assessor, state);
  stats.timeSideRemoval = since(t);
  ROTPATCH_RETURN_IF_ERROR(step(kProgressSideRemoval));

  // Smoothing and embedding; the final patches.
  t = Clock::now();
  LayoutTopology topo;
  EmbeddedLayout embedded = embedLayout(mesh, state, corners, o, topo);
  stats.sidesSmoothed = embedded.sidesSmoothed;
  stats.sidesKept = embedded.sidesKept;
  stats.timeEmbedding = since(t);
  ROTPATCH_RETURN_IF_ERROR(step(kProgressEmbedding));

  t = Clock::now();
  PatchLayout layout;
  layout.epsS = o.epsS;
  layout.mesh = std::move(embedded.mesh);
  layout.facePatch = topo.facePatch;
  const double meanEdge = [&] {
    double sum = 0;
    for (auto e : mesh.edges()) sum += mesh.calc_edge_length(e);
    return sum / std::max<size_t>(1, mesh.n_edges());
  }();
  layout.fieldLines = fieldSegments(mesh, *field, kFieldCrossHalfLength * meanEdge);
  fitFinalPatches(topo, o, layout);
  stats.timeFinalFit = since(t);
  summariseLayout(*field, report, stats, o, layout);
  stats.fits = assessor.fitsComputed() + static_cast<int>(layout.patches.size());
  stats.timeTotal = since(t0);
  if (statsOut) *statsOut = stats;
  reportProgress(o.progress, kStage, 1.0);
  return layout;
}

}  // namespace rotpatch::geometry

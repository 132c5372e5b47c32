#include "geometry/layout_construction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace rotpatch {

namespace {


std::vector<int> pathNodes(const LayoutPath& p, bool bothOrientations) {
  std::vector<int> nodes;
  if (p.directions.empty()) return nodes;
  const size_t n = p.vertices.size() - (p.kind == LayoutPath::Kind::kLoop ? 1 : 0);
  for (size_t i = 0; i < n; ++i) {
    nodes.push_back(PathTracer::node(p.vertices[i], p.directions[i]));
    if (bothOrientations) nodes.push_back(PathTracer::node(p.vertices[i], p.directions[i] + 2));
  }
  return nodes;
}

// The boundary acts as inserted paths: its vertices in the field directions along it.
std::vector<int> boundarySeeds(const TriMesh& mesh, const PathTracer& tracer) {
  std::vector<int> seeds;
  for (auto h : mesh.halfedges()) {
    if (!mesh.is_boundary(h)) continue;
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    const Vec3 t = toEigen(mesh.point(OpenMesh::VertexHandle(b)) - mesh.point(OpenMesh::VertexHandle(a)));
    for (int v : {a, b}) {
      int best = 0;
      double bestDot = -1;
      for (int k = 0; k < 2; ++k) {
        double d = std::abs(tracer.vertexCross().dir(v, k).dot(t));
        if (d > bestDot) bestDot = d, best = k;
      }
      seeds.push_back(PathTracer::node(v, best));
      seeds.push_back(PathTracer::node(v, best + 2));
    }
  }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  return seeds;
}

}  // namespace

bool runsAlongExisting(const LayoutState& state, const LayoutPath& path) {
  for (int e : state.chainEdges(path.vertices))
    if (state.edgeCut()[e] != kNoCut) return true;
  if (path.directions.empty()) return false;
  const auto& vd = state.vertexDirections();
  for (size_t i = 0; i < path.vertices.size(); ++i)
    for (auto [id, k] : vd[path.vertices[i]])
      if (((path.directions[i] - k) & 1) == 0) return true;
  return false;
}

InsertionReport insertPaths(const PathTracer& tracer, const std::vector<LayoutPath>& pool, PatchAssessor& assessor,
                            LayoutState& state, const InsertionOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const TriMesh& mesh = state.mesh();
  std::vector<double> dist;
  std::vector<int> seeds = boundarySeeds(mesh, tracer);
  for (int id : state.activePaths()) {
    auto n = pathNodes(state.paths()[id], true);
    seeds.insert(seeds.end(), n.begin(), n.end());
  }
  tracer.lowerStratifiedDistances(seeds, dist);
  std::vector<char> used(pool.size(), 0);
  InsertionReport report;
  state.update();
  while (true) {
    const LayoutTopology& topo = state.topology();
    auto assessments = assessor.assess(state.edgeCut(), topo);
    std::vector<char> failing(topo.patches.size(), 0);
    report.failingPatches = 0;
    report.largestDeltaB = 0;
    for (size_t p = 0; p < assessments.size(); ++p) {
      report.largestDeltaB = std::max(report.largestDeltaB, assessments[p].deltaB);
      if (!assessments[p].pass) failing[p] = 1, ++report.failingPatches;
    }
    if (report.failingPatches == 0) {
      report.converged = true;
      break;
    }
    options.progress.report(options.maxPaths > 0 ? std::min(1.0, static_cast<double>(report.inserted) /
                                                                 options.maxPaths)
                                                 : 1.0);
    if (options.progress.cancelled()) {
      report.capped = true;
      break;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (report.inserted >= options.maxPaths ||
        (options.timeLimitSeconds > 0 && elapsed >= options.timeLimitSeconds)) {
      report.capped = true;
      break;
    }
    // Candidates that cut a failing patch and do not run along an existing path, farthest first.
    std::vector<std::pair<double, int>> scored;
    for (size_t i = 0; i < pool.size(); ++i) {
      if (used[i]) continue;
      const LayoutPath& c = pool[i];
      bool cuts = false, along = false;
      for (int e : state.chainEdges(c.vertices)) {
        if (state.edgeCut()[e] != kNoCut) {
          along = true;
          break;
        }
        auto h = mesh.halfedge_handle(OpenMesh::EdgeHandle(e), 0);
        int pf = topo.facePatch[mesh.face_handle(h).idx()];
        int pg = topo.facePatch[mesh.opposite_face_handle(h).idx()];
        if (pf == pg && failing[pf]) cuts = true;
      }
      if (along || !cuts || runsAlongExisting(state, c)) continue;
      double sum = 0;
      auto nodes = pathNodes(c, false);
      for (int n : nodes) sum += std::min(dist[n], options.unreachableDistance);
      scored.emplace_back(nodes.empty() ? 0.0 : sum / nodes.size(), static_cast<int>(i));
    }
    std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    bool insertedOne = false;
    for (auto [score, i] : scored) {
      used[i] = 1;
      const int id = state.addPath(pool[i]);
      state.update();
      bool ok = true;
      for (int p : state.patchesAlong(state.pathEdges(id))) {
        const PatchTopology& pt = state.topology().patches[p];
        if (static_cast<int>(pt.faces.size()) < options.minPatchFaces || pt.numInteriorVertices < 1) ok = false;
      }
      if (!ok) {
        state.removePath(id);
        state.update();
        continue;
      }
      tracer.lowerStratifiedDistances(pathNodes(pool[i], true), dist);
      ++report.inserted;
      insertedOne = true;
      break;
    }
    if (!insertedOne) {
      report.exhausted = true;
      break;
    }
  }
  std::ostringstream m;
  const int np = static_cast<int>(state.topology().patches.size());
  if (report.converged) {
    m << "all " << np << " patches within eps_s after " << report.inserted << " path insertions";
  } else {
    m << "stopped after " << report.inserted << " path insertions: " << report.failingPatches << " of " << np
      << " patches exceed eps_s (largest delta_b " << report.largestDeltaB << ") and ";
    if (report.exhausted) m << "no candidate path cuts one of them without running along an existing path";
    else m << "the " << (report.inserted >= options.maxPaths ? "path limit" : "time limit") << " was reached";
  }
  report.message = m.str();
  return report;
}

int removeRedundantPaths(PatchAssessor& assessor, LayoutState& state) {
  int removed = 0;
  std::vector<int> ids = state.activePaths();
  for (auto it = ids.rbegin(); it != ids.rend(); ++it) {
    const int id = *it;
    if (state.paths()[id].kind == LayoutPath::Kind::kSpoke) continue;
    const std::vector<int> edges = state.pathEdges(id);
    state.removePath(id);
    state.update();
    const std::vector<int> merged = state.patchesAlong(edges);
    auto as = assessor.assess(state.edgeCut(), state.topology(), merged);
    const bool allPass = std::all_of(as.begin(), as.end(), [](const PatchAssessment& a) { return a.pass; });
    if (allPass) {
      ++removed;
    } else {
      state.restorePath(id);
      state.update();
    }
  }
  return removed;
}

}  // namespace rotpatch

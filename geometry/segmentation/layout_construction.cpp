#include "geometry/segmentation/layout_construction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace rotpatch::geometry {

namespace {

// Rounds of exchangeBracketingPaths at most: each round makes at most one exchange, and a
// layout needs a handful; the cap only stops a cycle of exchanges.
constexpr int kMaxExchangeRounds = 32;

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
    const Vec3 t =
        toEigen(mesh.point(OpenMesh::VertexHandle(b)) - mesh.point(OpenMesh::VertexHandle(a)));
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

InsertionReport insertPaths(const PathTracer& tracer, const std::vector<LayoutPath>& pool,
                            PatchAssessor& assessor, LayoutState& state,
                            const InsertionOptions& options) {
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
    options.progress.report(
        options.maxPaths > 0
            ? std::min(1.0, static_cast<double>(report.inserted) / options.maxPaths)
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
    struct Scored {
      bool preferred;
      double score;
      int index;
    };
    std::vector<Scored> scored;
    for (size_t i = 0; i < pool.size(); ++i) {
      if (used[i]) continue;
      const LayoutPath& c = pool[i];
      bool cuts = false, along = false, cutsPassing = false;
      for (int e : state.chainEdges(c.vertices)) {
        if (state.edgeCut()[e] != kNoCut) {
          along = true;
          break;
        }
        auto h = mesh.halfedge_handle(OpenMesh::EdgeHandle(e), 0);
        int pf = topo.facePatch[mesh.face_handle(h).idx()];
        int pg = topo.facePatch[mesh.opposite_face_handle(h).idx()];
        if (pf == pg && failing[pf]) cuts = true;
        if (pf == pg && !failing[pf]) cutsPassing = true;
      }
      if (along || !cuts || runsAlongExisting(state, c)) continue;
      double sum = 0;
      auto nodes = pathNodes(c, false);
      for (int n : nodes) sum += std::min(dist[n], options.unreachableDistance);
      const bool preferred = !(options.preferFailingOnly && cutsPassing);
      scored.push_back({preferred, nodes.empty() ? 0.0 : sum / nodes.size(), static_cast<int>(i)});
    }
    std::sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) {
      if (a.preferred != b.preferred) return a.preferred;
      return a.score > b.score || (a.score == b.score && a.index < b.index);
    });
    bool insertedOne = false;
    for (const Scored& sc : scored) {
      const int i = sc.index;
      used[i] = 1;
      const int id = state.addPath(pool[i]);
      state.update();
      bool ok = true;
      for (int p : state.patchesAlong(state.pathEdges(id))) {
        const PatchTopology& pt = state.topology().patches[p];
        if (static_cast<int>(pt.faces.size()) < options.minPatchFaces || pt.numInteriorVertices < 1)
          ok = false;
        const int L = static_cast<int>(pt.loop.size()), n = static_cast<int>(pt.nodes.size());
        for (int k = 0; k < n && ok && n > 1; ++k) {
          const int gap = (pt.nodes[(k + 1) % n].loopIndex - pt.nodes[k].loopIndex + L) % L;
          if (gap < options.minSideEdges) ok = false;
        }
      }
      if (ok) {
        // Nor a patch too small or thin to be fitted or split into quads: no later path would be
        // allowed to cut it.
        const std::vector<int> along = state.patchesAlong(state.pathEdges(id));
        auto as = assessor.assess(state.edgeCut(), state.topology(), along);
        for (size_t a = 0; a < along.size() && ok; ++a) {
          if (as[a].tooSmall) ok = false;
        }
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
    m << "stopped after " << report.inserted << " path insertions: " << report.failingPatches
      << " of " << np << " patches exceed eps_s (largest delta_b " << report.largestDeltaB
      << ") and ";
    if (report.exhausted)
      m << "no candidate path cuts one of them without running along an existing path";
    else
      m << "the " << (report.inserted >= options.maxPaths ? "path limit" : "time limit")
        << " was reached";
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
    const bool allPass =
        std::all_of(as.begin(), as.end(), [](const PatchAssessment& a) { return a.pass; });
    if (allPass) {
      ++removed;
    } else {
      state.restorePath(id);
      state.update();
    }
  }
  return removed;
}

}  // namespace rotpatch::geometry

namespace rotpatch::geometry {

int exchangeBracketingPaths(const std::vector<LayoutPath>& pool, PatchAssessor& assessor,
                            LayoutState& state, int maxCandidates) {
  const TriMesh& mesh = state.mesh();
  int exchanges = 0;
  state.update();
  auto sidePath = [&](const std::vector<int>& side) {
    // The one field-traced path the side runs along, or -1 (boundary, spoke, several paths).
    int id = -2;
    for (size_t i = 0; i + 1 < side.size(); ++i) {
      auto h =
          mesh.find_halfedge(OpenMesh::VertexHandle(side[i]), OpenMesh::VertexHandle(side[i + 1]));
      const int c = state.edgeCut()[mesh.edge_handle(h).idx()];
      if (c < 0 || state.paths()[c].kind == LayoutPath::Kind::kSpoke) return -1;
      if (id == -2)
        id = c;
      else if (id != c)
        return -1;
    }
    return id < 0 ? -1 : id;
  };
  for (int round = 0; round < kMaxExchangeRounds; ++round) {
    bool changed = false;
    const LayoutTopology& topo = state.topology();
    for (int t = 0; t < static_cast<int>(topo.patches.size()) && !changed; ++t) {
      const PatchTopology& T = topo.patches[t];
      if (!T.isQuad) continue;
      const auto sides = T.sides();
      for (int k = 0; k < 2 && !changed; ++k) {
        const int A = sidePath(sides[k]), B = sidePath(sides[k + 2]);
        if (A < 0 || B < 0 || A == B) continue;
        // The patches across A and B must both be larger than T (T is the thin one between).
        auto acrossSize = [&](const std::vector<int>& side) {
          auto h =
              mesh.find_halfedge(OpenMesh::VertexHandle(side[0]), OpenMesh::VertexHandle(side[1]));
          auto g = mesh.opposite_face_handle(h);
          return g.is_valid() ? topo.patches[topo.facePatch[g.idx()]].faces.size() : size_t(0);
        };
        if (T.faces.size() >= std::max(acrossSize(sides[k]), acrossSize(sides[k + 2]))) continue;
        // Candidates across T, most edges inside it first.
        std::vector<std::pair<int, int>> cands;
        for (size_t q = 0; q < pool.size(); ++q) {
          int inside = 0;
          for (int e : state.chainEdges(pool[q].vertices)) {
            auto h = mesh.halfedge_handle(OpenMesh::EdgeHandle(e), 0);
            OpenMesh::FaceHandle f = mesh.face_handle(h), g = mesh.opposite_face_handle(h);
            if (f.is_valid() && g.is_valid() && state.edgeCut()[e] == kNoCut &&
                topo.facePatch[f.idx()] == t && topo.facePatch[g.idx()] == t)
              ++inside;
          }
          if (inside > 0) cands.emplace_back(-inside, static_cast<int>(q));
        }
        std::sort(cands.begin(), cands.end());
        if (static_cast<int>(cands.size()) > maxCandidates) cands.resize(maxCandidates);
        const std::vector<int> edgesA = state.pathEdges(A), edgesB = state.pathEdges(B);
        for (auto [neg, q] : cands) {
          LayoutState trial = state;
          trial.removePath(A);
          trial.removePath(B);
          if (runsAlongExisting(trial, pool[q])) continue;
          const int id = trial.addPath(pool[q]);
          trial.update();
          std::vector<int> edges = trial.pathEdges(id);
          edges.insert(edges.end(), edgesA.begin(), edgesA.end());
          edges.insert(edges.end(), edgesB.begin(), edgesB.end());
          const std::vector<int> along = trial.patchesAlong(edges);
          auto as = assessor.assess(trial.edgeCut(), trial.topology(), along);
          const bool ok =
              std::all_of(as.begin(), as.end(), [](const PatchAssessment& x) { return x.pass; });
          if (!ok) continue;
          state = std::move(trial);
          ++exchanges;
          changed = true;
          break;
        }
      }
    }
    if (!changed) break;
  }
  return exchanges;
}

}  // namespace rotpatch::geometry
